// The robots of the fixtures (fixture.hpp), read back from what write_fixtures.py writes.
#include "fixture.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <pinocchio/algorithm/rnea.hpp>

namespace biped_gaits::testing {
namespace {

/// The fixture folder: the environment's BIPED_GAITS_FIXTURES (CTest sets it).
std::string fixture_folder() {
  const char *folder = std::getenv("BIPED_GAITS_FIXTURES");
  if (folder == nullptr) throw std::runtime_error("set BIPED_GAITS_FIXTURES (core/tests/write_fixtures.py's folder)");
  return folder;
}

/// The numbers after a line's words that were read.
Vector numbers(std::istringstream &words) {
  std::vector<double> out;
  for (double value; words >> value;) out.push_back(value);
  return Eigen::Map<const Vector>(out.data(), static_cast<Eigen::Index>(out.size()));
}

/// A placement from 12 numbers at `first`: the rotation row by row, the translation.
pinocchio::SE3 placement(const Vector &values, Eigen::Index first) {
  Eigen::Matrix3d rotation;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rotation(r, c) = values[first + 3 * r + c];
  return {rotation, values.segment<3>(first + 9)};
}

/// A joint `kind` of the planar models: PX, PZ (the base), RY.
pinocchio::JointIndex add_joint(Model &model, const std::string &name, const std::string &kind,
                                pinocchio::JointIndex parent, const pinocchio::SE3 &where) {
  if (kind == "PX") return model.addJoint(parent, pinocchio::JointModelPX(), where, name);
  if (kind == "PZ") return model.addJoint(parent, pinocchio::JointModelPZ(), where, name);
  if (kind == "RY") return model.addJoint(parent, pinocchio::JointModelRY(), where, name);
  throw std::runtime_error("joint " + name + ": no joint of type " + kind + " in a planar biped");
}

}  // namespace

Robot load(const std::string &name) {
  const std::string path = fixture_folder() + "/" + name + ".robot";
  std::ifstream lines(path);
  if (!lines) throw std::runtime_error("no " + path + ": run core/tests/write_fixtures.py");
  Robot robot;
  Model &model = robot.model;
  std::map<std::string, Vector> vectors;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key, label, kind;
    words >> key;
    if (key == "joint") {
      words >> label >> kind;
      const Vector values = numbers(words);
      const auto joint = add_joint(model, label, kind, static_cast<pinocchio::JointIndex>(values[0]),
                                   placement(values, 1));
      Eigen::Matrix3d inertia;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) inertia(r, c) = values[17 + 3 * r + c];
      model.inertias[joint] = pinocchio::Inertia(values[13], values.segment<3>(14), inertia);
    } else if (key == "frame") {
      words >> label;
      const Vector values = numbers(words);
      model.addFrame(pinocchio::Frame(label, static_cast<pinocchio::JointIndex>(values[1]),
                                      static_cast<pinocchio::FrameIndex>(values[2]), placement(values, 3),
                                      static_cast<pinocchio::FrameType>(static_cast<int>(values[0]))),
                     false);
    } else {
      vectors[key] = numbers(words);
    }
  }
  model.armature = vectors.at("armature");
  model.effortLimit = vectors.at("effort");
  model.velocityLimit = vectors.at("velocity");
  model.lowerPositionLimit = vectors.at("lower");
  model.upperPositionLimit = vectors.at("upper");
  robot.quantities = vectors;
  const Vector &check = vectors.at("check");
  const Eigen::Index nv = model.nv;
  Data data(model);
  const Vector tau =
      pinocchio::rnea(model, data, check.segment(0, nv), check.segment(nv, nv), check.segment(2 * nv, nv));
  if ((tau - check.tail(nv)).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, check.tail(nv).cwiseAbs().maxCoeff()))
    throw std::runtime_error(name + ": the C++ model is not the Python one (rnea differs)");
  return robot;
}

HalfStepCase load_half_step(const std::string &name, int gait) {
  const std::string path = fixture_folder() + "/" + name + "_gait" + std::to_string(gait) + ".halfstep";
  std::ifstream lines(path);
  if (!lines) throw std::runtime_error("no " + path + ": run core/tests/write_fixtures.py");
  HalfStepCase out;
  std::map<std::string, Vector> vectors;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "field") {
      std::string label;
      Eigen::Index rows = 0, cols = 0;
      words >> label >> rows >> cols;
      const Vector values = numbers(words);
      out.fields[label] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), rows, cols);
    } else {
      vectors[key] = numbers(words);
    }
  }
  out.x = vectors.at("x");
  out.cost = vectors.at("cost")[0];
  out.duration = vectors.at("duration")[0];
  out.regular = vectors.at("regular")[0] != 0.0;
  out.inequalities = vectors.at("inequalities");
  return out;
}

std::vector<int> Robot::indices(const std::string &name) const {
  std::vector<int> out;
  for (const double value : quantities.at(name)) out.push_back(static_cast<int>(value));
  return out;
}

LegGeometry Robot::leg(const std::string &side) const {
  const Vector &g = quantities.at(side + "_leg");
  return {static_cast<int>(g[0]), static_cast<int>(g[1]), static_cast<int>(g[2]), g.segment<2>(3), g[5], g[6],
          g[7], g[8], g.segment<2>(9), g.segment<2>(11)};
}

}  // namespace biped_gaits::testing
