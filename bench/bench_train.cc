// Benchmarks of issue 6. Placeholder until that issue lands.
#include "bench/bench.h"

namespace brhpo::bench {

void RegisterTrainBenchmarks() {}

}  // namespace brhpo::bench
