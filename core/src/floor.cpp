// Pinocchio's floor (floor.hpp).
#include "biped_gaits/floor.hpp"

#include <algorithm>
#include <ctime>

#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/frames-derivatives.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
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

void flat_foot_calls_pass(const Model &model, Data &data, int contact, const std::vector<int> &points, const Matrix &q,
                          const Matrix &v, const Matrix &a) {
  using Matrix6x = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  Matrix6x jacobian(6, model.nv), partials[4] = {jacobian, jacobian, jacobian, jacobian};
  Vector qk(model.nq), vk(model.nv), ak(model.nv);
  const Vector zero = Vector::Zero(model.nv);
  const auto held = static_cast<pinocchio::FrameIndex>(contact);
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    qk = q.row(k).transpose();
    vk = v.row(k).transpose();
    ak = a.row(k).transpose();
    // held_motion: the held rows and the swing points, then the drift of the held frame
    pinocchio::computeJointJacobians(model, data, qk);
    jacobian.setZero();
    pinocchio::getFrameJacobian(model, data, held, pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
    pinocchio::updateFramePlacements(model, data);
    for (const int point : points) {
      jacobian.setZero();
      pinocchio::getFrameJacobian(model, data, static_cast<pinocchio::FrameIndex>(point),
                                  pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
    }
    pinocchio::forwardKinematics(model, data, qk, vk, zero);
    pinocchio::getFrameClassicalAcceleration(model, data, held, pinocchio::LOCAL_WORLD_ALIGNED);
    // record_motion: the held frame's partials and the inverse dynamics' derivatives
    pinocchio::computeForwardKinematicsDerivatives(model, data, qk, vk, ak);
    for (auto &partial : partials) partial.setZero();
    pinocchio::getFrameAccelerationDerivatives(model, data, held, pinocchio::LOCAL, partials[0], partials[1],
                                               partials[2], partials[3]);
    pinocchio::updateFramePlacement(model, data, held);
    pinocchio::computeRNEADerivatives(model, data, qk, vk, ak);
  }
}

double median_seconds(const std::function<void()> &pass, int repeats) {
  pass();
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const double began = cpu_time();
    pass();
    times.push_back(cpu_time() - began);
  }
  std::sort(times.begin(), times.end());
  const std::size_t half = times.size() / 2;
  return times.size() % 2 == 1 ? times[half] : 0.5 * (times[half - 1] + times[half]);
}

double floor_seconds(const Model &model, Data &data, const std::vector<int> &feet, const Matrix &q,
                     const Matrix &v, const Matrix &a, int repeats) {
  return median_seconds([&] { floor_pass(model, data, feet, q, v, a); }, repeats);
}

}  // namespace biped_gaits
