// A gait's half step in one call (gaits.hpp), in the order of the reference `gaits.half_step`.
#include "biped_gaits/gaits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "biped_gaits/constraints/clearance.hpp"
#include "biped_gaits/derivatives/columns.hpp"
#include "biped_gaits/derivatives/held_state.hpp"

namespace biped_gaits {

namespace {

/// A state's values and, with derivatives, their tangents (rows, w).
struct State {
  Vector q, v;
  Matrix dq, dv;
};

/// The inequality rows of the half step as they are added: each part's values row-major and its tangent rows, on
/// a phase's columns (`columns`) or on all of them (none), written once into the outputs at the end.
class Rows {
 public:
  explicit Rows(bool tangents) : tangents_(tangents) {}

  /// Values (N, k), each sample's k rows in turn, with their tangents (N k, used or w).
  void add(const Matrix &values, const Matrix *tangent, const TangentColumns *columns = nullptr) {
    Vector flat(values.size());
    for (Eigen::Index i = 0; i < values.rows(); ++i) flat.segment(i * values.cols(), values.cols()) = values.row(i);
    add(flat, tangent, columns);
  }
  void add(const Vector &values, const Matrix *tangent, const TangentColumns *columns = nullptr) {
    parts_.push_back({values, tangents_ ? tangent : nullptr, columns});
  }

  /// The inequalities (m) and their Jacobian (m, w).
  void into(HalfStepValues &out, Eigen::Index width) const {
    Eigen::Index count = 0;
    for (const Part &part : parts_) count += part.values.size();
    out.inequalities.resize(count);
    if (tangents_) out.inequality_jacobian.resize(count, width);
    Eigen::Index row = 0;
    for (const Part &part : parts_) {
      const Eigen::Index size = part.values.size();
      out.inequalities.segment(row, size) = part.values;
      if (tangents_) {
        if (part.columns != nullptr)
          part.columns->expand_into(*part.tangent, out.inequality_jacobian.middleRows(row, size));
        else
          out.inequality_jacobian.middleRows(row, size) = *part.tangent;
      }
      row += size;
    }
  }

