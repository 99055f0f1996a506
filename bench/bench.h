// Benchmarks run as `brhpo bench NAME`: a registry, their options, and the report they fill.
//
// A benchmark prints readable lines as it goes and records its figures; with --json the lines
// are suppressed and Finish() prints one JSON object of the figures instead, so scripts can
// read them. Benchmarks are not tests: they measure and compare, they do not assert.
#pragma once

#include <time.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace brhpo::bench {

struct Options {
  bool json = false;                          // print one JSON object instead of lines
  double seconds = 2.0;                       // time budget for each measurement, s
  std::string world;                          // world name or file, where the benchmark takes one
  std::map<std::string, std::string> params;  // --set key=value

  // The value of --set key, or fallback when absent. Throws brhpo::Error if not a number.
  double Param(const std::string& key, double fallback) const;
  std::string Param(const std::string& key, const std::string& fallback) const;
};

class Report {
 public:
  explicit Report(bool json) : json_(json) {}
  // A readable line (printed at once unless --json).
  void Line(const std::string& text);
  // A figure: printed as "  key: value unit" unless --json; always part of the JSON object.
  void Figure(const std::string& key, double value, const std::string& unit = "");
  // A string-valued entry of the JSON object (e.g. the comparator that was unavailable).
  void Note(const std::string& key, const std::string& value);
  // Prints the JSON object when --json.
  void Finish();

  const std::map<std::string, double>& figures() const { return figures_; }

 private:
  bool json_;
  std::vector<std::string> order_;
  std::map<std::string, double> figures_;
  std::map<std::string, std::string> notes_;
};

struct Benchmark {
  std::string name;         // as typed after `brhpo bench`
  std::string description;  // one line for --help
  std::function<void(const Options&, Report&)> run;
};

void Register(Benchmark benchmark);
const std::vector<Benchmark>& All();
const Benchmark* Find(const std::string& name);

// Registers every benchmark of the build (idempotent). Each module's benchmark file provides
// one of the functions below.
void RegisterAllBenchmarks();
void RegisterPhysicsBenchmarks();  // bench_physics.cc
void RegisterEnvBenchmarks();      // bench_envs.cc
void RegisterSacBenchmarks();      // bench_sac.cc
void RegisterTrainBenchmarks();    // bench_train.cc
void RegisterRenderBenchmarks();   // bench_render.cc

// Time helpers: seconds since an arbitrary epoch (steady clock).
double NowSeconds();

// printf-style formatting into a string (for Report::Line).
std::string Fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));

// CPU seconds used by this process so far (all threads). On a shared machine a wall-clock rate
// depends on the other jobs; a rate per CPU-second hardly does. Inline so that the LibTorch
// comparator module, which does not link this library, can use it too.
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace brhpo::bench
