// Benchmarks of issue 4. Placeholder until that issue lands.
#include "bench/bench.h"

namespace brhpo::bench {

void RegisterEnvBenchmarks() {}

}  // namespace brhpo::bench
