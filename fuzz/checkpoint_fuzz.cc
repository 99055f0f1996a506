// Fuzz target: the checkpoint reader. The bytes are a checkpoint file; Checkpoint::Load checks
// the container (magic, version, sizes, checksum) and a BrHPO trainer on PointMaze (small
// networks and buffers, built once) loads what passes, all-or-nothing. The checksum would stop
// nearly every mutation at the container, so an input whose first byte is odd has its checksum
// recomputed first: the sections' contents then reach the consumers' own checks.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "fuzz/fuzz_support.h"
#include "sim/tasks/make_env.h"

namespace {

struct Fixture {
  std::unique_ptr<brhpo::TaskEnv> env = brhpo::MakeEnv("PointMaze");
  std::unique_ptr<brhpo::TaskEnv> eval_env = brhpo::MakeEnv("PointMaze");
  std::unique_ptr<brhpo::Trainer> trainer;
  Fixture() {
    brhpo::BrhpoConfig c = brhpo::DefaultConfigFor("PointMaze");
    c.seed = 3;
    c.hidden_width = 32;
    c.batch_size = 32;
    c.low_replay = 20000;
    c.high_replay = 1000;
    c.threads = 1;
    trainer = std::make_unique<brhpo::Trainer>(c, env.get(), eval_env.get());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Fixture fixture;
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 1 && bytes.size() >= 8 + 24) {
    const uint64_t sum = brhpo::Fnv1a64(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  const std::string path = brhpo::fuzz::ScratchDir() + "/fuzz.ckpt";
  brhpo::fuzz::WriteBytes(path, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  return brhpo::fuzz::Refusals([&] {
    const brhpo::Checkpoint ckpt = brhpo::Checkpoint::Load(path);
    (void)brhpo::CheckpointEnvSteps(ckpt);
    fixture.trainer->Load(ckpt);
  });
}
