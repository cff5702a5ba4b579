// The tangents of one constrained state (held_state.hpp).
#include "biped_gaits/derivatives/held_state.hpp"

#include <Eigen/LU>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>

#include "biped_gaits/linear.hpp"
#include "biped_gaits/derivatives/point_motion.hpp"

namespace biped_gaits {

HeldStateTangents held_state_tangents(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                                      const Vector &q, const Vector &v, const Matrix &selectors,
                                      const Matrix *coordinates, const Matrix *rates, const Matrix *held_position,
                                      const Matrix *configuration) {
  std::vector<int> frames, rows;
  for (const auto &contact : contacts) {
    frames.push_back(contact.frame);
    rows.push_back(contact.rows);
  }
  const Vector zero = Vector::Zero(model.nv);
  const auto records = record_motion(model, data, q.transpose(), v.transpose(), zero.transpose(), frames, false,
                                     nullptr);
  HeldRowsMotion held;
  for (std::size_t i = 0; i < frames.size(); ++i)
    held.add(PointMotion(FrameRecord::of(records, static_cast<Eigen::Index>(i), 0, 1, v, zero)), rows[i]);
  const Eigen::Index n = configuration != nullptr ? configuration->cols() : coordinates->cols();
  HeldSystem system(n);
  system.factor(held.jacobian, selectors);
  Tangent9 dq(kNv, n);
  if (configuration != nullptr)
    dq = *configuration;
  else
    system.configuration(*coordinates, held_position, dq);
  HeldStateTangents out;
  out.dq = dq;
  if (rates != nullptr) {
    Tangent9 dv(kNv, n);
    system.velocity(held.velocity_q, dq, *rates, dv);
    out.dv = dv;
  }
  return out;
}

std::optional<Vector> held_velocity(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                                    const Vector &q, const Matrix &selectors, const Vector &rates) {
  const Eigen::Index nv = model.nv;
  pinocchio::computeJointJacobians(model, data, q);
  pinocchio::updateFramePlacements(model, data);
  Matrix system(nv, nv);
  const Eigen::Index row = write_held_rows(model, data, contacts, system);
  system.bottomRows(nv - row) = selectors;
  Vector rhs = Vector::Zero(nv);
  rhs.tail(nv - row) = rates;
  const Eigen::PartialPivLU<Matrix> lu(system);
  if (singular(lu)) return std::nullopt;
  return Vector(lu.solve(rhs));
}

}  // namespace biped_gaits
