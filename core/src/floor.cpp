// Pinocchio's floor (floor.hpp).
#include "biped_gaits/floor.hpp"

#include <algorithm>
#include <ctime>

#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>

namespace biped_gaits {
namespace {

/// The process's CPU time, s (the machine may be shared: wall time would count the others' work).
double cpu_time() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

void floor_pass(const Model &model, Data &data, const std::vector<int> &feet, const Matrix &q, const Matrix &v,
                const Matrix &a) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv);
  Vector qk(model.nq), vk(model.nv), ak(model.nv);
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    qk = q.row(k).transpose();
    vk = v.row(k).transpose();
    ak = a.row(k).transpose();
    pinocchio::rnea(model, data, qk, vk, ak);
    pinocchio::computeRNEADerivatives(model, data, qk, vk, ak);
    pinocchio::computeJointJacobians(model, data, qk);
    for (const int frame : feet) {
      jacobian.setZero();
      pinocchio::getFrameJacobian(model, data, static_cast<pinocchio::FrameIndex>(frame),
                                  pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
    }
    pinocchio::computeCentroidalMomentum(model, data, qk, vk);
  }
}

double floor_seconds(const Model &model, Data &data, const std::vector<int> &feet, const Matrix &q,
                     const Matrix &v, const Matrix &a, int repeats) {
  floor_pass(model, data, feet, q, v, a);
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const double began = cpu_time();
    floor_pass(model, data, feet, q, v, a);
    times.push_back(cpu_time() - began);
  }
  std::sort(times.begin(), times.end());
  const std::size_t half = times.size() / 2;
  return times.size() % 2 == 1 ? times[half] : 0.5 * (times[half - 1] + times[half]);
}

}  // namespace biped_gaits
