// `brhpo bench physics`: the physics core's speed on the ant, against MuJoCo where installed.
//
// Measures control steps per second of the ant alone on a plane and of the ant inside the
// AntMaze walls (the world file's static boxes, the ant at the world's start pose), and the
// time per physics substep. One control step is 0.1 s: PhysicsConfig's defaults, 5 substeps of
// 0.02 s with 30 solver iterations (MuJoCo's ant timestep; what the statistics tests check).
// Torques are uniform in
// [-effort, effort] (30 N m), drawn from a fixed seed, new each control step. Every batch of 100
// control steps starts from the same saved state (taken after a 2 s settle), so every
// measurement steps the same kind of motion. Where CMake found MuJoCo (Debian libmujoco-dev),
// the same run steps MuJoCo's original ant (testdata/mujoco/ant.xml: RK4, five 0.02 s steps per
// control step, same torques, same restores) and prints the ratio ours / MuJoCo. The three
// measurements are interleaved `reps` times and the best rate of each is kept (other
// processes share these cores; the best rate is the least disturbed one). Rates per CPU second
// of the measuring thread are reported too (`*_per_cpu_s`, `*_cpu` ratios): they hardly
// depend on the load.
//
// Options: --seconds S (per measurement, default 2), --world NAME_OR_FILE (default AntMaze),
// --set reps=N (default 3), --set robot=NAME_OR_PATH (default: the world's robot),
// --set substep=H (default 0.02; the control step stays 0.1 s),
// --set iterations=N and --set residual=X (PhysicsConfig solver_iterations and
// solver_residual_threshold, to explore; defaults are the library's),
// --set mujoco_xml=PATH (default shared/testdata/mujoco/ant.xml next to the source tree).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "common/rng.h"
#include "common/text.h"
#include "robots/loader/shipped_robots.h"
#include "robots/loader/urdf_loader.h"
#include "sim/physics/physics_world.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"
#ifdef BRHPO_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace brhpo::bench {
namespace {

constexpr int kBatch = 100;       // control steps between restores
constexpr int kSettleSteps = 20;  // control steps before the saved state (2 s)
constexpr unsigned kTorqueSeed = 7;

// CPU time of this thread, s: hardly depends on what else runs on the shared cores.
double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Control steps per wall-clock second and per CPU second of one measurement.
struct Rate {
  double wall = 0.0;
  double cpu = 0.0;
  void KeepBest(const Rate& r) {
    wall = std::max(wall, r.wall);
    cpu = std::max(cpu, r.cpu);
  }
};

struct Setup {
  RobotModel ant;
  WorldSpec maze;
  PhysicsConfig config;
};

// A world with the ground, optionally the maze's static boxes, and the ant.
struct AntWorld {
  std::unique_ptr<PhysicsWorld> world;
  int robot = -1;
};

AntWorld MakeAntWorld(const Setup& s, bool maze) {
  AntWorld w;
  w.world = std::make_unique<PhysicsWorld>(s.config);
  w.world->AddGroundPlane();
  RobotOptions options;
  if (maze) {
    int n = 0;
    for (const StaticBox& box : StaticBoxes(s.maze)) {
      StaticBoxSpec b;
      b.name = "box_" + std::to_string(n++);
      b.center = box.center;
      b.half_extents = box.half_size;
      w.world->AddStaticBox(b);
    }
    // The world's start pose: Translation(base_offset) * RotationZ(base_yaw) * model pose.
    Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
    placement.translation() = s.maze.robot.base_offset;
    placement.linear() =
        Eigen::AngleAxisd(s.maze.robot.base_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    options.use_model_base_pose = false;
    options.base_pose = placement * s.ant.initial_base_pose;
  }
  w.robot = w.world->AddRobot(s.ant, options);
  return w;
}

// Control steps per second of the ant in one world, over `seconds`.
Rate MeasureOurs(const Setup& s, bool maze, double seconds) {
  AntWorld w = MakeAntWorld(s, maze);
  PhysicsWorld& world = *w.world;
  const int n = world.num_actuators(w.robot);
  for (int i = 0; i < kSettleSteps; ++i) world.StepControl();  // settle on the legs
  const Eigen::VectorXd start = world.GetState();
  std::vector<double> effort(size_t(n), 0.0);
  for (int a = 0; a < n; ++a) effort[size_t(a)] = s.ant.actuators[size_t(a)].effort;
  Rng rng(kTorqueSeed);
  Eigen::VectorXd u(n);
  long steps = 0;
  const double t0 = NowSeconds(), cpu0 = ThreadCpuSeconds();
  double now = t0;
  while (now - t0 < seconds) {
    world.SetState(start);
    for (int i = 0; i < kBatch; ++i) {
      for (int a = 0; a < n; ++a) u[a] = rng.Uniform(-effort[size_t(a)], effort[size_t(a)]);
      world.SetCommands(w.robot, u);
      world.StepControl();
    }
    steps += kBatch;
    now = NowSeconds();
  }
  return Rate{double(steps) / (now - t0), double(steps) / (ThreadCpuSeconds() - cpu0)};
}

#ifdef BRHPO_HAVE_MUJOCO
// The same for MuJoCo's ant, `per_control` mj_steps per control step; zero rates if the model
// does not load (*error says why).
Rate MeasureMujoco(const std::string& xml, int per_control, double seconds, std::string* error) {
  char message[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, message, sizeof message);
  if (!m) {
    *error = xml + ": " + message;
    return Rate{};
  }
  mjData* d = mj_makeData(m);
  for (int i = 0; i < kSettleSteps * per_control; ++i) mj_step(m, d);
  const std::vector<mjtNum> qpos(d->qpos, d->qpos + m->nq), qvel(d->qvel, d->qvel + m->nv);
  const mjtNum time = d->time;
  Rng rng(kTorqueSeed);
  long steps = 0;
  const double t0 = NowSeconds(), cpu0 = ThreadCpuSeconds();
  double now = t0;
  while (now - t0 < seconds) {
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    std::copy(qvel.begin(), qvel.end(), d->qvel);
    mju_zero(d->qacc_warmstart, m->nv);
    d->time = time;
    for (int i = 0; i < kBatch; ++i) {
      for (int a = 0; a < m->nu; ++a) {
        d->ctrl[a] = rng.Uniform(m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
      }
      for (int k = 0; k < per_control; ++k) mj_step(m, d);
    }
    steps += kBatch;
    now = NowSeconds();
  }
  const Rate rate{double(steps) / (now - t0), double(steps) / (ThreadCpuSeconds() - cpu0)};
  mj_deleteData(d);
  mj_deleteModel(m);
  return rate;
}
#endif

void RunPhysics(const Options& options, Report& report) {
  const int reps = std::max(1, int(options.Param("reps", 3.0)));
  const double seconds = options.seconds;
  Setup s;
  s.maze = LoadWorldByNameOrPath(options.world.empty() ? "AntMaze" : options.world);
  LoadOptions load;
  load.log_warnings = false;
  s.ant = LoadRobot(ResolveRobotPath(options.Param("robot", s.maze.robot.urdf)), load);
  // The physics core's defaults (0.02 s x 5, as MuJoCo's ant and the statistics tests);
  // --set substep=H changes the substep (the world files use 0.01 s by default).
  s.config.substep = options.Param("substep", s.config.substep);
  s.config.substeps_per_control = std::max(1, int(0.1 / s.config.substep + 0.5));
  s.config.solver_iterations = int(options.Param("iterations", s.config.solver_iterations));
  s.config.solver_residual_threshold =
      options.Param("residual", s.config.solver_residual_threshold);
  const int substeps = s.config.substeps_per_control;
  const double period = s.config.substep * substeps;

  report.Line("ant control steps (" + FormatNumber(period) +
              " s each: " + std::to_string(substeps) + " x " + FormatNumber(s.config.substep) +
              " s substeps, " + std::to_string(s.config.solver_iterations) +
              " solver iterations, residual " + FormatNumber(s.config.solver_residual_threshold) +
              ", Bullet " + BulletPrecisionName() + "), uniform random torques, best of " +
              std::to_string(reps) + " x " + FormatNumber(seconds) + " s; maze: " + s.maze.name +
              " (" + std::to_string(StaticBoxes(s.maze).size()) + " static boxes)");
  report.Note("bullet_precision", BulletPrecisionName());
  report.Figure("solver_iterations", s.config.solver_iterations);

  Rate ours, maze, mujoco;
  bool have_mujoco = false;
  std::string mujoco_error;
  int mujoco_per_control = 5;
#ifdef BRHPO_HAVE_MUJOCO
  const std::string xml = options.Param("mujoco_xml", std::string(BRHPO_MUJOCO_ANT_XML));
  have_mujoco = std::filesystem::exists(xml);
  if (!have_mujoco) mujoco_error = "model file not found: " + xml;
  mujoco_per_control = int(options.Param("mujoco_steps", 5.0));
#else
  mujoco_error = "not built with MuJoCo (install libmujoco-dev and libqhull-dev, re-run CMake)";
#endif
  for (int r = 0; r < reps; ++r) {
    ours.KeepBest(MeasureOurs(s, false, seconds));
    maze.KeepBest(MeasureOurs(s, true, seconds));
#ifdef BRHPO_HAVE_MUJOCO
    if (have_mujoco) {
      const Rate rate = MeasureMujoco(xml, mujoco_per_control, seconds, &mujoco_error);
      if (rate.wall <= 0.0) have_mujoco = false;
      mujoco.KeepBest(rate);
    }
#endif
  }
  report.Figure("ant_control_steps_per_s", ours.wall, "steps/s");
  report.Figure("ant_us_per_control_step", 1e6 / ours.wall, "us");
  report.Figure("ant_us_per_substep", 1e6 / (ours.wall * substeps), "us");
  report.Figure("antmaze_control_steps_per_s", maze.wall, "steps/s");
  report.Figure("antmaze_us_per_control_step", 1e6 / maze.wall, "us");
  report.Figure("antmaze_us_per_substep", 1e6 / (maze.wall * substeps), "us");
  report.Figure("ant_control_steps_per_cpu_s", ours.cpu, "steps/CPU-s");
  report.Figure("antmaze_control_steps_per_cpu_s", maze.cpu, "steps/CPU-s");
  if (have_mujoco) {
    report.Figure("mujoco_ant_control_steps_per_s", mujoco.wall, "steps/s");
    report.Figure("mujoco_ant_us_per_control_step", 1e6 / mujoco.wall, "us");
    report.Figure("mujoco_ant_us_per_step", 1e6 / (mujoco.wall * mujoco_per_control), "us");
    report.Figure("mujoco_ant_control_steps_per_cpu_s", mujoco.cpu, "steps/CPU-s");
    report.Figure("ratio_vs_mujoco", ours.wall / mujoco.wall, "x");
    report.Figure("antmaze_ratio_vs_mujoco", maze.wall / mujoco.wall, "x");
    report.Figure("ratio_vs_mujoco_cpu", ours.cpu / mujoco.cpu, "x");
    report.Figure("antmaze_ratio_vs_mujoco_cpu", maze.cpu / mujoco.cpu, "x");
  } else {
    report.Note("mujoco", mujoco_error);
  }
}

}  // namespace

void RegisterPhysicsBenchmarks() {
  Register(Benchmark{"physics",
                     "ant control steps per second (alone and in the AntMaze walls) vs MuJoCo",
                     RunPhysics});
}

}  // namespace brhpo::bench
