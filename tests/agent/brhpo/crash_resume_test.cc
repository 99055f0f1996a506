// A training run that is killed (SIGKILL, at random moments and in the middle of checkpoint
// writes), whose checkpoint is damaged, or whose disk fills up, loses nothing: each time it is
// resumed, and in the end its eval.csv, train.csv and final checkpoint equal those of an
// uninterrupted run of the same seed (apart from the wall-clock columns and the checkpoint's
// wall-clock "run" section). Drives the real `brhpo` binary on the real PointMaze world.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "common/rng.h"
#include "tests/support/run_captured.h"
#include "tests/support/temp_path.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;

// Small networks; a checkpoint at every 500-step episode. The budget is 3000 steps.
const char* kRun =
    "--world PointMaze --seed 5 --set start_steps=300 --set eval_every=500 --set eval_episodes=2 "
    "--set hidden_width=32 --set batch_size=32 --set low_replay=20000 --set threads=1 "
    "--set checkpoint_every=500";
const std::string kFull = std::string(kRun) + " --steps 3000";

CliRun Brhpo(const std::string& args) {
  return testing::RunCaptured(std::string(BRHPO_BINARY) + " " + args);
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The CSV without the wall-clock columns (wall_s, steps_per_s), which a resume changes.
std::vector<std::string> CsvWithoutWallClock(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
      fields.push_back(line.substr(start, comma - start));
    }
    fields.push_back(line.substr(start));
    if (keep.empty()) {
      for (const std::string& f : fields) keep.push_back(f != "wall_s" && f != "steps_per_s");
    }
    std::string row;
    for (size_t i = 0; i < fields.size(); ++i) {
      if (i < keep.size() && !keep[i]) continue;
      row += fields[i] + ",";
    }
    rows.push_back(row);
  }
  return rows;
}

// The env steps a checkpoint file was written at (its trainer section).
int64_t CheckpointSteps(const std::string& path) {
  return CheckpointEnvSteps(Checkpoint::Load(path));
}

// Every section but the wall-clock "run" one, byte for byte.
void ExpectSameCheckpoint(const std::string& a, const std::string& b) {
  const Checkpoint ca = Checkpoint::Load(a), cb = Checkpoint::Load(b);
  ASSERT_EQ(ca.SectionNames(), cb.SectionNames());
  for (const std::string& name : ca.SectionNames()) {
    if (name == "run") continue;
    EXPECT_TRUE(ca.Get(name) == cb.Get(name)) << "section " << name << " differs";
  }
}

void ExpectSameRun(const std::string& reference, const std::string& run) {
  EXPECT_EQ(CsvWithoutWallClock(reference + "/eval.csv"), CsvWithoutWallClock(run + "/eval.csv"));
  EXPECT_EQ(CsvWithoutWallClock(reference + "/train.csv"), CsvWithoutWallClock(run + "/train.csv"));
  ExpectSameCheckpoint(reference + "/checkpoints/latest.ckpt", run + "/checkpoints/latest.ckpt");
}

// Starts `brhpo train ARGS` in a child process (output to LOG), with RLIMIT_FSIZE set to
// fsize_limit bytes when it is > 0, and each atomic write paused slow_write_ms halfway.
pid_t Start(const std::string& args, const std::string& log, rlim_t fsize_limit = 0,
            int slow_write_ms = 0) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (fsize_limit > 0) {
      const rlimit limit{fsize_limit, fsize_limit};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    // env execs the binary in the same process; slow_write_ms > 0 stretches each atomic write
    // (BRHPO_TEST_SLOW_WRITE_MS, common/atomic_file.h) so a kill can land inside it.
    const std::string cmd = "exec env BRHPO_TEST_SLOW_WRITE_MS=" + std::to_string(slow_write_ms) +
                            " " + std::string(BRHPO_BINARY) + " train " + args + " >> " + log +
                            " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits for the child; its exit code, or -signal when a signal ended it.
int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

bool HasTemporaryFile(const std::string& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

bool HasWholeCheckpoint(const std::string& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.path().extension() == ".ckpt") return true;
  }
  return false;
}

