// A counter of every heap allocation of a test binary: operator new (replaced in
// counting_allocator.cc) and malloc & co. (the binary is linked with the linker's --wrap, which
// also catches the allocations Eigen makes from code inlined into our static libraries). Link it
// with brhpo_count_allocations(target) (tests/CMakeLists.txt).
#pragma once

namespace brhpo::testing {

// Counts allocations from construction to destruction (one counter at a time).
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const;  // allocations so far
};

}  // namespace brhpo::testing
