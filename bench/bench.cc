#include "bench/bench.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "common/clock.h"
#include "common/error.h"

namespace brhpo::bench {
namespace {

std::vector<Benchmark>& Registry() {
  static std::vector<Benchmark> registry;
  return registry;
}

}  // namespace

double Options::Param(const std::string& key, double fallback) const {
  const auto it = params.find(key);
  if (it == params.end()) return fallback;
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0') {
    throw Error(Location{"", 0, 0, "--set " + key}, "expected a number, got '" + it->second + "'");
  }
  return value;
}

std::string Options::Param(const std::string& key, const std::string& fallback) const {
  const auto it = params.find(key);
  return it == params.end() ? fallback : it->second;
}

void Report::Line(const std::string& text) {
  if (!json_) {
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);
  }
}

void Report::Figure(const std::string& key, double value, const std::string& unit) {
  if (figures_.find(key) == figures_.end() && notes_.find(key) == notes_.end()) {
    order_.push_back(key);
  }
  figures_[key] = value;
  if (!json_) {
    std::printf("  %s: %.6g%s%s\n", key.c_str(), value, unit.empty() ? "" : " ", unit.c_str());
    std::fflush(stdout);
  }
}

void Report::Note(const std::string& key, const std::string& value) {
  if (figures_.find(key) == figures_.end() && notes_.find(key) == notes_.end()) {
    order_.push_back(key);
  }
  notes_[key] = value;
  if (!json_) std::printf("  %s: %s\n", key.c_str(), value.c_str());
}

void Report::Finish() {
  if (!json_) return;
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& key : order_) {
    if (auto f = figures_.find(key); f != figures_.end()) {
      out[key] = f->second;
    } else {
      out[key] = notes_.at(key);
    }
  }
  std::printf("%s\n", out.dump().c_str());
}

void Register(Benchmark benchmark) {
  for (const auto& b : Registry()) {
    if (b.name == benchmark.name) return;
  }
  Registry().push_back(std::move(benchmark));
}

const std::vector<Benchmark>& All() { return Registry(); }

const Benchmark* Find(const std::string& name) {
  for (const auto& b : Registry()) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

double NowSeconds() { return SteadySeconds(); }

std::string Fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

void RegisterAllBenchmarks() {
#ifdef BRHPO_HAVE_BENCHMARKS
  RegisterPhysicsBenchmarks();
  RegisterEnvBenchmarks();
  RegisterSacBenchmarks();
  RegisterTrainBenchmarks();
#ifdef BRHPO_WITH_RENDER
  RegisterRenderBenchmarks();
#endif
#endif
}

}  // namespace brhpo::bench
