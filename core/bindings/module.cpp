// biped_gaits.motion._core: the compiled passes (passes.hpp) for the Python package, through boost::python and
// eigenpy, the stack of Pinocchio's own bindings, so that a `pinocchio.Model` and `Data` cross unchanged.
#include <optional>

#include <malloc.h>

#include <boost/python.hpp>
#include <eigenpy/eigenpy.hpp>

#include "biped_gaits/charts.hpp"
#include "biped_gaits/constraints/clearance.hpp"
#include "biped_gaits/derivatives/columns.hpp"
#include "biped_gaits/phases/double_support.hpp"
#include "biped_gaits/phases/flat_foot.hpp"
#include "biped_gaits/floor.hpp"
#include "biped_gaits/gaits.hpp"
#include "biped_gaits/derivatives/held_state.hpp"
#include "biped_gaits/transitions/impact.hpp"
#include "biped_gaits/linear.hpp"
#include "biped_gaits/derivatives/passes.hpp"
#include "biped_gaits/phases/toe_rotation.hpp"

namespace bp = boost::python;
using namespace biped_gaits;

namespace {

std::vector<int> integers(const bp::object &sequence) {
  std::vector<int> out;
  for (bp::ssize_t i = 0; i < bp::len(sequence); ++i) out.push_back(bp::extract<int>(sequence[i]));
  return out;
}

/// A matrix argument that may be None.
std::optional<Matrix> optional_matrix(const bp::object &value) {
  if (value.is_none()) return std::nullopt;
  return Matrix(bp::extract<Matrix>(value));
}

/// A leg from the Python side's tuple (hip, knee, ankle, hip_point, thigh, shank, thigh_angle0, shank_angle0,
/// toe_from_ankle, heel_from_ankle): `charts.leg_geometry`.
LegGeometry leg_geometry(const bp::object &leg) {
  const auto point = [&](int i) {
    const Vector value = bp::extract<Vector>(leg[i]);
    return Eigen::Vector2d(value[0], value[1]);
  };
  return {bp::extract<int>(leg[0]), bp::extract<int>(leg[1]), bp::extract<int>(leg[2]), point(3),
          bp::extract<double>(leg[4]), bp::extract<double>(leg[5]), bp::extract<double>(leg[6]),
          bp::extract<double>(leg[7]), point(8), point(9)};
}

Limits limits_of(const bp::object &limits) {
  return {bp::extract<Vector>(limits[0]), bp::extract<Vector>(limits[1]), bp::extract<Vector>(limits[2]),
          bp::extract<Vector>(limits[3]), bp::extract<double>(limits[4]), bp::extract<double>(limits[5])};
}

Basis basis_of(const bp::object &basis) {
  return {bp::extract<Matrix>(basis[0]), bp::extract<Matrix>(basis[1]), bp::extract<Matrix>(basis[2])};
}

ToeFrames toe_frames(int toe, const bp::object &toe_chain, const Vector &toe_point, const bp::object &swing,
                     double weight) {
  return {toe, integers(toe_chain), Eigen::Vector2d(toe_point[0], toe_point[1]), integers(swing), weight};
}

bp::object held_state_tangents_py(const Model &model, Data &data, const bp::object &frames, const bp::object &rows,
                                  const Vector &q, const Vector &v, const Matrix &selectors,
                                  const bp::object &coordinates, const bp::object &rates,
                                  const bp::object &held_position, const bp::object &configuration) {
  std::vector<HeldRows> contacts;
  const auto frame_ids = integers(frames), row_counts = integers(rows);
  for (std::size_t i = 0; i < frame_ids.size(); ++i) contacts.push_back({frame_ids[i], row_counts[i]});
  const auto given_coordinates = optional_matrix(coordinates), given_rates = optional_matrix(rates),
             given_position = optional_matrix(held_position), given_configuration = optional_matrix(configuration);
  const auto pointer = [](const std::optional<Matrix> &m) { return m ? &*m : nullptr; };
  const auto out = held_state_tangents(model, data, contacts, q, v, selectors, pointer(given_coordinates),
                                       pointer(given_rates), pointer(given_position), pointer(given_configuration));
  if (!out.dv) return bp::make_tuple(out.dq);
  return bp::make_tuple(out.dq, *out.dv);
}

/// The entries every phase's dict holds: its samples' times, weights, q, v, a and torques.
bp::dict phase_entries(const Vector &t, const Vector &weights, const Matrix &q, const Matrix &v, const Matrix &a,
                       const Matrix &tau) {
  bp::dict out;
  out["t"] = t;
  out["weights"] = weights;
  out["q"] = q;
  out["v"] = v;
  out["a"] = a;
  out["tau"] = tau;
  return out;
}

/// The tangents every phase's dict holds with derivatives, on all the parameters: the effort's gradient, the
/// weights' and times' tangents, those of the torques (N 6, n), and those of q and v at the phase's end (nv, n),
/// the next phase's start (the samples' own are not needed on the Python side).
void tangent_entries(bp::dict &out, const TangentColumns &columns, const Vector &effort, const Matrix &d_weights,
                     const Matrix &times, const Matrix &dq, const Matrix &dv, const Matrix &dtau) {
  out["effort"] = columns.expand(effort);
  out["d_weights"] = columns.expand(d_weights);
  out["times"] = columns.expand(times);
  out["final_dq"] = columns.expand(Matrix(dq.bottomRows(kNv)));
  out["final_dv"] = columns.expand(Matrix(dv.bottomRows(kNv)));
  out["dtau"] = columns.expand(dtau);
}

bp::object toe_rotation_phase_py(const Model &model, Data &data, const bp::object &stance, const bp::tuple &toe,
                                 const Matrix &selectors, const bp::object &limits, const bp::tuple &settings,
                                 const bp::object &basis, const bp::tuple &grid, const bp::tuple &boundary,
                                 const bp::object &tangents) {
  const ToeFrames frames = toe_frames(bp::extract<int>(toe[0]), toe[1], bp::extract<Vector>(toe[2]), toe[3],
                                      bp::extract<double>(toe[4]));
  const ToeGrid steps{bp::extract<Vector>(grid[0]), bp::extract<Vector>(grid[1]), bp::extract<Matrix>(grid[2]),
                      integers(grid[3])};
  ToeBoundary given{bp::extract<Vector>(boundary[0]), bp::extract<Vector>(boundary[1]),
                    bp::extract<Vector>(boundary[2]), bp::extract<Vector>(boundary[3]),
                    bp::extract<double>(boundary[4]), bp::extract<double>(boundary[5])};
  Matrix d_start_q, d_start_v, d_end_path, d_end_slope;
  Vector d_initial_rate, d_t0;
  if (!tangents.is_none()) {
    d_start_q = bp::extract<Matrix>(tangents[0]);
    d_start_v = bp::extract<Matrix>(tangents[1]);
    d_end_path = bp::extract<Matrix>(tangents[2]);
    d_end_slope = bp::extract<Matrix>(tangents[3]);
    d_initial_rate = bp::extract<Vector>(tangents[4]);
    d_t0 = bp::extract<Vector>(tangents[5]);
    given.d_start_q = &d_start_q;
    given.d_start_v = &d_start_v;
    given.d_end_path = &d_end_path;
    given.d_end_slope = &d_end_slope;
    given.d_initial_rate = &d_initial_rate;
    given.d_t0 = &d_t0;
  }
  const TangentColumns columns({&d_start_q, &d_start_v, &d_end_path, &d_end_slope}, {&d_initial_rate, &d_t0});
  if (!tangents.is_none())
    columns.compress_in_place(d_start_q, d_start_v, d_end_path, d_end_slope, d_initial_rate, d_t0);
  const auto phase = toe_rotation_phase(model, data, leg_geometry(stance), frames, selectors, limits_of(limits),
                                        bp::extract<double>(settings[0]), bp::extract<double>(settings[1]),
                                        bp::extract<double>(settings[2]), basis_of(basis), steps, given);
  if (!phase) return bp::object();
  bp::dict out = phase_entries(phase->t, phase->weights, phase->q, phase->v, phase->a, phase->dynamics.tau);
  out["force"] = phase->dynamics.force;
  out["points"] = phase->points;
  out["duration"] = phase->duration;
  out["actuators"] = phase->actuators;
  out["joint_range"] = phase->joint_range;
  out["support"] = phase->support;
  out["heel_above_ground"] = phase->heel_above_ground;
  out["path_inertia"] = phase->path_inertia;
  out["path_momentum"] = phase->path_momentum;
  if (tangents.is_none()) return out;
  out["d_actuators"] = columns.expand(phase->d_actuators);
  out["d_joint_range"] = columns.expand(phase->d_joint_range);
  out["d_support"] = columns.expand(phase->d_support);
  out["d_heel_above_ground"] = columns.expand(phase->d_heel_above_ground);
  out["d_path_inertia"] = columns.expand(phase->d_path_inertia);
  out["d_path_momentum"] = columns.expand(phase->d_path_momentum);
  out["d_duration"] = columns.expand(phase->d_duration);
  tangent_entries(out, columns, phase->effort, phase->d_weights, phase->times, phase->dq, phase->dv,
                  phase->dynamics.dtau);
  out["d_points"] = columns.expand(phase->d_points);
  return out;
}

bp::tuple impact_py(const Model &model, Data &data, int landing, const bp::object &landing_chain,
                    const bp::object &leaving, const bp::object &approaching, const Vector &q, const Vector &v_minus,
                    const bp::object &dq, const bp::object &dv_minus) {
  const ImpactFrames frames{landing, integers(landing_chain), integers(leaving), integers(approaching)};
  const auto at = impact(model, data, frames, q, v_minus);
  const auto values = bp::make_tuple(at.v_plus, at.impulse, at.landing, at.take_off, at.approach);
  if (dq.is_none()) return bp::make_tuple(values, bp::object());
  const auto tangents = impact_tangents(model, data, frames, q, v_minus, at, bp::extract<Matrix>(dq),
                                        bp::extract<Matrix>(dv_minus));
  return bp::make_tuple(values, bp::make_tuple(tangents.dv_plus, tangents.dimpulse, tangents.dtake_off,
                                               tangents.dapproach));
}

bp::tuple double_contact_configuration_py(const bp::object &rear, const bp::object &fore, int nq, double step,
                                          const Matrix &chart) {
  const auto out = double_contact_configuration(leg_geometry(rear), leg_geometry(fore), nq, step, chart);
  return bp::make_tuple(out.q, out.margin);
}

Matrix reach_margin_gradient_py(const bp::object &rear, const bp::object &fore, double step, const Matrix &chart) {
  return reach_margin_gradient(leg_geometry(rear), leg_geometry(fore), step, chart);
}

bp::object flat_foot_phase_py(const Model &model, Data &data, const bp::object &stance, int toe,
                              const bp::object &toe_chain, double toe_x, double heel_length, const bp::object &swing,
                              const bp::object &limits, double min_normal, const bp::object &basis, const Vector &tau,
                              const Vector &weights, const bp::tuple &boundary, const bp::object &tangents) {
  FlatFootBoundary given{bp::extract<Vector>(boundary[0]), bp::extract<Vector>(boundary[1]),
                         bp::extract<Vector>(boundary[2]), bp::extract<Vector>(boundary[3]),
                         bp::extract<Vector>(boundary[4]), bp::extract<double>(boundary[5]),
                         bp::extract<double>(boundary[6])};
  Matrix d_start_q, d_start_v, d_middle, d_end_q, d_end_v;
  Vector d_duration, d_t0;
  if (!tangents.is_none()) {
    d_start_q = bp::extract<Matrix>(tangents[0]);
    d_start_v = bp::extract<Matrix>(tangents[1]);
    d_middle = bp::extract<Matrix>(tangents[2]);
    d_end_q = bp::extract<Matrix>(tangents[3]);
    d_end_v = bp::extract<Matrix>(tangents[4]);
    d_duration = bp::extract<Vector>(tangents[5]);
    d_t0 = bp::extract<Vector>(tangents[6]);
    given.d_start_q = &d_start_q;
    given.d_start_v = &d_start_v;
    given.d_middle = &d_middle;
    given.d_end_q = &d_end_q;
    given.d_end_v = &d_end_v;
    given.d_duration = &d_duration;
    given.d_t0 = &d_t0;
  }
  const TangentColumns columns({&d_start_q, &d_start_v, &d_middle, &d_end_q, &d_end_v}, {&d_duration, &d_t0});
  if (!tangents.is_none())
    columns.compress_in_place(d_start_q, d_start_v, d_middle, d_end_q, d_end_v, d_duration, d_t0);
  const auto phase = flat_foot_phase(model, data, leg_geometry(stance),
                                     {toe, integers(toe_chain), toe_x, integers(swing)}, heel_length,
                                     limits_of(limits), min_normal, basis_of(basis), tau, weights, given);
  if (!phase) return bp::object();
  const auto &s = phase->samples;
  bp::dict out = phase_entries(phase->t, phase->weights, phase->q, s.v, s.a, s.tau);
  out["force"] = s.force;
  out["cop"] = s.cop;
  out["points"] = s.points;
  out["actuators"] = phase->actuators;
  out["joint_range"] = phase->joint_range;
  out["support"] = phase->support;
  out["zmp"] = phase->zmp;
  if (tangents.is_none()) return out;
  out["d_actuators"] = columns.expand(phase->d_actuators);
  out["d_joint_range"] = columns.expand(phase->d_joint_range);
  out["d_support"] = columns.expand(phase->d_support);
  out["d_zmp"] = columns.expand(phase->d_zmp);
  tangent_entries(out, columns, phase->effort, phase->d_weights, phase->times, s.dq, s.dv, s.dtau);
  out["d_points"] = columns.expand(s.dpoints);
  return out;
}

bp::object double_support_phase_py(const Model &model, Data &data, const bp::tuple &legs, const bp::tuple &contacts,
                                   const Matrix &selectors, const bp::object &limits, double min_normal,
                                   double leg_scale, const bp::object &basis, const Vector &tau, const Vector &weights,
                                   const bp::tuple &boundary, const bp::object &tangents) {
  const DoubleSupportFrames frames{bp::extract<int>(contacts[0]), bp::extract<int>(contacts[1]),
                                   integers(contacts[2]), integers(contacts[3])};
  const Vector front = bp::extract<Vector>(boundary[7]);
  DoubleSupportBoundary given{bp::extract<Vector>(boundary[0]), bp::extract<Vector>(boundary[1]),
                              bp::extract<Vector>(boundary[2]), bp::extract<Vector>(boundary[3]),
                              bp::extract<double>(boundary[4]), bp::extract<double>(boundary[5]),
                              bp::extract<double>(boundary[6]), Eigen::Vector3d(front[0], front[1], front[2])};
  Matrix d_start_q, d_start_v, d_end_chart, d_end_rates, d_front_force;
  Vector d_duration, d_t0, d_step;
  if (!tangents.is_none()) {
    d_start_q = bp::extract<Matrix>(tangents[0]);
    d_start_v = bp::extract<Matrix>(tangents[1]);
    d_end_chart = bp::extract<Matrix>(tangents[2]);
    d_end_rates = bp::extract<Matrix>(tangents[3]);
    d_duration = bp::extract<Vector>(tangents[4]);
    d_t0 = bp::extract<Vector>(tangents[5]);
    d_step = bp::extract<Vector>(tangents[6]);
    d_front_force = bp::extract<Matrix>(tangents[7]);
    given.d_start_q = &d_start_q;
    given.d_start_v = &d_start_v;
    given.d_end_chart = &d_end_chart;
    given.d_end_rates = &d_end_rates;
    given.d_duration = &d_duration;
    given.d_t0 = &d_t0;
    given.d_step = &d_step;
    given.d_front_force = &d_front_force;
  }
  const TangentColumns columns({&d_start_q, &d_start_v, &d_end_chart, &d_end_rates, &d_front_force},
                               {&d_duration, &d_t0, &d_step});
  if (!tangents.is_none())
    columns.compress_in_place(d_start_q, d_start_v, d_end_chart, d_end_rates, d_front_force, d_duration, d_t0, d_step);
  const auto phase = double_support_phase(model, data, leg_geometry(legs[0]), leg_geometry(legs[1]), frames,
                                          selectors, limits_of(limits), min_normal, leg_scale, basis_of(basis), tau,
                                          weights, given);
  if (!phase) return bp::object();
  const auto &s = phase->samples;
  bp::dict out = phase_entries(phase->t, phase->weights, phase->q, s.v, s.a, s.tau);
  out["back_force"] = s.back_force;
  out["front_force"] = s.front_force;
  out["actuators"] = phase->actuators;
  out["joint_range"] = phase->joint_range;
  out["back_support"] = phase->back_support;
  out["front_support"] = phase->front_support;
  out["feet_above_ground"] = phase->feet_above_ground;
  out["reach"] = phase->reach;
  if (tangents.is_none()) return out;
  out["d_actuators"] = columns.expand(phase->d_actuators);
  out["d_joint_range"] = columns.expand(phase->d_joint_range);
  out["d_back_support"] = columns.expand(phase->d_back_support);
  out["d_front_support"] = columns.expand(phase->d_front_support);
  out["d_feet_above_ground"] = columns.expand(phase->d_feet_above_ground);
  out["d_reach"] = columns.expand(phase->d_reach);
  tangent_entries(out, columns, phase->effort, phase->d_weights, phase->times, s.dq, s.dv, s.dtau);
  return out;
}

bp::tuple clearance_py(bool in_time, const Vector &start, const Vector &end, const bp::object &start_tangent,
                       const bp::object &end_tangent, double height, int first, int last, const Vector &t,
                       const Matrix &points, const bp::object &points_tangent, const bp::object &times) {
  const auto d_start = optional_matrix(start_tangent), d_end = optional_matrix(end_tangent),
             d_points = optional_matrix(points_tangent), d_times = optional_matrix(times);
  const SwingWindow window{in_time, Eigen::Vector2d(start[0], start[1]), Eigen::Vector2d(end[0], end[1]),
                           d_start ? &*d_start : nullptr, d_end ? &*d_end : nullptr};
  const auto rows = clearance(window, height, first, last, t, points, d_points ? &*d_points : nullptr,
                              d_times ? &*d_times : nullptr);
  return bp::make_tuple(rows.values, rows.tangents);
}

bp::object held_velocity_py(const Model &model, Data &data, const bp::object &frames, const bp::object &rows,
                            const Vector &q, const Matrix &selectors, const Vector &rates) {
  std::vector<HeldRows> contacts;
  const auto frame_ids = integers(frames), row_counts = integers(rows);
  for (std::size_t i = 0; i < frame_ids.size(); ++i) contacts.push_back({frame_ids[i], row_counts[i]});
  const auto v = held_velocity(model, data, contacts, q, selectors, rates);
  if (!v) return bp::object();
  return bp::object(*v);
}

double floor_py(const Model &model, Data &data, const bp::object &feet, const Matrix &q, const Matrix &v,
                const Matrix &a, int repeats) {
  return floor_seconds(model, data, integers(feet), q, v, a, repeats);
}

double flat_foot_calls_py(const Model &model, Data &data, int contact, const bp::object &points, const Matrix &q,
                          const Matrix &v, const Matrix &a, int repeats) {
  const auto frames = integers(points);
  return median_seconds([&] { flat_foot_calls_pass(model, data, contact, frames, q, v, a); }, repeats);
}

/// A half step's fields from the Python side's dict of name -> 2-D array (`gaits.CompiledHalfStep`).
Fields fields_of(const bp::dict &description) {
  Fields out;
  const bp::list items = description.items();
  for (bp::ssize_t i = 0; i < bp::len(items); ++i)
    out[bp::extract<std::string>(items[i][0])] = bp::extract<Matrix>(items[i][1]);
  return out;
}

/// A numpy array that takes over `dense`'s storage (moved, not copied), with the numpy C API that eigenpy loaded:
/// (rows,) for a vector, else (rows, cols) in column-major order. The array frees it.
template <typename Dense>
bp::object owned_array(Dense &&dense) {
  using Held = std::decay_t<Dense>;
  auto *held = new Held(std::move(dense));
  npy_intp shape[2] = {held->rows(), held->cols()};
  PyObject *array = eigenpy::call_PyArray_New(eigenpy::getPyArrayType(), Held::ColsAtCompileTime == 1 ? 1 : 2, shape,
                                              NPY_DOUBLE, held->data(), NPY_ARRAY_FARRAY);
  PyObject *owner = PyCapsule_New(held, nullptr, [](PyObject *capsule) {
    delete static_cast<Held *>(PyCapsule_GetPointer(capsule, nullptr));
  });
  PyArray_SetBaseObject(reinterpret_cast<PyArrayObject *>(array), owner);
  return bp::object(bp::handle<>(array));
}

/// `_core.HalfStep`: a half step's model and data on the Python side's model, which it keeps alive.
class HalfStepBinding {
 public:
  HalfStepBinding(const bp::object &model, const bp::dict &description)
      : model_object_(model),
        model_(bp::extract<const Model &>(model)),
        half_step_(half_step_model(fields_of(description))),
        data_(model_) {}

