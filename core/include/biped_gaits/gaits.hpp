// A gait's half step in one call (`biped_gaits.motion.gaits.half_step`): the touchdown, heel-off and end-of-double-
// support states from the parameters, the phases in time order, the impact, the clearance and the boundary rows,
// assembled into what the NLP reads: the criterion (32), the duration, the step length and every inequality, with
// their derivatives along a tangent of the parameters. A model built once per robot, gait, options and grid
// (`HalfStepModel`), a data that owns Pinocchio's workspace and the outputs (`HalfStepData`).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/constraints/phase.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/phases/double_support.hpp"
#include "biped_gaits/phases/flat_foot.hpp"
#include "biped_gaits/phases/toe_rotation.hpp"
#include "biped_gaits/polynomials.hpp"
#include "biped_gaits/transitions/impact.hpp"

namespace biped_gaits {

/// A row of Table 1 (`gaits.GaitSpec`).
struct GaitSpec {
  bool toe_rotation, double_support, impact;
};

/// Where a block of the parameter vector starts and how long it is (`gaits.Layout`); size 0 when the gait has none.
struct Block {
  Eigen::Index start = 0, size = 0;
};

/// The blocks of `gaits.layout`, by name (the module table of `gaits`).
struct GaitBlocks {
  Block step, touchdown, touchdown_rates, heel_off, heel_off_rates, duration, middle, log_initial_rate, ds_final,
      ds_final_rates, ds_duration, front_force;
  Eigen::Index size = 0;
};

/// A flat-foot or double-support grid in normalized time (`quadrature.PhaseGrid`) with its polynomial basis.
struct TimeGrid {
  Basis basis;
  Vector tau, weights;
};

/// A toe rotation's grid in s, with its cubic basis.
struct PathGrid {
  Basis basis;
  ToeGrid grid;
};

/// The flat-foot impact at the end of gaits 1 and 4 (`transitions.flat_impact`), with its rows' scales.
struct ImpactModel {
  ImpactFrames frames;
  double momentum;     ///< m times `IMPULSE_SPEED_SCALE`, kg m/s
  double sole_length;  ///< the landing sole's toe plus heel length, m
  double friction;
};

/// Everything a half step of one gait on one robot, with one set of options and grids, is built from.
struct HalfStepModel {
  GaitSpec spec;
  GaitBlocks blocks;
  std::array<bool, 5> free;  ///< which chart coordinates are free at touchdown (`gaits._free_coordinates`)
  LegGeometry stance, swing;
  double toe_length;  ///< the stance foot's, m: its toe is at (toe_length, 0)
  double leg_length;  ///< m
  std::vector<int> exchange;  ///< `Biped.exchange_index`: the legs' roles swapped (eq. (18))
  std::vector<HeldRows> touch_contacts, flat_stance, ds_contacts;
  Matrix touch_selectors, joint_rows, path_selectors, chart_selectors;  ///< (k, nv) each (`gaits.HalfStepModel`)
  Limits limits;
  double min_normal;
  FlatFootFrames flat_frames;
  double heel_length;  ///< the stance foot's, m
  ToeFrames toe_frames;
  double momentum_scale, rate_floor;  ///< m l^2; the floor of sigma^2 and I (`toe_rotation.MIN_RATE_SQUARED`)
  DoubleSupportFrames ds_frames;
  ImpactModel impact;
  double clearance;        ///< the swing foot's lift at mid-swing, m
  bool clearance_in_time;  ///< the sinusoid's profile: in time, or in each swing point's x
  double min_toe_rotation;  ///< s; 0 for none
  TimeGrid flat_grid, ds_grid;
  PathGrid toe_grid;
};

/// A half step's model described field by field, as `gaits.CompiledHalfStep` and the C++ tests' fixtures give it:
/// each name (a tuple's parts are `name.0`, `name.1`, ...) with its numbers as a matrix (a vector or an index list
/// a column, a number 1 x 1).
using Fields = std::map<std::string, Matrix>;

/// The model of `fields`; throws std::invalid_argument naming a field that is missing or of the wrong size.
HalfStepModel half_step_model(const Fields &fields);

/// What an evaluation gives the NLP (`gaits.HalfStep`'s `cost`, `duration`, `step`, `inequalities`, `regular`
/// and, with a tangent of the parameters (n, w), the derivatives along its w columns).
struct HalfStepValues {
  double cost = 0.0;      ///< N^2 m s (eq. (32))
  double duration = 0.0;  ///< T, s
  double step = 0.0;      ///< d, m
  bool regular = true;    ///< every toe rotation's time law exists (eq. (24))
  Vector inequalities;    ///< (m): phases in time order, then the boundary rows, feasible where <= 0
  Vector cost_gradient, duration_gradient, step_tangent;  ///< (w)
  Matrix inequality_jacobian;  ///< (m, w)
  Matrix cost_gauss_newton;    ///< (w, w): `HalfStep.cost_gauss_newton`
};

/// The workspace of the evaluations of one model: Pinocchio's data and the outputs.
struct HalfStepData {
  explicit HalfStepData(const Model &model) : pinocchio(model) {}
  Data pinocchio;
  HalfStepValues values;
};

/// Evaluate the half step at the parameters `x` (n) into `data.values`, with the derivatives along `tangents`
/// (n, w) if given. False where a held system is singular: the Python reference, which solves it in least
/// squares, takes over.
bool evaluate_half_step(const Model &model, const HalfStepModel &half_step, HalfStepData &data, const Vector &x,
                        const Matrix *tangents);

}  // namespace biped_gaits