 private:
  struct Part {
    Vector values;
    const Matrix *tangent;  ///< kept by the caller until `into`
    const TangentColumns *columns;
  };
  bool tangents_;
  std::vector<Part> parts_;
};

/// What the criterion and its derivatives need of a phase: its torques (N, 6), quadrature weights (N), s, and
/// their tangents (N 6, used), (N, used) on the phase's columns.
struct Effort {
  const Matrix *tau, *dtau, *d_weights;
  const Vector *weights;
  const TangentColumns *columns;
};

/// `gaits._expand`: the five chart coordinates (rows) from the free ones, the others 0.
Matrix expand_free(const std::array<bool, 5> &free, const Matrix &values) {
  Matrix out = Matrix::Zero(5, values.cols());
  for (Eigen::Index i = 0, next = 0; i < 5; ++i)
    if (free[static_cast<std::size_t>(i)]) out.row(i) = values.row(next++);
  return out;
}

/// `gaits._middle_zero`: the chart coordinates (5 rows) of a double support's end from `ds_final` (4 rows).
Matrix middle_zero(const Matrix &values) {
  Matrix out(5, values.cols());
  out << values.topRows(1), Matrix::Zero(1, values.cols()), values.bottomRows(3);
  return out;
}

Vector segment(const Vector &x, const Block &block) { return x.segment(block.start, block.size); }
Matrix rows_of(const Matrix &tangents, const Block &block) { return tangents.middleRows(block.start, block.size); }
Vector row_of(const Matrix &tangents, const Block &block) { return tangents.row(block.start).transpose(); }

/// `Biped.exchange`: the legs' roles swapped, of a state's rows.
template <typename Values>
Values exchanged(const Values &values, const std::vector<int> &index) {
  Values out(values.rows(), values.cols());
  for (std::size_t i = 0; i < index.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = values.row(index[i]);
  return out;
}

/// A double-contact configuration (the touchdown, the end of double support) and its margin h^2, with
/// tangents: `charts.double_contact_configuration`, `transitions.double_contact_tangent`,
/// `charts.reach_margin_gradient`.
struct DoubleContactState {
  Vector q;
  double margin;
  Matrix dq;
  Vector d_margin;
};

DoubleContactState double_contact(const Model &model, Data &data, const HalfStepModel &m, double step,
                                  const Matrix &chart, const Vector *d_step, const Matrix *d_chart) {
  const auto at = double_contact_configuration(m.stance, m.swing, model.nq, step, chart.transpose());
  DoubleContactState out{at.q.row(0).transpose(), at.margin[0], {}, {}};
  if (d_step == nullptr) return out;
  Matrix position = Matrix::Zero(4, d_step->size());
  position.row(2) = d_step->transpose();
  out.dq = held_state_tangents(model, data, m.ds_contacts, out.q, Vector::Zero(model.nv), m.chart_selectors, d_chart,
                               nullptr, &position, nullptr).dq;
  const Matrix gradient = reach_margin_gradient(m.stance, m.swing, step, chart.transpose());
  Matrix moves(6, d_step->size());
  moves << d_step->transpose(), *d_chart;
  out.d_margin = (gradient * moves).transpose();
  return out;
}

/// The velocity at q with `contacts` held and `selectors v = rates`, and its tangent from those of q and the
/// rates: `transitions.held_velocity`, `transitions.velocity_tangent`. False where the held system is singular.
bool held_rates(const Model &model, Data &data, const std::vector<HeldRows> &contacts, const Matrix &selectors,
                State &state, const Vector &rates, const Matrix *d_rates) {
  const auto v = held_velocity(model, data, contacts, state.q, selectors, rates);
  if (!v) return false;
  state.v = *v;
  if (d_rates != nullptr)
    state.dv = *held_state_tangents(model, data, contacts, state.q, state.v, selectors, nullptr, d_rates, nullptr,
                                    &state.dq)
                    .dv;
  return true;
}

/// `PhaseMotion.effort`: the integral of tau^T tau over the phase, N^2 m^2 s.
double effort_of(const Effort &phase) { return phase.weights->dot(phase.tau->rowwise().squaredNorm()); }

/// The clearance rows of the single support's phases (`gaits._add_clearance`).
struct SwingPhase {
  const Vector *t;
  const Matrix *points, *d_points, *times;  ///< (N 2, 2), (N 2 2, w), (N, w)
};

void add_clearance(const HalfStepModel &m, const std::vector<SwingPhase> &phases, bool tangents,
                   std::vector<ClearanceRows> &out) {
  const SwingPhase &first = phases.front(), &last = phases.back();
  const Eigen::Index end_row = last.points->rows() - 2;
  SwingWindow window{m.clearance_in_time, {}, {}};
  Matrix start_tangent, end_tangent;
  if (m.clearance_in_time) {
    window.start.setConstant((*first.t)[0]);
    window.end.setConstant((*last.t)[last.t->size() - 1]);
  } else {
    window.start << (*first.points)(0, 0), (*first.points)(1, 0);
    window.end << (*last.points)(end_row, 0), (*last.points)(end_row + 1, 0);
  }
  if (tangents) {
    if (m.clearance_in_time) {
      start_tangent = first.times->topRows(1).replicate(2, 1);
      end_tangent = last.times->bottomRows(1).replicate(2, 1);
    } else {
      start_tangent.resize(2, first.d_points->cols());
      end_tangent.resize(2, last.d_points->cols());
      for (Eigen::Index p = 0; p < 2; ++p) {
        start_tangent.row(p) = first.d_points->row(p * 2);
        end_tangent.row(p) = last.d_points->row((end_row + p) * 2);
      }
    }
    window.start_tangent = &start_tangent;
    window.end_tangent = &end_tangent;
  }
  for (std::size_t i = 0; i < phases.size(); ++i)
    out.push_back(clearance(window, m.clearance, i == 0, i + 1 == phases.size(), *phases[i].t, *phases[i].points,
                            tangents ? phases[i].d_points : nullptr, tangents ? phases[i].times : nullptr));
}

/// Gauss-Newton part of the criterion's Hessian from one phase (`HalfStep.cost_gauss_newton`), on its columns: the
/// step length's tangent `d_step` (w) must be among them.
void add_gauss_newton(const Effort &phase, double step, const Vector &d_step, Matrix &out) {
  const Matrix &tau = *phase.tau, &dtau = *phase.dtau, &d_weights = *phase.d_weights;
  const Vector &weights = *phase.weights;
  const TangentColumns &columns = *phase.columns;
  const Vector step_tangent = columns.compress(d_step);
  if (step_tangent.squaredNorm() != d_step.squaredNorm())
    throw std::logic_error("a phase that does not depend on the step length");
  const Eigen::Index count = tau.rows(), joints = tau.cols(), width = step_tangent.size();
  Matrix residuals(count * joints, width);
  for (Eigen::Index k = 0; k < count; ++k) {
    const double scale = std::sqrt(std::max(weights[k], 0.0) / step);
    const Eigen::RowVectorXd d_ratio = d_weights.row(k) / step - weights[k] * step_tangent.transpose() / (step * step);
    const Eigen::RowVectorXd d_scale = scale > 0.0 ? Eigen::RowVectorXd(d_ratio / (2.0 * scale))
                                                   : Eigen::RowVectorXd::Zero(width);
    residuals.middleRows(k * joints, joints) =
        scale * dtau.middleRows(k * joints, joints) + tau.row(k).transpose() * d_scale;
  }
  Matrix product = Matrix::Zero(width, width);
  product.selfadjointView<Eigen::Lower>().rankUpdate(residuals.transpose(), 2.0);
  const auto &used = columns.used();
  for (Eigen::Index j = 0; j < width; ++j)
    for (Eigen::Index i = j; i < width; ++i) {
      out(used[i], used[j]) += product(i, j);
      if (i != j) out(used[j], used[i]) += product(i, j);
    }
}

/// A model's fields by name, read with their expected shapes.
class FieldReader {
 public:
  explicit FieldReader(const Fields &fields) : fields_(fields) {}

  const Matrix &matrix(const std::string &name) const {
    const auto found = fields_.find(name);
    if (found == fields_.end()) throw std::invalid_argument("half-step model: no field " + name);
    return found->second;
  }
  bool has(const std::string &name) const { return fields_.count(name) > 0; }
  Vector vector(const std::string &name) const {
    const Matrix &value = matrix(name);
    if (value.cols() != 1 && value.size() > 0)
      throw std::invalid_argument("half-step model: field " + name + " is not a vector");
    return value.reshaped();
  }
  double number(const std::string &name) const {
    const Matrix &value = matrix(name);
    if (value.size() != 1) throw std::invalid_argument("half-step model: field " + name + " is not a number");
    return value(0, 0);
  }
  int index(const std::string &name) const { return static_cast<int>(number(name)); }
  std::vector<int> indices(const std::string &name) const {
    const Vector values = vector(name);
    std::vector<int> out;
    for (const double value : values) out.push_back(static_cast<int>(value));
    return out;
  }
  Eigen::Vector2d point(const std::string &name) const {
    const Vector value = vector(name);
    if (value.size() != 2) throw std::invalid_argument("half-step model: field " + name + " is not a point");
    return value;
  }
  /// `compiled.leg_geometry`'s tuple.
  LegGeometry leg(const std::string &name) const {
    const auto part = [&](int i) { return name + "." + std::to_string(i); };
    return {index(part(0)), index(part(1)), index(part(2)), point(part(3)), number(part(4)), number(part(5)),
            number(part(6)), number(part(7)), point(part(8)), point(part(9))};
  }
  /// `compiled.limits`'s tuple.
  Limits limits(const std::string &name) const {
    return {vector(name + ".0"), vector(name + ".1"), vector(name + ".2"), vector(name + ".3"), number(name + ".4"),
            number(name + ".5")};
  }
  Basis basis(const std::string &name) const {
    return {matrix(name + ".0"), matrix(name + ".1"), matrix(name + ".2")};
  }
  /// Contacts as (frames, rows).
  std::vector<HeldRows> contacts(const std::string &name) const {
    const auto frames = indices(name + ".0"), rows = indices(name + ".1");
    std::vector<HeldRows> out;
    for (std::size_t i = 0; i < frames.size(); ++i) out.push_back({frames[i], rows[i]});
    return out;
  }
  Block block(const std::string &name) const {
    if (!has("blocks." + name)) return {};
    const Vector value = vector("blocks." + name);
    return {static_cast<Eigen::Index>(value[0]), static_cast<Eigen::Index>(value[1])};
  }

 private:
  const Fields &fields_;
};

}  // namespace

HalfStepModel half_step_model(const Fields &fields) {
  const FieldReader f(fields);
  HalfStepModel m;
  m.spec = {f.number("spec.0") != 0.0, f.number("spec.1") != 0.0, f.number("spec.2") != 0.0};
  m.blocks = {f.block("step"), f.block("touchdown"), f.block("touchdown_rates"), f.block("heel_off"),
              f.block("heel_off_rates"), f.block("duration"), f.block("middle"), f.block("log_initial_rate"),
              f.block("ds_final"), f.block("ds_final_rates"), f.block("ds_duration"), f.block("front_force"),
              static_cast<Eigen::Index>(f.number("size"))};
  const Vector free = f.vector("free");
  if (free.size() != 5) throw std::invalid_argument("half-step model: field free needs the five chart coordinates");
  for (std::size_t i = 0; i < m.free.size(); ++i) m.free[i] = free[static_cast<Eigen::Index>(i)] != 0.0;
  m.stance = f.leg("stance");
  m.swing = f.leg("swing");
  m.toe_length = f.number("toe_length");
  m.leg_length = f.number("leg_length");
  m.exchange = f.indices("exchange");
  m.touch_contacts = f.contacts("touch_contacts");
  m.flat_stance = f.contacts("flat_stance");
  m.ds_contacts = f.contacts("ds_contacts");
  m.touch_selectors = f.matrix("touch_selectors");
  m.joint_rows = f.matrix("joint_rows");
  m.path_selectors = f.matrix("path_selectors");
  m.chart_selectors = f.matrix("chart_selectors");
  m.limits = f.limits("limits");
  m.min_normal = f.number("min_normal");
  m.flat_frames = {f.index("flat_frames.0"), f.indices("flat_frames.1"), f.number("flat_frames.2"),
                   f.indices("flat_frames.3")};
  m.heel_length = f.number("heel_length");
  m.toe_frames = {f.index("toe_frames.0"), f.indices("toe_frames.1"), f.point("toe_frames.2"),
                  f.indices("toe_frames.3"), f.number("toe_frames.4")};
  m.momentum_scale = f.number("momentum_scale");
  m.rate_floor = f.number("rate_floor");
  m.ds_frames = {f.index("ds_frames.0"), f.index("ds_frames.1"), f.indices("ds_frames.2"), f.indices("ds_frames.3")};
  if (m.spec.impact)
    m.impact = {{f.index("impact.0"), f.indices("impact.1"), f.indices("impact.2"), f.indices("impact.3")},
                f.number("impact.4"), f.number("impact.5"), f.number("impact.6")};
  m.clearance = f.number("clearance");
  m.clearance_in_time = f.number("clearance_in_time") != 0.0;
  m.min_toe_rotation = f.number("min_toe_rotation");
  m.flat_grid = {f.basis("flat_grid.0"), f.vector("flat_grid.1"), f.vector("flat_grid.2")};
  if (m.spec.double_support) m.ds_grid = {f.basis("ds_grid.0"), f.vector("ds_grid.1"), f.vector("ds_grid.2")};
  if (m.spec.toe_rotation)
    m.toe_grid = {f.basis("toe_grid.0"),
                  {f.vector("toe_grid.1"), f.vector("toe_grid.2"), f.matrix("toe_grid.3"), f.indices("toe_grid.4")}};
  const GaitBlocks &b = m.blocks;
  for (const Block &block : {b.step, b.touchdown, b.touchdown_rates, b.heel_off, b.heel_off_rates, b.duration,
                             b.middle, b.log_initial_rate, b.ds_final, b.ds_final_rates, b.ds_duration, b.front_force})
    if (block.start < 0 || block.size < 0 || block.start + block.size > b.size)
      throw std::invalid_argument("half-step model: a block outside the parameter vector");
  if (b.touchdown.size != static_cast<Eigen::Index>(std::count(m.free.begin(), m.free.end(), true)) ||
      b.touchdown_rates.size != m.touch_selectors.rows())
    throw std::invalid_argument("half-step model: the touchdown's blocks do not match its free coordinates");
  return m;
}

bool evaluate_half_step(const Model &model, const HalfStepModel &m, HalfStepData &workspace, const Vector &x,
                        const Matrix *seed) {
  Data &data = workspace.pinocchio;
  HalfStepValues &out = workspace.values;
  const GaitBlocks &b = m.blocks;
  const GaitSpec &spec = m.spec;
  const Eigen::Index nv = model.nv;
  const bool tangents = seed != nullptr;
  const Eigen::Index width = tangents ? seed->cols() : 0;
  static const Matrix none;
  const Matrix &T = tangents ? *seed : none;
  const double step = x[b.step.start], flat_duration = x[b.duration.start];
  const Vector d_step = tangents ? row_of(T, b.step) : Vector(), d_flat_duration = tangents ? row_of(T, b.duration)
                                                                                             : Vector();
  const Vector zero = Vector::Zero(width);
  Rows rows(tangents);
  std::vector<Effort> efforts;
  std::vector<Vector> d_reach;
  std::vector<double> reach;

  // Touchdown: the configuration, and the velocity just before (per unit sdot after a toe rotation).
  const Matrix touchdown = expand_free(m.free, segment(x, b.touchdown));
  const Matrix d_touchdown = tangents ? expand_free(m.free, rows_of(T, b.touchdown)) : Matrix();
  const auto touch = double_contact(model, data, m, step, touchdown, tangents ? &d_step : nullptr, &d_touchdown);
  reach.push_back(touch.margin);
  if (tangents) d_reach.push_back(touch.d_margin);
  State touch_state{touch.q, {}, touch.dq, {}};
  const Matrix d_touch_rates = tangents ? rows_of(T, b.touchdown_rates) : Matrix();
  if (!held_rates(model, data, m.touch_contacts, m.touch_selectors, touch_state, segment(x, b.touchdown_rates),
                  tangents ? &d_touch_rates : nullptr))
    return false;

  // The toe rotation, from heel-off to touchdown.
  std::optional<ToeRotationPhase> toe;
  std::optional<TangentColumns> toe_columns;
  double single_end = flat_duration;
  Vector d_single_end = d_flat_duration;
  Vector flat_end_q, flat_end_v;
  Matrix d_flat_end_q, d_flat_end_v;
  Vector toe_boundary;
  Matrix d_toe_boundary;
  if (spec.toe_rotation) {
    const double initial_rate = std::exp(x[b.log_initial_rate.start]);
    const Vector heel_off = segment(x, b.heel_off), heel_off_rates = segment(x, b.heel_off_rates);
    State heel{stance_configuration(m.stance, model.nq, Vector::Zero(1), heel_off.transpose(), m.toe_length)
                   .row(0)
                   .transpose(),
               {}, {}, {}};
    const auto v = held_velocity(model, data, m.flat_stance, heel.q, m.joint_rows, heel_off_rates);
    if (!v) return false;
    heel.v = *v;
    ToeBoundary boundary{heel.q, heel.v, m.path_selectors * touch_state.q, m.path_selectors * touch_state.v,
                         initial_rate, flat_duration};
    Matrix d_end_path, d_end_slope;
    Vector d_initial_rate, d_t0;
    if (tangents) {
      const Matrix d_heel_off = rows_of(T, b.heel_off), d_heel_off_rates = rows_of(T, b.heel_off_rates);
      const Matrix position = Matrix::Zero(3, width);
      auto held = held_state_tangents(model, data, m.flat_stance, heel.q, heel.v, m.joint_rows, &d_heel_off,
                                      &d_heel_off_rates, &position, nullptr);
      heel.dq = std::move(held.dq);
      heel.dv = std::move(*held.dv);
      d_end_path = m.path_selectors * touch_state.dq;
      d_end_slope = m.path_selectors * touch_state.dv;
      d_initial_rate = initial_rate * row_of(T, b.log_initial_rate);
      d_t0 = d_flat_duration;
      toe_columns.emplace(std::initializer_list<const Matrix *>{&heel.dq, &heel.dv, &d_end_path, &d_end_slope},
                          std::initializer_list<const Vector *>{&d_initial_rate, &d_t0});
      toe_columns->compress_in_place(heel.dq, heel.dv, d_end_path, d_end_slope, d_initial_rate, d_t0);
      boundary.d_start_q = &heel.dq;
      boundary.d_start_v = &heel.dv;
      boundary.d_end_path = &d_end_path;
      boundary.d_end_slope = &d_end_slope;
      boundary.d_initial_rate = &d_initial_rate;
      boundary.d_t0 = &d_t0;
    }
    toe = toe_rotation_phase(model, data, m.stance, m.toe_frames, m.path_selectors, m.limits, m.min_normal,
                             m.momentum_scale, m.rate_floor, m.toe_grid.basis, m.toe_grid.grid, boundary);
    if (!toe) return false;
    single_end += toe->duration;
    flat_end_q = heel_off;
    flat_end_v = heel_off_rates;
    touch_state.v = toe->v.bottomRows(1).transpose();  // the path slope times sdot(1)
    if (m.min_toe_rotation > 0.0)
      toe_boundary = Vector::Constant(1, (m.min_toe_rotation - toe->duration) / m.min_toe_rotation);
    if (tangents) {
      // The toe rotation's tangents that other parts read, on all w columns.
      const TangentColumns &c = *toe_columns;
      toe->d_duration = c.expand(toe->d_duration);
      toe->effort = c.expand(toe->effort);
      toe->times = c.expand(toe->times);
      toe->d_points = c.expand(toe->d_points);
      touch_state.dv = c.expand(Matrix(toe->dv.bottomRows(nv)));
      d_flat_end_q = rows_of(T, b.heel_off);
      d_flat_end_v = rows_of(T, b.heel_off_rates);
      d_single_end += toe->d_duration;
      if (m.min_toe_rotation > 0.0) d_toe_boundary = -toe->d_duration.transpose() / m.min_toe_rotation;
    }
  } else {
    flat_end_q = touch_state.q.tail(nv - 3);
    flat_end_v = touch_state.v.tail(nv - 3);
    if (tangents) {
      d_flat_end_q = touch_state.dq.bottomRows(nv - 3);
      d_flat_end_v = touch_state.dv.bottomRows(nv - 3);
    }
  }

  // The end of the half step, and from it (exchanged) its start.
  State end = touch_state;  // q and, after the transition, v
  Matrix ds_chart, ds_rates, d_ds_chart, d_ds_rates;
  Vector impact_rows;
  Matrix d_impact_rows;
  if (spec.double_support) {
    ds_chart = middle_zero(segment(x, b.ds_final));
    ds_rates = middle_zero(segment(x, b.ds_final_rates));
    if (tangents) {
      d_ds_chart = middle_zero(rows_of(T, b.ds_final));
      d_ds_rates = middle_zero(rows_of(T, b.ds_final_rates));
    }
    const auto closing = double_contact(model, data, m, step, ds_chart, tangents ? &d_step : nullptr, &d_ds_chart);
    reach.push_back(closing.margin);
    if (tangents) d_reach.push_back(closing.d_margin);
    end = State{closing.q, {}, closing.dq, {}};
    if (!held_rates(model, data, m.ds_contacts, m.chart_selectors, end, ds_rates.col(0),
                    tangents ? &d_ds_rates : nullptr))
      return false;
  } else if (spec.impact) {
    const ImpactModel &i = m.impact;
    const auto at = impact(model, data, i.frames, touch_state.q, touch_state.v);
    end.v = at.v_plus;
    const double ix = at.impulse[0], iz = at.impulse[1], moment = at.impulse[2], mu = i.friction,
                 length = i.sole_length, momentum = i.momentum;
    const auto rows_from = [&](const auto &dix, const auto &diz, const auto &dmoment, const auto &rising,
                               const auto &sinking, auto &target) {
      target.row(0) = -diz / momentum;
      target.row(1) = (dix - mu * diz) / momentum;
      target.row(2) = (-dix - mu * diz) / momentum;
      target.row(3) = -dmoment / (momentum * length);
      target.row(4) = (dmoment - length * diz) / (momentum * length);
      target.middleRows(5, rising.rows()) = -rising;
      target.bottomRows(sinking.rows()) = sinking;
    };
    const Eigen::Index count = 5 + at.take_off.size() + at.approach.size();
    Matrix values(count, 1);
    const auto scalar = [](double value) { return Eigen::Matrix<double, 1, 1>::Constant(value); };
    rows_from(scalar(ix), scalar(iz), scalar(moment), Matrix(at.take_off), Matrix(at.approach), values);
    impact_rows = values.col(0);
    if (tangents) {
      const auto d = impact_tangents(model, data, i.frames, touch_state.q, touch_state.v, at, touch_state.dq,
                                     touch_state.dv);
      end.dv = d.dv_plus;
      d_impact_rows.resize(count, width);
      rows_from(d.dimpulse.row(0), d.dimpulse.row(1), d.dimpulse.row(2), d.dtake_off, d.dapproach, d_impact_rows);
    }
  }
  State start{exchanged(end.q, m.exchange), exchanged(end.v, m.exchange), {}, {}};
  start.q[0] -= step;
  if (tangents) {
    start.dq = exchanged(end.dq, m.exchange);
    start.dq.row(0) -= d_step.transpose();
    start.dv = exchanged(end.dv, m.exchange);
  }

  // The flat foot.
  FlatFootBoundary flat_boundary{start.q, start.v, segment(x, b.middle), flat_end_q, flat_end_v, flat_duration, 0.0};
  Matrix d_middle;
  Vector d_duration, d_t0;
  std::optional<TangentColumns> flat_columns;
  if (tangents) {
    d_middle = rows_of(T, b.middle);
    d_duration = d_flat_duration;
    d_t0 = zero;
    flat_columns.emplace(std::initializer_list<const Matrix *>{&start.dq, &start.dv, &d_middle, &d_flat_end_q,
                                                               &d_flat_end_v},
                         std::initializer_list<const Vector *>{&d_duration, &d_t0});
    flat_columns->compress_in_place(start.dq, start.dv, d_middle, d_flat_end_q, d_flat_end_v, d_duration, d_t0);
    flat_boundary.d_start_q = &start.dq;
    flat_boundary.d_start_v = &start.dv;
    flat_boundary.d_middle = &d_middle;
    flat_boundary.d_end_q = &d_flat_end_q;
    flat_boundary.d_end_v = &d_flat_end_v;
    flat_boundary.d_duration = &d_duration;
    flat_boundary.d_t0 = &d_t0;
  }
  auto flat = flat_foot_phase(model, data, m.stance, m.flat_frames, m.heel_length, m.limits, m.min_normal,
                              m.flat_grid.basis, m.flat_grid.tau, m.flat_grid.weights, flat_boundary);
  if (!flat) return false;
  if (tangents) {
    const TangentColumns &c = *flat_columns;
    flat->effort = c.expand(flat->effort);
    flat->times = c.expand(flat->times);
    flat->samples.dpoints = c.expand(flat->samples.dpoints);
  }

  // The double support, from touchdown to the end of the half step.
  std::optional<DoubleSupportPhase> ds;
  std::optional<TangentColumns> ds_columns;
  double ds_duration = 0.0;
  if (spec.double_support) {
    ds_duration = x[b.ds_duration.start];
    // The front heel's force is the quadratic through its values at tau = 0, 1/2, 1 (eq. (30)).
    const Vector f = segment(x, b.front_force);
    const Eigen::Vector3d coefficients(f[0], (-3 * f[0] + 4 * f[1] - f[2]) / ds_duration,
                                       (2 * f[0] - 4 * f[1] + 2 * f[2]) / (ds_duration * ds_duration));
    DoubleSupportBoundary boundary{touch_state.q, touch_state.v, ds_chart.col(0), ds_rates.col(0), ds_duration,
                                   single_end, step, coefficients};
    Matrix d_start_q, d_start_v, d_front;
    Vector d_ds_duration, d_ds_t0, d_ds_step;
    if (tangents) {
      d_start_q = touch_state.dq;
      d_start_v = touch_state.dv;
      d_front = rows_of(T, b.front_force);
      d_ds_duration = row_of(T, b.ds_duration);
      d_ds_t0 = d_single_end;
      d_ds_step = d_step;
      ds_columns.emplace(std::initializer_list<const Matrix *>{&d_start_q, &d_start_v, &d_ds_chart, &d_ds_rates,
                                                               &d_front},
                         std::initializer_list<const Vector *>{&d_ds_duration, &d_ds_t0, &d_ds_step});
      ds_columns->compress_in_place(d_start_q, d_start_v, d_ds_chart, d_ds_rates, d_front, d_ds_duration, d_ds_t0,
                                    d_ds_step);
      boundary.d_start_q = &d_start_q;
      boundary.d_start_v = &d_start_v;
      boundary.d_end_chart = &d_ds_chart;
      boundary.d_end_rates = &d_ds_rates;
      boundary.d_duration = &d_ds_duration;
      boundary.d_t0 = &d_ds_t0;
      boundary.d_step = &d_ds_step;
      boundary.d_front_force = &d_front;
    }
    ds = double_support_phase(model, data, m.stance, m.swing, m.ds_frames, m.chart_selectors, m.limits, m.min_normal,
                              m.leg_length * m.leg_length, m.ds_grid.basis, m.ds_grid.tau, m.ds_grid.weights,
                              boundary);
    if (!ds) return false;
    if (tangents) {
      ds->effort = ds_columns->expand(ds->effort);
    }
  }

  // The clearance of the single support, then every row in the order of `HalfStep.inequalities`.
  std::vector<SwingPhase> swing{{&flat->t, &flat->samples.points, &flat->samples.dpoints, &flat->times}};
  if (toe) swing.push_back({&toe->t, &toe->points, &toe->d_points, &toe->times});
  std::vector<ClearanceRows> clearances;
  add_clearance(m, swing, tangents, clearances);
  const auto pointer = [&](const Matrix &tangent) { return tangents ? &tangent : nullptr; };
  const TangentColumns *flat_used = tangents ? &*flat_columns : nullptr;
  rows.add(flat->actuators, pointer(flat->d_actuators), flat_used);
  rows.add(flat->joint_range, pointer(flat->d_joint_range), flat_used);
  rows.add(flat->support, pointer(flat->d_support), flat_used);
  rows.add(flat->zmp, pointer(flat->d_zmp), flat_used);
  rows.add(clearances[0].values, pointer(clearances[0].tangents));
  efforts.push_back({&flat->samples.tau, &flat->samples.dtau, &flat->d_weights, &flat->weights, flat_used});
  if (toe) {
    const TangentColumns *used = tangents ? &*toe_columns : nullptr;
    rows.add(toe->actuators, pointer(toe->d_actuators), used);
    rows.add(toe->joint_range, pointer(toe->d_joint_range), used);
    rows.add(toe->support, pointer(toe->d_support), used);
    rows.add(toe->heel_above_ground, pointer(toe->d_heel_above_ground), used);
    rows.add(toe->path_inertia, pointer(toe->d_path_inertia), used);
    rows.add(toe->path_momentum, pointer(toe->d_path_momentum), used);
    rows.add(clearances[1].values, pointer(clearances[1].tangents));
    efforts.push_back({&toe->dynamics.tau, &toe->dynamics.dtau, &toe->d_weights, &toe->weights, used});
  }
  if (ds) {
    const TangentColumns *used = tangents ? &*ds_columns : nullptr;
    rows.add(ds->actuators, pointer(ds->d_actuators), used);
    rows.add(ds->joint_range, pointer(ds->d_joint_range), used);
    rows.add(ds->back_support, pointer(ds->d_back_support), used);
    rows.add(ds->front_support, pointer(ds->d_front_support), used);
    rows.add(ds->feet_above_ground, pointer(ds->d_feet_above_ground), used);
    rows.add(ds->reach, pointer(ds->d_reach), used);
    efforts.push_back({&ds->samples.tau, &ds->samples.dtau, &ds->d_weights, &ds->weights, used});
  }
  if (toe && m.min_toe_rotation > 0.0) rows.add(toe_boundary, pointer(d_toe_boundary));
  if (spec.impact) rows.add(impact_rows, pointer(d_impact_rows));
  const double reach_scale = -1.0 / (m.leg_length * m.leg_length);
  Vector reach_rows = Eigen::Map<const Vector>(reach.data(), static_cast<Eigen::Index>(reach.size())) * reach_scale;
  Matrix d_reach_rows;
  if (tangents) {
    d_reach_rows.resize(static_cast<Eigen::Index>(d_reach.size()), width);
    for (std::size_t i = 0; i < d_reach.size(); ++i)
      d_reach_rows.row(static_cast<Eigen::Index>(i)) = reach_scale * d_reach[i].transpose();
  }
  rows.add(reach_rows, pointer(d_reach_rows));
  rows.into(out, width);

  // The criterion (32), the duration and the step length.
  double effort = 0.0;
  for (const Effort &phase : efforts) effort += effort_of(phase);
  out.step = step;
  out.cost = effort / step;
  out.duration = flat_duration + (toe ? toe->duration : 0.0) + ds_duration;
  out.regular = !toe || (toe->path_inertia.maxCoeff() <= 0.0 && toe->path_momentum.maxCoeff() <= 0.0);
  if (!tangents) return true;
  out.step_tangent = d_step;
  Vector effort_gradient = flat->effort;
  if (toe) effort_gradient += toe->effort;
  if (ds) effort_gradient += ds->effort;
  out.cost_gradient = effort_gradient / step - out.cost * d_step / step;
  out.duration_gradient = d_flat_duration;
  if (toe) out.duration_gradient += toe->d_duration;
  if (ds) out.duration_gradient += row_of(T, b.ds_duration);
  out.cost_gauss_newton = Matrix::Zero(width, width);
  for (const Effort &phase : efforts) add_gauss_newton(phase, step, d_step, out.cost_gauss_newton);
  return true;
}

}  // namespace biped_gaits