// Blocks until folder holds a whole checkpoint file (*.ckpt) or the timeout passes.
bool WaitForWholeCheckpoint(const std::string& folder, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!HasWholeCheckpoint(folder)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// Blocks until `count` files whose names hold ".tmp." have been created in folder (checkpoint
// writes have begun) or the timeout passes; true when they were.
bool WaitForCheckpointWrites(const std::string& folder, int count, double timeout_s) {
  const int fd = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  if (fd < 0) return false;
  const int wd = inotify_add_watch(fd, folder.c_str(), IN_CREATE);
  int seen = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  alignas(inotify_event) char buf[4096];
  while (wd >= 0 && seen < count && std::chrono::steady_clock::now() < until) {
    const ssize_t n = read(fd, buf, sizeof(buf));
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    for (ssize_t off = 0; off < n;) {
      const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
      if (ev->len > 0 && std::string(ev->name).find(".tmp.") != std::string::npos) ++seen;
      off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
    }
  }
  close(fd);
  return seen >= count;
}

class CrashResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new std::string(testing::UniqueTempPath("crash_reference"));
    fs::remove_all(*reference_);
    const auto start = std::chrono::steady_clock::now();
    const CliRun r = Brhpo("train " + kFull + " --out " + *reference_);
    reference_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_);
    delete reference_;
  }
  static std::string* reference_;
  static double reference_seconds_;  // the uninterrupted run's wall time on this machine
};
std::string* CrashResume::reference_ = nullptr;
double CrashResume::reference_seconds_ = 1.0;

// kill -9 at random moments (and at the start of checkpoint writes), resume after each.
TEST_F(CrashResume, KilledAtRandomMomentsAndResumedEqualsUninterrupted) {
  const std::string run = testing::UniqueTempPath("crash_kill");
  const std::string log = run + ".log";
  fs::remove_all(run);
  Rng rng(2026);
  int kills = 0, during_writes = 0, fresh_starts = 0;
  bool finished = false;
  for (int attempt = 0; attempt < 12 && !finished; ++attempt) {
    const std::string folder = run + "/checkpoints";
    const bool resumable = HasWholeCheckpoint(folder);
    if (!resumable) {
      // Nothing to resume (only the first attempt): it starts afresh.
      fs::remove_all(run);
      ++fresh_starts;
    }
    // Odd attempts kill inside a checkpoint write, which a 150 ms pause halfway through every
    // write makes wide enough on any machine.
    const bool in_write = attempt % 2 == 1;
    const pid_t pid =
        Start(resumable ? "--resume " + run : kFull + " --out " + run, log, 0, in_write ? 150 : 0);
    if (attempt >= 8) {  // enough kills: let it finish
      const int code = Wait(pid);
      ASSERT_EQ(code, 0) << Read(log);
      finished = true;
      break;
    }
    // A fresh run first reaches its first whole checkpoint, so that every kill below leaves
    // something to resume from.
    if (!resumable) {
      ASSERT_TRUE(WaitForWholeCheckpoint(folder, 60.0)) << Read(log);
    }
    if (in_write) {
      // Inside one of the next three checkpoint writes (a numbered checkpoint or latest.ckpt),
      // at the moment its temporary file appears.
      const int writes = 1 + static_cast<int>(rng.UniformInt(3));
      if (WaitForCheckpointWrites(folder, writes, 60.0)) {
        kill(pid, SIGKILL);
        if (HasTemporaryFile(folder)) ++during_writes;
      }
    } else {
      // A random moment within a fifth of a whole run's time on this machine (the
      // uninterrupted run's wall time): a fast machine does not finish the run before the
      // kills are done, a slow one still gets past its start.
      std::this_thread::sleep_for(
          std::chrono::duration<double>(rng.Uniform(0.02, 0.2) * reference_seconds_));
    }
    kill(pid, SIGKILL);
    const int code = Wait(pid);
    if (code == 0) {
      finished = true;  // it finished before the kill
    } else {
      ASSERT_EQ(code, -SIGKILL) << Read(log);
      ++kills;
    }
  }
  ASSERT_TRUE(finished) << Read(log);
  std::printf("kills survived: %d (%d during a checkpoint write), fresh starts %d\n", kills,
              during_writes, fresh_starts);
  EXPECT_GE(kills, 4);
  EXPECT_GE(during_writes, 1);
  EXPECT_FALSE(HasTemporaryFile(run + "/checkpoints"));
  ExpectSameRun(*reference_, run);
  fs::remove_all(run);
  fs::remove(log);
}

