// Pinocchio's floor in C++ (biped_gaits/floor.hpp) on each robot of the fixtures: the CPU time of the calls that
// any evaluation with derivatives makes at a sample, at 60 random states (gait 6's samples), median of 200 passes.
// usage: BIPED_GAITS_FIXTURES=FOLDER floor_benchmark
#include <cstdio>

#include "fixture.hpp"
#include "biped_gaits/floor.hpp"

int main() {
  using namespace biped_gaits;
  constexpr int kSamples = 60, kRepeats = 200;
  std::srand(0);
  for (const auto &name : testing::kRobots) {
    const auto robot = testing::load(name);
    Data data(robot.model);
    const Matrix q = 0.1 * Matrix::Random(kSamples, robot.model.nq), v = Matrix::Random(kSamples, robot.model.nv),
                 a = Matrix::Random(kSamples, robot.model.nv);
    const double seconds = floor_seconds(robot.model, data, {robot.frame("left_toe"), robot.frame("right_toe")}, q,
                                         v, a, kRepeats);
    std::printf("%-8s Pinocchio's floor %.2f us a sample (C++, median of %d passes over %d states)\n", name.c_str(),
                1e6 * seconds / kSamples, kRepeats, kSamples);
  }
  return 0;
}
