// Benchmarks of issue 5. Placeholder until that issue lands.
#include "bench/bench.h"

namespace brhpo::bench {

void RegisterSacBenchmarks() {}

}  // namespace brhpo::bench
