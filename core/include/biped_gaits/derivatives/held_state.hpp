// Tangents of one constrained state (a transition's): the held contacts' motion at (q, v) and the tangents of
// q and v that hold them, `derivatives.held_state_tangents` (HeldContacts.at + constrained_tangents).
#pragma once

#include <optional>

#include "biped_gaits/derivatives/passes.hpp"

namespace biped_gaits {

struct HeldStateTangents {
  Matrix dq;                 ///< (nv, n)
  std::optional<Matrix> dv;  ///< (nv, n), with rates
};

/// At (q, v) (nv each) with `contacts` held: dq from `configuration` (nv, n) if given, else from the
/// coordinates' tangent (k, n) and `held_position` (m, n) or fixed points; dv from the rates' tangent (k, n).
HeldStateTangents held_state_tangents(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                                      const Vector &q, const Vector &v, const Matrix &selectors,
                                      const Matrix *coordinates, const Matrix *rates, const Matrix *held_position,
                                      const Matrix *configuration);

/// The velocity (nv) at q with `contacts` held and `selectors v = rates`: `transitions.held_velocity`; empty
/// where the held system is singular (the reference's least squares takes over).
std::optional<Vector> held_velocity(const Model &model, Data &data, const std::vector<HeldRows> &contacts,
                                    const Vector &q, const Matrix &selectors, const Vector &rates);

}  // namespace biped_gaits
