// PhysicsWorld: the project's Bullet world (the only Bullet code; no Bullet types in this header).
//
// What it simulates: a ground plane, static boxes (walls, platforms), movable blocks (boxes or
// cylinders on up to three prismatic joints along world x, y, z) and robots built from a
// RobotModel as Featherstone multibodies (floating or fixed base), driven by torque (or force)
// commands that are clipped at each actuator's effort limit and re-applied every substep.
//
// How MuJoCo's joint model is reproduced (docs/dependencies.md, "The MuJoCo ant in Bullet";
// sim/physics/README.md):
//   - armature A and viscous damping b of every 1-DOF joint are one implicit joint-space row per
//     DOF, solved together with the contacts: impulse = -A (v_new - v_old) - b h v_new;
//   - joint limits are soft one-sided rows active only while violated (MuJoCo's solref 0.02/1
//     and solimp 0.9/0.95/0.001 defaults), so a joint that starts outside its range (the ant's
//     ankles at 0) is pushed in over a few control steps, as in MuJoCo;
//   - multibody linear/angular damping 0, maximum coordinate velocity 1e4, rigid contacts with
//     friction (Bullet multiplies the two sides' coefficients), restitution 0.
//
// Determinism: the same build, the same calls and the same commands give bit-identical states.
// Contact caches are cleared and contacts are put in a canonical order at the start of every
// control step, so GetState/SetState is exact: restoring a state and stepping again repeats the
// original run bit for bit.
//
// Building: add the ground, boxes, blocks and robots first, then step. Adding anything after
// the first StepControl is allowed but changes StateSize(). Handles are small integers in
// order of creation (robots and blocks counted separately). Every bad argument (unknown handle,
// wrong vector size, non-finite number, unsupported model) throws brhpo::Error naming the
// field. Nothing in StepControl or the queries allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "robots/loader/robot_model.h"
#include "sim/scene.h"

namespace brhpo {

struct PhysicsConfig {
  double substep = 0.02;         // s, one Bullet step; 0.02 with 30 iterations matches MuJoCo's ant
  int substeps_per_control = 5;  // control period = substep * substeps_per_control (ant: 0.1 s)
  int solver_iterations = 30;    // fewer than 30 lets the ant flip under random torques
  // The solver stops early once the largest squared velocity correction of an iteration is
  // below this, (m/s)^2; 0 always runs solver_iterations. Deterministic either way.
  double solver_residual_threshold = 0.0;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s^2
  // A body whose centre of mass leaves the box |x|,|y|,|z| <= world_half_extent ends the
  // episode (StepStatus::kOutOfWorld), m.
  double world_half_extent = 1000.0;
  // A base (or block) faster than this ends the episode (StepStatus::kTooFast), m/s.
  double max_linear_speed = 100.0;
};

// What StepControl found. Anything but kOk means the episode must end; the world has been put
// back to its state before that control step, so every query still returns finite numbers.
enum class StepStatus {
  kOk,
  kNonFinite,   // a position or velocity became NaN or infinite
  kOutOfWorld,  // a body left the world box (PhysicsConfig::world_half_extent)
  kTooFast,     // a body exceeded PhysicsConfig::max_linear_speed
};
const char* StepStatusName(StepStatus status);

// "float" or "double": the Bullet build this library links (README.md, "Physics").
const char* BulletPrecisionName();

// A fixed box (a wall, a platform). Always collides with every robot that has contacts.
struct StaticBoxSpec {
  std::string name;                                              // scene name, e.g. "wall_3"
  Eigen::Vector3d center = Eigen::Vector3d::Zero();              // world, m
  Eigen::Vector3d half_extents{0.5, 0.5, 0.5};                   // m, all > 0
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // world from box
  double friction = 1.0;                                         // >= 0
  Eigen::Vector4d rgba{0.6, 0.6, 0.65, 1.0};
};

enum class BlockAxis { kX, kY, kZ };

// One prismatic joint of a movable block, along a world axis. Position 0 is the block's
// starting centre (MovableBlockSpec::center).
struct BlockJointSpec {
  BlockAxis axis = BlockAxis::kX;
  bool limited = false;
  double lower = 0.0;     // m (when limited; lower <= 0 <= upper is not required)
  double upper = 0.0;     // m
  double damping = 0.0;   // N s/m, implicit
  double armature = 0.0;  // kg of extra inertia along the joint, implicit
};

enum class BlockShape { kBox, kCylinder };

// A body that can only translate, along 1 to 3 distinct world axes (AntPush: x and y, stops at
// walls by contact; AntFall: y in [-8, 8] and z in [-4, 0]; Pusher puck: a cylinder on x, y).
// The block does not rotate. Gravity acts on it; without a z joint the joints carry its weight.
struct MovableBlockSpec {
  std::string name;
  BlockShape shape = BlockShape::kBox;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // start, world, m
  // kBox: half extents; kCylinder (axis along z): radius = half_extents.x(), half-height =
  // half_extents.z(); m, > 0.
  Eigen::Vector3d half_extents{0.5, 0.5, 0.5};
  double mass = 1.0;                   // kg, > 0
  double friction = 1.0;               // >= 0 (contacts with the ground, walls and robots)
  std::vector<BlockJointSpec> joints;  // 1 to 3, distinct axes, in this order
  Eigen::Vector4d rgba{0.85, 0.55, 0.2, 1.0};
};

enum class BaseMode {
  kFromModel,  // RobotModel::floating_base decides
  kFixed,      // the root link is welded to the world at the base pose
  kFloating,   // the root moves freely (6 DOF)
};

enum class RobotContacts {
  kAll,              // everything, including self-collision between non-adjacent bodies
  kNoSelfCollision,  // ground, static boxes, blocks and other robots; never itself
  kNone,             // no contacts at all (Reacher3D)
};

struct RobotOptions {
  std::string name;  // prefix of scene visual names ("name/link"); empty: the model's name
  // World from the root link frame at start. Unset: RobotModel::initial_base_pose.
  bool use_model_base_pose = true;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  BaseMode base_mode = BaseMode::kFromModel;
  RobotContacts contacts = RobotContacts::kNoSelfCollision;
  // A link never collides with its parent (adjacent bodies), whatever `contacts` says.
  double friction = 1.0;  // of every robot collider, >= 0
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const PhysicsConfig& config = PhysicsConfig{});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const PhysicsConfig& config() const;
  double control_period() const;  // substep * substeps_per_control, s
  double time() const;            // simulated time, s (part of the state)