  /// Evaluate at x (n), with derivatives along `tangents` (n, w) unless None: the values, or None where a held
  /// system is singular. The arrays are the evaluation's own, handed over without a copy.
  bp::object evaluate(const Vector &x, const bp::object &tangents) {
    if (x.size() != half_step_.blocks.size) throw std::invalid_argument("x has the wrong length for this gait");
    std::optional<Matrix> seed;
    if (!tangents.is_none()) {
      seed = bp::extract<Matrix>(tangents)();
      if (seed->rows() != x.size()) throw std::invalid_argument("tangents need one row per parameter");
    }
    if (!evaluate_half_step(model_, half_step_, data_, x, seed ? &*seed : nullptr)) return bp::object();
    HalfStepValues &v = data_.values;
    const bp::tuple values =
        bp::make_tuple(v.cost, v.duration, v.step, v.regular, owned_array(std::move(v.inequalities)));
    if (!seed) return values;
    return values + bp::make_tuple(owned_array(std::move(v.step_tangent)), owned_array(std::move(v.cost_gradient)),
                                   owned_array(std::move(v.cost_gauss_newton)),
                                   owned_array(std::move(v.duration_gradient)),
                                   owned_array(std::move(v.inequality_jacobian)));
  }

 private:
  bp::object model_object_;
  const Model &model_;
  HalfStepModel half_step_;
  HalfStepData data_;
};

}  // namespace

