// The tangent of a sample's inverse dynamics (dynamics_tangent.hpp).
#include "biped_gaits/derivatives/dynamics_tangent.hpp"

#include <stdexcept>

#include "biped_gaits/products.hpp"

namespace biped_gaits {

DynamicsTangent::DynamicsTangent(Eigen::Index nv, Eigen::Index n) : out_(kNv, n) {
  if (nv != kNv) throw std::invalid_argument("the compiled core is fixed to planar bipeds of nv = 9");
}

Tangent9 &DynamicsTangent::operator()(const MotionRecordArrays &records, Eigen::Index k, const Matrix9 &bending,
                                      const Eigen::Ref<const Matrix> &dq, const Eigen::Ref<const Matrix> &dv,
                                      const Eigen::Ref<const Matrix> &da) {
  // Column products (products.hpp): they vectorize, and allocate nothing.
  const auto sample = static_cast<std::size_t>(k);
  bent_ = records.by_q[sample] - bending;
  multiply(bent_, dq, out_);
  multiply(records.by_v[sample], dv, out_, Into::add);
  multiply(records.mass[sample], da, out_, Into::add);
  return out_;
}

}  // namespace biped_gaits
