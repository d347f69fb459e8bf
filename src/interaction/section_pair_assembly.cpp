#include "interaction/section_pair_assembly.hpp"

#include <utility>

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

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Rows6 = SampleScatter::Rows6;

// res[offset + 6k ..] += B_k^T r = (N_k r_f, spin_k^T r_m) for every node k of s.
void add_Bt_r(const beam::SectionKinematics& s, const Vec6& r, int offset, Eigen::VectorXd& res) {
  const int n = static_cast<int>(s.N.size());
  for (int k = 0; k < n; ++k) {
    res.segment<3>(offset + 6 * k) += s.N[k] * r.head<3>();
    res.segment<3>(offset + 6 * k + 3).noalias() +=
        s.spin.middleCols<3>(3 * k).transpose() * r.tail<3>();
  }
}

// C (6 x 6n) = K B(s), or C += K B(s): node l's columns are (N_l K_:f, K_:m spin_l).
template <bool kAdd>
void K_times_B(const Mat6& K, const beam::SectionKinematics& s, Rows6& C) {
  const int n = static_cast<int>(s.N.size());
  if (!kAdd) C.resize(6, 6 * n);
  for (int l = 0; l < n; ++l) {
    if (kAdd) {
      C.middleCols<3>(6 * l) += s.N[l] * K.leftCols<3>();
      C.middleCols<3>(6 * l + 3).noalias() += K.rightCols<3>() * s.spin.middleCols<3>(3 * l);
    } else {
      C.middleCols<3>(6 * l) = s.N[l] * K.leftCols<3>();
      C.middleCols<3>(6 * l + 3).noalias() = K.rightCols<3>() * s.spin.middleCols<3>(3 * l);
    }
  }
}

// T(row.., col..) += B(s)^T C, in 3 x 3 blocks: node k's rows are (N_k C_f, spin_k^T C_m).
void add_Bt_C(const beam::SectionKinematics& s, const Rows6& C, int row, int col,
              Eigen::MatrixXd& T) {
  const int n = static_cast<int>(s.N.size());
  const int q = static_cast<int>(C.cols()) / 3;
  for (int k = 0; k < n; ++k) {
    const Mat3 St = s.spin.middleCols<3>(3 * k).transpose();
    const double Nk = s.N[k];
    for (int c = 0; c < q; ++c) {
      T.block<3, 3>(row + 6 * k, col + 3 * c) += Nk * C.block<3, 3>(0, 3 * c);
      T.block<3, 3>(row + 6 * k + 3, col + 3 * c).noalias() += St * C.block<3, 3>(3, 3 * c);
    }
  }
}

}  // namespace

void scatter_pair(const beam::SectionKinematics* a, int offset_a,
                  const beam::SectionKinematics* b, int offset_b, const potential::Vec12& rs,
                  const potential::Mat12* Ks, double w, LocalSystem& out) {
  if (a) add_Bt_r(*a, Vec6(w * rs.head<6>()), offset_a, out.residual);
  if (b) add_Bt_r(*b, Vec6(w * rs.tail<6>()), offset_b, out.residual);
  if (!Ks || out.tangent.size() == 0) return;
  const auto& K = *Ks;
  Rows6 C;
  if (a) {
    K_times_B<false>(Mat6(w * K.topLeftCorner<6, 6>()), *a, C);
    add_Bt_C(*a, C, offset_a, offset_a, out.tangent);
  }
  if (b) {
    K_times_B<false>(Mat6(w * K.bottomRightCorner<6, 6>()), *b, C);
    add_Bt_C(*b, C, offset_b, offset_b, out.tangent);
  }
  if (a && b) {
    K_times_B<false>(Mat6(w * K.topRightCorner<6, 6>()), *b, C);
    add_Bt_C(*a, C, offset_a, offset_b, out.tangent);
    K_times_B<false>(Mat6(w * K.bottomLeftCorner<6, 6>()), *a, C);
    add_Bt_C(*b, C, offset_b, offset_a, out.tangent);
  }
}

void SampleScatter::begin(const std::vector<beam::SectionKinematics>& ka,
                          const std::vector<beam::SectionKinematics>& kb, bool tangent) {
  tangent_ = tangent;
  for (auto [side, kin] : {std::pair{&a_, &ka}, std::pair{&b_, &kb}}) {
    side->kin = kin;
    const std::size_t n = kin->size();
    if (side->r.size() < n) {
      side->r.resize(n);
      side->K.resize(n);
      side->C.resize(n);
    }
    side->used.assign(n, 0);
  }
}

void SampleScatter::touch(Side& s, int i, int other_cols) {
  if (s.used[i]) return;
  s.used[i] = 1;
  s.r[i].setZero();
  if (!tangent_) return;
  s.K[i].setZero();
  s.C[i].setZero(6, other_cols);
}

void SampleScatter::add(int i, int j, const potential::Vec12& rs, const potential::Mat12* Ks,
                        double w) {
  const beam::SectionKinematics& sa = (*a_.kin)[i];
  const beam::SectionKinematics& sb = (*b_.kin)[j];
  touch(a_, i, 6 * static_cast<int>(sb.N.size()));
  touch(b_, j, 6 * static_cast<int>(sa.N.size()));
  a_.r[i] += w * rs.head<6>();
  b_.r[j] += w * rs.tail<6>();
  if (!Ks || !tangent_) return;
  const auto& K = *Ks;
  a_.K[i] += w * K.topLeftCorner<6, 6>();
  b_.K[j] += w * K.bottomRightCorner<6, 6>();
  K_times_B<true>(Mat6(w * K.topRightCorner<6, 6>()), sb, a_.C[i]);
  K_times_B<true>(Mat6(w * K.bottomLeftCorner<6, 6>()), sa, b_.C[j]);
}

void SampleScatter::finish(int offset_a, int offset_b, LocalSystem& out) {
  const bool tangent = tangent_ && out.tangent.size() > 0;
  Rows6 D;
  for (int side = 0; side < 2; ++side) {
    Side& s = side ? b_ : a_;
    const int own = side ? offset_b : offset_a, other = side ? offset_a : offset_b;
    for (std::size_t i = 0; i < s.used.size(); ++i) {
      if (!s.used[i]) continue;
      const beam::SectionKinematics& k = (*s.kin)[i];
      add_Bt_r(k, s.r[i], own, out.residual);
      if (!tangent) continue;
      K_times_B<false>(s.K[i], k, D);
      add_Bt_C(k, D, own, own, out.tangent);
      add_Bt_C(k, s.C[i], own, other, out.tangent);
    }
  }
}

void scatter_pair_reference(const beam::SectionKinematics* a, int offset_a,
                            const beam::SectionKinematics* b, int offset_b,
                            const potential::Vec12& rs, const potential::Mat12* Ks, double w,
                            LocalSystem& out) {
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
