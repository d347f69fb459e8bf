#pragma once
// From a pair of cross-sections to the nodes of the elements they belong to (paper section
// 4.3): the section-level residual (f1, m1, f2, m2) and tangent of potential/section_pair
// are mapped through the generalized shape functions of beam/SectionKinematics,
//   r_e = w B^T r_s,   K_e = w B^T K_s B + spin stiffness,
// B = [N_k I, 0; 0, spin_k] per node. The spin stiffness (the variation of spin_k at fixed
// moment) is linear in the moment, so it is summed per section point and added once
// (SectionMomentSum), not per pair.
#include <Eigen/Core>
#include <vector>

#include "beam/simo_reissner_element.hpp"
#include "potential/section_pair.hpp"
#include "potential/ssip_law.hpp"

namespace sectio::interaction {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A dense contribution over a list of global dofs (may repeat: entries add up).
struct LocalSystem {
  std::vector<int> dofs;
  Eigen::VectorXd residual;
  Eigen::MatrixXd tangent;  // empty when no tangent was asked for
  double energy = 0;
  void resize(int n, bool with_tangent);
};

// B (6 x 6n) of a section: d(r, theta)(xi) / d(r_k, theta_k).
Eigen::MatrixXd section_variation(const beam::SectionKinematics& s);

// Adds w * (B_a^T r_s[0:6], B_b^T r_s[6:12]) at rows offset_a.., offset_b.. of `out`, and,
// if Ks, the blocks w B^T K_s B. A section given as nullptr is a fixed frame (no dofs).
// Uses the block structure of B (node k: N_k I on the position, spin_k on the rotation) in
// fixed-size 3 x 3 blocks, without forming B or allocating.
void scatter_pair(const beam::SectionKinematics* a, int offset_a,
                  const beam::SectionKinematics* b, int offset_b,
                  const potential::Vec12& rs, const potential::Mat12* Ks, double w,
                  LocalSystem& out);
// The same with B formed as a dense 6 x 6n matrix and dense products (the code before issue
// 16.3): the reference of tests and benchmarks.
void scatter_pair_reference(const beam::SectionKinematics* a, int offset_a,
                            const beam::SectionKinematics* b, int offset_b,
                            const potential::Vec12& rs, const potential::Mat12* Ks, double w,
                            LocalSystem& out);

// The scatter of all section pairs of one element pair, per sample point instead of per
// section pair (issue 16.3): the pairs' weighted residuals r and diagonal tangent blocks
// K_aa, K_bb are summed per sample point, the off-diagonal blocks as K_ab B_b per sample
// point of a (K_ba B_a per sample point of b); finish() maps each sum through its sample
// point's B once. Equal to scatter_pair over the pairs up to round-off (the sums are taken
// in another order). The storage is kept between uses (no allocation per pair).
class SampleScatter {
 public:
  // Sample points of the two elements (their kinematics must outlive finish()).
  void begin(const std::vector<beam::SectionKinematics>& ka,
             const std::vector<beam::SectionKinematics>& kb, bool tangent);
  // Section pair (sample i of a, sample j of b) with section residual rs and, if Ks, tangent.
  void add(int i, int j, const potential::Vec12& rs, const potential::Mat12* Ks, double w);
  // Adds the sums to `out` (a's dofs at offset_a, b's at offset_b).
  void finish(int offset_a, int offset_b, LocalSystem& out);

  static constexpr int kMaxNodes = 5;  // beam::SimoReissnerElement has 2..5 nodes
  using Rows6 = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 6 * kMaxNodes>;

 private:
  struct Side {
    const std::vector<beam::SectionKinematics>* kin = nullptr;
    std::vector<Eigen::Matrix<double, 6, 1>> r;
    std::vector<Eigen::Matrix<double, 6, 6>> K;
    std::vector<Rows6> C;        // sum of w K_ab B_other
    std::vector<char> used;      // sample point has a pair
  };
  void touch(Side& s, int i, int other_cols);
  Side a_, b_;
  bool tangent_ = false;
};

// A law seen from a reference offset: pi(R21 - R0, Psi21 - Psi0) (paper section 5.1). The
// derivatives are those of the base law at the shifted point; moments still use
// T^T(Psi21) of the actual relative rotation (eq. 53, 63), which evaluate_pair applies.
class OffsetLaw : public potential::SsipLaw {
 public:
  OffsetLaw(const potential::SsipLaw& base, const Vec3& R0, const Vec3& Psi0)
      : base_(base), R0_(R0), Psi0_(Psi0) {}
  std::string name() const override { return base_.name(); }
  potential::LawValue evaluate(const Vec3& R21, const Vec3& Psi21,
                               bool want_hessian) const override {
    return base_.evaluate(R21 - R0_, Psi21 - Psi0_, want_hessian);
  }
  // The base law's own path for each order (issue 16.1): a value-only request stays one.
  potential::LawValue evaluate(const Vec3& R21, const Vec3& Psi21,
                               potential::Order order) const override {
    return base_.evaluate(R21 - R0_, Psi21 - Psi0_, order);
  }
  double cutoff() const override { return base_.cutoff(); }

 private:
  const potential::SsipLaw& base_;
  Vec3 R0_, Psi0_;
};

}  // namespace sectio::interaction
