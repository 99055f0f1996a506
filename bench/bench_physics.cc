// Benchmarks of issue 3. Placeholder until that issue lands.
#include "bench/bench.h"

namespace brhpo::bench {

void RegisterPhysicsBenchmarks() {}

}  // namespace brhpo::bench
