// Benchmarks of issue 7. Placeholder until that issue lands.
#include "bench/bench.h"

namespace brhpo::bench {

void RegisterRenderBenchmarks() {}

}  // namespace brhpo::bench
