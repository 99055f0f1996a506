// Fuzz target: the config reader (`brhpo train --config FILE`, a run's config.txt): `key = value`
// lines applied on top of a world's defaults, then the whole config validated.
#include <cstddef>
#include <cstdint>
#include <string>

#include "agent/brhpo/brhpo_config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return brhpo::fuzz::Refusals([&] {
    brhpo::BrhpoConfig config = brhpo::DefaultConfigFor("PointMaze");
    brhpo::ApplyConfigText(&config, text, "fuzz.txt");
    config.Validate();
    // What was accepted writes back out and reads back in to the same text.
    brhpo::BrhpoConfig again = brhpo::DefaultConfigFor("PointMaze");
    brhpo::ApplyConfigText(&again, brhpo::ConfigToText(config), "again.txt");
    if (brhpo::ConfigToText(again) != brhpo::ConfigToText(config)) __builtin_trap();
  });
}
