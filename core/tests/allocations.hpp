// Counting the process's heap allocations, for the no-allocation tests: the test executable interposes malloc and
// its kin (allocations.cpp), so every allocation counts, Eigen's, Pinocchio's and the standard library's, in the
// Release build of the library that the Python module links. Stronger than EIGEN_RUNTIME_NO_MALLOC, which sees
// only Eigen's allocations in code compiled with it and with assertions on.
#pragma once

namespace biped_gaits::testing {

/// The heap allocations made since the process started (malloc, calloc, realloc, the aligned ones).
long allocations();

/// The heap allocations that call() makes.
template <typename Call>
long allocations_of(const Call &call) {
  const long before = allocations();
  call();
  return allocations() - before;
}

}  // namespace biped_gaits::testing
