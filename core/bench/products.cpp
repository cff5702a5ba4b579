// The product of a fixed-height matrix by a tangent of n columns (products.hpp) against Eigen's two ways: its
// coefficient-based lazyProduct and its blocked GEMM, at (9, 9) by (9, 30), the size of a sample's tangents in a
// phase. Prints the CPU time of each, median of 21 runs of 20000 products. usage: products_benchmark
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/products.hpp"

namespace {

double cpu_time() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// The median CPU ns of `product()` over 21 runs of 20000 calls.
template <typename Product>
double nanoseconds(const Product &product) {
  constexpr int kCalls = 20000;
  std::vector<double> runs;
  for (int run = 0; run < 21; ++run) {
    const double began = cpu_time();
    for (int i = 0; i < kCalls; ++i) product();
    runs.push_back(1e9 * (cpu_time() - began) / kCalls);
  }
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

}  // namespace

int main() {
  using namespace biped_gaits;
  constexpr Eigen::Index kColumns = 30;
  std::srand(0);
  const Matrix9 lhs = Matrix9::Random();
  const Tangent9 rhs = Tangent9::Random(kNv, kColumns);
  Tangent9 out(kNv, kColumns);
  const auto kept = [&] { asm volatile("" : : "r"(out.data()) : "memory"); };  // the product is not optimized away
  const double column = nanoseconds([&] { multiply(lhs, rhs, out); kept(); });
  const double lazy = nanoseconds([&] { out.noalias() = lhs.lazyProduct(rhs); kept(); });
  const double gemm = nanoseconds([&] { out.noalias() = lhs * rhs; kept(); });
  std::printf("(9, 9) by (9, %ld): column products %.0f ns, lazyProduct %.0f ns, GEMM %.0f ns: %.2f and %.2f times\n",
              static_cast<long>(kColumns), column, lazy, gemm, column / lazy, column / gemm);
  return 0;
}
