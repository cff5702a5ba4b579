// The tangent of a sample's inverse dynamics (dynamics_tangent.hpp).
#include "biped_gaits/derivatives/dynamics_tangent.hpp"

#include <stdexcept>

namespace biped_gaits {

DynamicsTangent::DynamicsTangent(Eigen::Index nv, Eigen::Index n) : out_(kNv, n) {
  if (nv != kNv) throw std::invalid_argument("the compiled core is fixed to planar bipeds of nv = 9");
}

Tangent9 &DynamicsTangent::operator()(const MotionRecordArrays &records, Eigen::Index k, const Matrix &bending,
                                      const Eigen::Ref<const Matrix> &dq, const Eigen::Ref<const Matrix> &dv,
                                      const Eigen::Ref<const Matrix> &da) {
  // Coefficient-based products: at (9, 9) by (9, n) they cost less than a blocked GEMM's packing, and allocate
  // nothing.
  bent_ = records.by_q.middleRows<kNv>(k * kNv) - bending;
  out_.noalias() = bent_.lazyProduct(dq);
  out_.noalias() += records.by_v.middleRows<kNv>(k * kNv).lazyProduct(dv);
  out_.noalias() += records.mass.middleRows<kNv>(k * kNv).lazyProduct(da);
  return out_;
}

}  // namespace biped_gaits
