#include "interaction/section_pair_assembly.hpp"

namespace sectio::interaction {

void LocalSystem::resize(int n, bool with_tangent) {
  dofs.assign(n, -1);
  residual.setZero(n);
  if (with_tangent)
    tangent.setZero(n, n);
  else
    tangent.resize(0, 0);
  energy = 0;
}

Eigen::MatrixXd section_variation(const beam::SectionKinematics& s) {
  const int n = static_cast<int>(s.N.size());
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 6 * n);
  for (int k = 0; k < n; ++k) {
    B.block<3, 3>(0, 6 * k).diagonal().setConstant(s.N[k]);
    B.block<3, 3>(3, 6 * k + 3) = s.spin.middleCols<3>(3 * k);
  }
  return B;
}

void scatter_pair(const beam::SectionKinematics* a, int offset_a,
                  const beam::SectionKinematics* b, int offset_b, const potential::Vec12& rs,
                  const potential::Mat12* Ks, double w, LocalSystem& out) {
  Eigen::MatrixXd Ba, Bb;
  if (a) {
    Ba = section_variation(*a);
    out.residual.segment(offset_a, Ba.cols()) += w * (Ba.transpose() * rs.head<6>());
  }
  if (b) {
    Bb = section_variation(*b);
    out.residual.segment(offset_b, Bb.cols()) += w * (Bb.transpose() * rs.tail<6>());
  }
  if (!Ks || out.tangent.size() == 0) return;
  const auto& K = *Ks;
  if (a) {
    const Eigen::MatrixXd KaBa = K.topLeftCorner<6, 6>() * Ba;
    out.tangent.block(offset_a, offset_a, Ba.cols(), Ba.cols()) += w * (Ba.transpose() * KaBa);
  }
  if (b) {
    const Eigen::MatrixXd KbBb = K.bottomRightCorner<6, 6>() * Bb;
    out.tangent.block(offset_b, offset_b, Bb.cols(), Bb.cols()) += w * (Bb.transpose() * KbBb);
  }
  if (a && b) {
    out.tangent.block(offset_a, offset_b, Ba.cols(), Bb.cols()) +=
        w * (Ba.transpose() * (K.topRightCorner<6, 6>() * Bb));
    out.tangent.block(offset_b, offset_a, Bb.cols(), Ba.cols()) +=
        w * (Bb.transpose() * (K.bottomLeftCorner<6, 6>() * Ba));
  }
}

}  // namespace sectio::interaction
