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
  std::vector<PointMotion> motions;
  for (std::size_t i = 0; i < frames.size(); ++i)
    motions.emplace_back(FrameRecord::of(records, static_cast<Eigen::Index>(i), 0, 1, v, zero));
  const HeldRowsMotion held(motions, rows);
  const HeldSystem system(held.jacobian, selectors);
  HeldStateTangents out;
  out.dq = configuration != nullptr ? *configuration : system.configuration(*coordinates, held_position);
  if (rates != nullptr) out.dv = system.velocity(held.velocity_q, out.dq, *rates);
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