/// An exactly singular system raises numpy.linalg.LinAlgError, as the reference's numpy.linalg.solve does.
void raise_linalg_error(const SingularSystem &error) {
  const bp::object linalg = bp::import("numpy.linalg");
  PyErr_SetString(bp::object(linalg.attr("LinAlgError")).ptr(), error.what());
}

/// Keep the evaluation's arrays on the heap. Its tangents are (N nv, n) arrays of up to a few hundred kB, made
/// and freed at every call (the core's, and numpy's copies of them): by default glibc maps such blocks afresh and
/// returns the heap's freed top to the system, and every call faulted its pages in again, a quarter of an
/// evaluation's time (gait 6, perf). Blocks above 64 MB are still mapped, and a free top above 256 MB returned.
void keep_arrays_on_the_heap() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

BOOST_PYTHON_MODULE(_core) {
  keep_arrays_on_the_heap();
  eigenpy::enableEigenPy();
  bp::register_exception_translator<SingularSystem>(&raise_linalg_error);
  bp::import("pinocchio");  // registers the converters of Model and Data
  bp::def("held_state_tangents", &held_state_tangents_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("frames"), bp::arg("rows"), bp::arg("q"), bp::arg("v"),
           bp::arg("selectors"), bp::arg("coordinates"), bp::arg("rates"), bp::arg("held_position"),
           bp::arg("configuration")),
          "derivatives.held_state_tangents at one state: (dq,) or (dq, dv).");
  bp::def("toe_rotation_phase", &toe_rotation_phase_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("stance"), bp::arg("toe"), bp::arg("selectors"),
           bp::arg("limits"), bp::arg("settings"), bp::arg("basis"), bp::arg("grid"), bp::arg("boundary"),
           bp::arg("tangents")),
          "phases.toe_rotation as a dict of arrays; None where a sample's held system is singular.");
  bp::def("held_velocity", &held_velocity_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("frames"), bp::arg("rows"), bp::arg("q"), bp::arg("selectors"),
           bp::arg("rates")),
          "transitions.held_velocity: v (nv), or None where the held system is singular.");
  bp::def("clearance", &clearance_py,
          (bp::arg("in_time"), bp::arg("start"), bp::arg("end"), bp::arg("start_tangent"), bp::arg("end_tangent"),
           bp::arg("height"), bp::arg("first"), bp::arg("last"), bp::arg("t"), bp::arg("points"),
           bp::arg("points_tangent"), bp::arg("times")),
          "constraints.clearance and clearance_tangent of a phase: (values (N', 2), tangents (N' 2, n)).");
  bp::def("impact", &impact_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("landing"), bp::arg("landing_chain"), bp::arg("leaving"),
           bp::arg("approaching"), bp::arg("q"), bp::arg("v_minus"), bp::arg("dq"), bp::arg("dv_minus")),
          "The flat-foot impact of transitions.flat_impact: (values, tangents or None).");
  bp::def("double_contact_configuration", &double_contact_configuration_py,
          (bp::arg("rear"), bp::arg("fore"), bp::arg("nq"), bp::arg("step"), bp::arg("chart")),
          "charts.double_contact_configuration for charts (N, 5): (q (N, nq), margin (N)).");
  bp::def("reach_margin_gradient", &reach_margin_gradient_py,
          (bp::arg("rear"), bp::arg("fore"), bp::arg("step"), bp::arg("chart")),
          "charts.reach_margin_gradient for charts (N, 5): (N, 6).");
  bp::def("flat_foot_phase", &flat_foot_phase_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("stance"), bp::arg("toe"), bp::arg("toe_chain"), bp::arg("toe_x"),
           bp::arg("heel_length"), bp::arg("swing"), bp::arg("limits"), bp::arg("min_normal"), bp::arg("basis"),
           bp::arg("tau"), bp::arg("weights"), bp::arg("boundary"), bp::arg("tangents")),
          "phases.flat_foot as a dict of arrays; None where a sample's held system is singular.");
  bp::def("floor", &floor_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("feet"), bp::arg("q"), bp::arg("v"), bp::arg("a"),
           bp::arg("repeats")),
          "Pinocchio's floor at the states (rows of q, v, a) in a C++ loop: the median CPU s of a pass (floor.hpp).");
  bp::def("flat_foot_calls", &flat_foot_calls_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("contact"), bp::arg("points"), bp::arg("q"), bp::arg("v"),
           bp::arg("a"), bp::arg("repeats")),
          "The Pinocchio calls of the core's flat-foot samples with derivatives at the states (rows of q, v, a), in "
          "a C++ loop: the median CPU s of a pass (floor.hpp).");
  bp::def("double_support_phase", &double_support_phase_py,
          (bp::arg("model"), bp::arg("data"), bp::arg("legs"), bp::arg("contacts"), bp::arg("selectors"),
           bp::arg("limits"), bp::arg("min_normal"), bp::arg("leg_scale"), bp::arg("basis"), bp::arg("tau"),
           bp::arg("weights"), bp::arg("boundary"), bp::arg("tangents")),
          "phases.double_support as a dict of arrays; None where a sample's held system is singular.");
  bp::class_<HalfStepBinding, boost::noncopyable>(
      "HalfStep", "A gait's half step in one call (gaits.hpp): its model and data (gaits.compiled_half_step).",
      bp::init<bp::object, bp::dict>((bp::arg("model"), bp::arg("description"))))
      .def("evaluate", &HalfStepBinding::evaluate, (bp::arg("x"), bp::arg("tangents")),
           "Evaluate at x (n), with derivatives along tangents (n, w) unless None: (cost, duration, step, regular, "
           "inequalities) and with tangents (step_tangent, cost_gradient, cost_gauss_newton, duration_gradient, "
           "inequality_jacobian) after them, as gaits.HalfStepValues holds them; None where a held system is "
           "singular.");
}