  // ---- Building ---------------------------------------------------------------------------------
  // An infinite plane z = height with the given friction. At most one.
  void AddGroundPlane(double height = 0.0, double friction = 1.0);
  // Returns the static box's index.
  int AddStaticBox(const StaticBoxSpec& spec);
  // Returns the block's handle.
  int AddMovableBlock(const MovableBlockSpec& spec);
  // Builds a multibody from the model: links welded by fixed joints are merged into one body;
  // revolute, continuous and prismatic joints become 1-DOF joints with the model's damping,
  // armature and (revolute, prismatic) limits; the joints start at Joint::initial_position.
  // Throws brhpo::Error for what it cannot simulate (a moving body without mass, a floating
  // joint below the root). Returns the robot's handle.
  int AddRobot(const RobotModel& model, const RobotOptions& options = RobotOptions{});

  int num_robots() const;
  int num_blocks() const;
  int num_static_boxes() const;

  // ---- Commands ---------------------------------------------------------------------------------
  // Torques (N m) or forces (N) for the robot's actuators, in RobotModel::actuators order
  // (the action order). Each is clipped to [-effort, effort] and applied on every substep until
  // replaced. Throws brhpo::Error on a wrong size or a non-finite entry.
  void SetCommands(int robot, const Eigen::Ref<const Eigen::VectorXd>& commands);
  // The commands in effect after clipping, (num_actuators).
  const Eigen::VectorXd& Commands(int robot) const;
  int num_actuators(int robot) const;

  // ---- Stepping ---------------------------------------------------------------------------------
  // Runs substeps_per_control substeps. Never throws for physics; see StepStatus.
  StepStatus StepControl();

  // ---- Queries (robot) --------------------------------------------------------------------------
  // The root link frame (URDF frame, not the centre of mass), world.
  Eigen::Vector3d BasePosition(int robot) const;        // m
  Eigen::Quaterniond BaseOrientation(int robot) const;  // world from root link
  Eigen::Vector4d BaseQuaternionWxyz(int robot) const;  // (w, x, y, z), w >= 0 not forced
  Eigen::Vector3d BaseLinearVelocity(int robot) const;  // of the root frame origin, world, m/s
  Eigen::Vector3d BaseAngularVelocityWorld(int robot) const;  // rad/s, world axes
  Eigen::Vector3d BaseAngularVelocityBody(int robot) const;   // rad/s, root link axes
  // Moving (1-DOF) joints, in model order: RobotModel joint indices, (num_joints).
  const std::vector<int>& JointIndices(int robot) const;
  int num_joints(int robot) const;
  // q (rad or m) and qdot of the moving joints in JointIndices order; out must have num_joints.
  void GetJointPositions(int robot, Eigen::Ref<Eigen::VectorXd> q) const;
  void GetJointVelocities(int robot, Eigen::Ref<Eigen::VectorXd> qd) const;
  // World from the URDF frame of any model link (merged links included).
  Eigen::Isometry3d LinkTransform(int robot, int link) const;
  const RobotModel& Model(int robot) const;

  // ---- Setting robot state (resets, noise) ------------------------------------------------------
  // Base pose of a floating robot (world from root link frame) and its velocities (world frame,
  // linear velocity of the root frame origin). Throws for a fixed-base robot.
  void SetBasePose(int robot, const Eigen::Isometry3d& world_from_root);
  void SetBaseVelocity(int robot, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular);
  void SetJointPositions(int robot, const Eigen::Ref<const Eigen::VectorXd>& q);
  void SetJointVelocities(int robot, const Eigen::Ref<const Eigen::VectorXd>& qd);

  // ---- Queries (blocks) -------------------------------------------------------------------------
  Eigen::Vector3d BlockPosition(int block) const;  // centre, world, m
  Eigen::Vector3d BlockVelocity(int block) const;  // world, m/s
  // Joint positions (offsets from the start centre) in MovableBlockSpec::joints order.
  void SetBlockJointPositions(int block, const Eigen::Ref<const Eigen::VectorXd>& q);

  // ---- Full state -------------------------------------------------------------------------------
  // Everything that determines the future: time, every robot's base pose and velocity, joint
  // positions and velocities and current commands, every block's joint positions and
  // velocities. A plain vector of StateSize() numbers (layout private; valid only for this world
  // as built). SetState throws brhpo::Error on a wrong size or non-finite entries.
  int StateSize() const;
  void GetState(Eigen::Ref<Eigen::VectorXd> state) const;
  Eigen::VectorXd GetState() const;
  void SetState(const Eigen::Ref<const Eigen::VectorXd>& state);

  // ---- Rendering --------------------------------------------------------------------------------
  // Appends every visual at its current pose: robot links with their URDF visual geometry and
  // colour ("robot/link" names), static boxes, blocks. Sets scene->floor_height when there is a
  // ground plane. Does not touch the rest of the scene.
  void AppendToScene(Scene* scene) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace brhpo