// A damaged latest.ckpt: --resume says so, continues from previous.ckpt (the full state one
// checkpoint back), and the run still ends equal to the uninterrupted one. The numbered files
// are policy snapshots, never resume points; with no intact full state it refuses.
TEST_F(CrashResume, DamagedLatestFallsBackToThePreviousCheckpoint) {
  const std::string run = testing::UniqueTempPath("crash_damaged");
  fs::remove_all(run);
  const CliRun first = Brhpo(std::string("train ") + kRun + " --out " + run + " --steps 2000");
  ASSERT_EQ(first.code, 0) << first.output;
  const std::string latest = run + "/checkpoints/latest.ckpt";
  {
    std::string bytes = Read(latest);
    bytes[bytes.size() / 2] ^= 0x5a;  // one flipped byte: the checksum no longer matches
    std::ofstream(latest, std::ios::binary) << bytes;
  }
  // The snapshots are small: no replays (the 2,000-transition replay alone is larger).
  const std::string snapshot = run + "/checkpoints/step_000002000.ckpt";
  EXPECT_FALSE(Checkpoint::Load(snapshot).Has("replay_low"));
  EXPECT_LT(fs::file_size(snapshot) * 2, fs::file_size(run + "/checkpoints/previous.ckpt"));
  const CliRun resumed = Brhpo("train --resume " + run + " --steps 2000");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("skipped " + latest + ": error: checksum mismatch"),
            std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("resuming from " + run + "/checkpoints/previous.ckpt"),
            std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("at step 1500 of 2000"), std::string::npos) << resumed.output;
  // The damaged file did not become previous.ckpt at the next checkpoint: the state it resumed
  // from did.
  EXPECT_EQ(CheckpointSteps(run + "/checkpoints/previous.ckpt"), 1500);
  EXPECT_EQ(CheckpointSteps(latest), 2000);
  const CliRun finished = Brhpo("train --resume " + run + " --steps 3000");
  ASSERT_EQ(finished.code, 0) << finished.output;
  ExpectSameRun(*reference_, run);

  // Neither full state intact: the snapshots are passed over, each with its reason.
  for (const char* f : {"latest.ckpt", "previous.ckpt"}) {
    std::ofstream(run + "/checkpoints/" + f, std::ios::binary) << "not a checkpoint";
  }
  const CliRun snapshots_only = Brhpo("train --resume " + run + " --steps 4000");
  EXPECT_EQ(snapshots_only.code, 1) << snapshots_only.output;
  EXPECT_NE(snapshots_only.output.find("no intact checkpoint to resume from"), std::string::npos)
      << snapshots_only.output;
  EXPECT_NE(snapshots_only.output.find(
                "step_000003000.ckpt: error: a policy snapshot without the replays"),
            std::string::npos)
      << snapshots_only.output;

  // Nothing intact: a refusal that lists what it tried.
  for (const auto& e : fs::directory_iterator(run + "/checkpoints")) {
    std::ofstream(e.path(), std::ios::binary) << "not a checkpoint";
  }
  const CliRun refused = Brhpo("train --resume " + run + " --steps 4000");
  EXPECT_EQ(refused.code, 1) << refused.output;
  EXPECT_NE(refused.output.find("no intact checkpoint to resume from"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("step_000000500.ckpt: error: truncated file"), std::string::npos)
      << refused.output;
  fs::remove_all(run);
}

// A file-size limit (RLIMIT_FSIZE: writes fail with EFBIG, as on a full disk) that the growing
// full state outgrows at the last checkpoint: the run says which file could not be written and
// why, exits non-zero, leaves the previous checkpoint intact and no temporary file, and resumes
// once there is room.
TEST_F(CrashResume, AFullDiskStopsTheRunCleanlyAndItResumesLater) {
  const auto size = [&](const char* name) {
    return fs::file_size(*reference_ + "/checkpoints/" + name);
  };
  // The reference's full states at 2500 (previous) and 3000 (latest): the replay grows.
  ASSERT_GT(size("latest.ckpt"), size("previous.ckpt"));
  const rlim_t limit = (size("previous.ckpt") + size("latest.ckpt")) / 2;
  const std::string run = testing::UniqueTempPath("crash_full");
  const std::string log = run + ".log";
  fs::remove_all(run);
  const int code = Wait(Start(kFull + " --out " + run, log, limit));
  const std::string out = Read(log);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("latest.ckpt: error: write failed: File too large"), std::string::npos) << out;
  EXPECT_FALSE(HasTemporaryFile(run + "/checkpoints"));
  EXPECT_FALSE(fs::exists(run + "/checkpoints/step_000003000.ckpt"));
  const Checkpoint previous = Checkpoint::Load(run + "/checkpoints/latest.ckpt");  // intact
  EXPECT_TRUE(previous.Has("trainer"));
  EXPECT_TRUE(previous.Has("replay_low"));

  const CliRun resumed = Brhpo("train --resume " + run);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("at step 2500 of 3000"), std::string::npos) << resumed.output;
  ExpectSameRun(*reference_, run);
  fs::remove_all(run);
  fs::remove(log);
}

}  // namespace
}  // namespace brhpo
