// Simo–Reissner element with the Crisfield–Jelenic (1999) objective triad interpolation.
// One templated kernel (node count N, scalar S) computes energy and residual. The tangent is
// derived by hand (analytic_tangent below: material + geometric stiffness through the
// objective variables y_k = Lambda_r^T x_k, Psi_k). The forward-mode AD derivative of the
// kernel (AutoDiffScalar with a fixed-size 6N derivative vector, seeded with r_j + u_j and
// exp(S(w_j)) Lambda_j at u = w = 0) is kept as the reference, residual_ad_tangent().
#include "beam/simo_reissner_element.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "so3/so3.hpp"

namespace sectio::beam {

namespace {

constexpr int kMaxNodes = 5;
using so3::Mat3T;
using so3::Vec3T;

// Gauss–Legendre points and weights on [-1, 1] (Newton on the Legendre polynomial).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1.0, p1 = z;
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = -z;  // ascending
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

// Lagrange shape functions on n equally spaced nodes in [-1, 1] and their xi-derivatives.
void lagrange(int n, double xi, double* N, double* dN) {
  double nodes[kMaxNodes];
  for (int i = 0; i < n; ++i) nodes[i] = -1.0 + 2.0 * i / (n - 1);
  for (int i = 0; i < n; ++i) {
    double v = 1.0, d = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double den = nodes[i] - nodes[j];
      d = d * (xi - nodes[j]) / den + v / den;  // product rule, running
      v *= (xi - nodes[j]) / den;
    }
    N[i] = v;
    dN[i] = d;
  }
}

struct ElementData {
  int n = 0;
  std::vector<Vec3> X0;
  std::vector<Mat3> L0;
  Vec3 CF, CM;  // diagonals of C_F, C_M, eq. (18)
  struct Point {
    double xi, w, J;  // parameter, Gauss weight, reference Jacobian |dX0/dxi|
    std::array<double, kMaxNodes> N, dN;
    Vec3 Gamma0, K0;  // reference strains: subtracted so the reference state is stress free
  };
  std::vector<Point> gp;    // energy integration (default n - 1 points)
  std::vector<Point> load;  // accurate rule (n + 3 points) for line loads and the length
};

using Impl = ElementData;

// Reference triad and local rotation vectors (Crisfield & Jelenic 1999).
template <int N, typename S>
struct TriadInterpolation {
  static constexpr int I = (N - 1) / 2, J = N / 2;
  Vec3T<S> phi;  // rv(Lambda_I^T Lambda_J); zero for odd N
  Mat3T<S> Lr;   // Lambda_r = Lambda_I exp(phi / 2)
  std::array<Vec3T<S>, N> Psi;

  explicit TriadInterpolation(const std::array<Mat3T<S>, N>& R) {
    if constexpr (I == J) {
      phi.setZero();
      Lr = R[I];
    } else {
      phi = so3::log<S>(R[I].transpose() * R[J]);
      const Vec3T<S> half = phi * S(0.5);
      Lr = R[I] * so3::exp<S>(half);
    }
    for (int k = 0; k < N; ++k) {
      if (I == J && k == I)
        Psi[k].setZero();  // exactly rv(identity), also for AD
      else
        Psi[k] = so3::log<S>(Mat3T<S>(Lr.transpose() * R[k]));
    }
  }
};

template <int N, typename S>
using ResVec = Eigen::Matrix<S, 6 * N, 1>;

// Energy (returned) and, if res != nullptr, the residual d Pi / d(dr_i, dtheta_i) with
// spatial spins dtheta_i; if out != nullptr (double only), the Gauss point output.
template <int N, typename S>
S kernel(const Impl& im, const std::array<Vec3T<S>, N>& x, const std::array<Mat3T<S>, N>& R,
         ResVec<N, S>* res, std::vector<GaussPointOutput>* out) {
  const TriadInterpolation<N, S> ti(R);
  S energy(0.0);
  std::array<Vec3T<S>, N> g;  // conjugate to the additive variations dPsi_k
  Vec3T<S> h = Vec3T<S>::Zero();  // conjugate to the material spin Theta_r of Lambda_r
  if (res) {
    res->setZero();
    for (auto& v : g) v.setZero();
  }
  for (const auto& p : im.gp) {
    Vec3T<S> Psi = Vec3T<S>::Zero(), dPsi = Vec3T<S>::Zero(), rp = Vec3T<S>::Zero();
    for (int k = 0; k < N; ++k) {
      Psi += p.N[k] * ti.Psi[k];
      dPsi += p.dN[k] * ti.Psi[k];
      rp += p.dN[k] * x[k];
    }
    const double invJ = 1.0 / p.J;
    dPsi *= invJ;  // d/ds = (1/J) d/dxi
    rp *= invJ;
    const Mat3T<S> E = so3::exp<S>(Psi);
    const Mat3T<S> Lam = ti.Lr * E;
    const Mat3T<S> Tinv = so3::tangent_inverse<S>(Psi);
    const Vec3T<S> K = Tinv.transpose() * dPsi;  // K = T^{-T}(Psi) Psi'
    const Vec3T<S> rho = Lam.transpose() * rp;    // Lambda^T r'
    const Vec3T<S> Omega = K - p.K0.template cast<S>();
    const Vec3T<S> Gamma = rho - p.Gamma0.template cast<S>();
    const Vec3T<S> F = im.CF.template cast<S>().cwiseProduct(Gamma);
    const Vec3T<S> M = im.CM.template cast<S>().cwiseProduct(Omega);
    const double wJ = p.w * p.J;
    energy += (Gamma.dot(F) + Omega.dot(M)) * (0.5 * wJ);
    if constexpr (std::is_same_v<S, double>) {
      if (out) {
        GaussPointOutput o;
        o.xi = p.xi;
        o.weight = wJ;
        o.position.setZero();
        for (int k = 0; k < N; ++k) o.position += p.N[k] * x[k];
        o.triad = Lam;
        o.Gamma = Gamma;
        o.Omega = Omega;
        o.F = F;
        o.M = M;
        o.f = Lam * F;
        o.m = Lam * M;
        out->push_back(o);
      }
    }
    if (res) {
      // delta Pi = int f.dr' + dTheta.(F x rho' + M x K) + M.dTheta' ds, with
      // dTheta = exp(-Psi) Theta_r + T^{-T} sum N_k dPsi_k and
      // dTheta' = -K x exp(-Psi) Theta_r + D(Psi; dPsi) Psi' + T^{-T} sum N_k' dPsi_k.
      const Vec3T<S> f = Lam * F;
      const Vec3T<S> Fxr = F.cross(rho);
      const Vec3T<S> a = Fxr + M.cross(K);
      h += (E * Fxr) * S(wJ);  // a + K x M = F x rho'
      const Vec3T<S> b = (Tinv * a + so3::tangent_inverse_directional<S>(Psi, dPsi) * M) * S(wJ);
      const Vec3T<S> c = (Tinv * M) * S(p.w);  // N_k' ds = dN_k dxi
      for (int k = 0; k < N; ++k) {
        res->template segment<3>(6 * k) += f * S(p.w * p.dN[k]);
        g[k] += b * S(p.N[k]) + c * S(p.dN[k]);
      }
    }
  }
  if (res) {
    // dPsi_k = T(Psi_k) (Lambda_r^T dtheta_k - Theta_r)
    for (int k = 0; k < N; ++k) {
      const Vec3T<S> gk = so3::tangent<S>(ti.Psi[k]).transpose() * g[k];
      res->template segment<3>(6 * k + 3) += ti.Lr * gk;
      h -= gk;
    }
    const Vec3T<S> H = ti.Lr * h;  // spatial moment conjugate to dtheta_r
    constexpr int I = TriadInterpolation<N, S>::I, J = TriadInterpolation<N, S>::J;
    if constexpr (I == J) {
      res->template segment<3>(6 * I + 3) += H;
    } else {
      // dtheta_r = Lambda_I [(I - A) Lambda_I^T dtheta_I + A Lambda_I^T dtheta_J],
      // A = 1/2 T^{-1}(phi/2) T(phi)
      const Vec3T<S> half = ti.phi * S(0.5);
      const Mat3T<S> A = (so3::tangent_inverse<S>(half) * so3::tangent<S>(ti.phi)) * S(0.5);
      const Vec3T<S> Hl = R[I].transpose() * H;
      const Vec3T<S> aJ = A.transpose() * Hl;
      res->template segment<3>(6 * I + 3) += R[I] * (Hl - aJ);
      res->template segment<3>(6 * J + 3) += R[I] * aJ;
    }
  }
  return energy;
}

template <int N>
void to_arrays(const std::vector<Vec3>& x, const std::vector<Mat3>& R, std::array<Vec3, N>& xa,
               std::array<Mat3, N>& Ra) {
  if (int(x.size()) != N || int(R.size()) != N)
    throw std::invalid_argument("SimoReissnerElement: expected " + std::to_string(N) + " nodes");
  for (int k = 0; k < N; ++k) {
    xa[k] = x[k];
    Ra[k] = R[k];
  }
}

template <int N>
double energy_n(const Impl& im, const std::vector<Vec3>& x, const std::vector<Mat3>& R) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  return kernel<N, double>(im, xa, Ra, nullptr, nullptr);
}

// ---- Analytic consistent tangent -----------------------------------------------------
// By objectivity the energy depends on the configuration only through the material nodal
// positions y_k = Lambda_r^T x_k and the local rotation vectors Psi_k: Pi = Pi(q),
// q = (y_k, Psi_k). Their variations are, with Theta_r = Lambda_r^T dtheta_r,
//   dy_k = Lambda_r^T dx_k + S(y_k) Theta_r,   dPsi_k = T(Psi_k)(Lambda_r^T dtheta_k - Theta_r),
//   dtheta_r = P_I dtheta_I + P_J dtheta_J  (P_J = Lambda_I A Lambda_I^T, P_I = I - P_J),
// i.e. dq = B_a u_a on the augmented dofs u_a = (dx_k, dtheta_k, dtheta_r) and u_a = P u.
// Then r = P^T B_a^T g (g = dPi/dq) and
//   K = P^T (B_a^T H_q B_a + d(B_a^T)|_g) P + d(P^T)|_{H},
// with H_q = sum_gp w J L^T H_z L the Hessian of Pi in q, assembled from the 9 x 9 Gauss
// point Hessian in z = (y', Psi, Psi') (L: Lagrange weights), and the last two terms the
// variations of the operators at fixed conjugate forces (geometric stiffness).
template <int N>
using KMat = Eigen::Matrix<double, 6 * N, 6 * N>;

// d[A(phi)^T v]/dphi with A = 1/2 T^{-1}(phi/2) T(phi), i.e. A^T v = 1/2 T^T(phi) T^{-T}(phi/2) v.
inline Mat3 reference_spin_derivative(const Vec3& phi, const Vec3& v) {
  const Vec3 half = 0.5 * phi;
  const Vec3 w = so3::tangent_inverse<double>(half).transpose() * v;
  return 0.5 * so3::tangent_transpose_derivative<double>(phi, w) +
         0.25 * so3::tangent<double>(phi).transpose() *
             so3::tangent_inverse_transpose_derivative<double>(half, v);
}

// Reference triad projection of an augmented matrix (the last 3 rows/columns belong to the
// spatial spin of Lambda_r): K = P^T Ka P + d(P^T)|_H, with dtheta_r = P_I dtheta_I +
// P_J dtheta_J (node rotations at rows/columns iI, iJ; iI == iJ for odd node counts, where
// P_I = I, P_J = 0) and H the spatial moment conjugate to dtheta_r. The variation of
// P_J^T H = Lambda_I A^T Lambda_I^T H at fixed H (dphi = T(phi) Lambda_I^T (dtheta_J -
// dtheta_I)) is Wi dtheta_I + Yg dtheta_J; P_I^T H = H - P_J^T H varies oppositely.
template <int n>
void project_reference(const Eigen::Matrix<double, n + 3, n + 3>& Ka, int iI, int iJ,
                       const Mat3& PI, const Mat3& PJ, const Mat3& RI, const Vec3& phi,
                       const Vec3& H, Eigen::Matrix<double, n, n>& K) {
  K = Ka.template topLeftCorner<n, n>();
  const Eigen::Matrix<double, n, 3> Cr = Ka.template topRightCorner<n, 3>();
  Eigen::Matrix<double, 3, n> Rr = Ka.template bottomLeftCorner<3, n>();
  const Mat3 Krr = Ka.template bottomRightCorner<3, 3>();
  K.template middleCols<3>(iI) += Cr * PI;
  Rr.template middleCols<3>(iI) += Krr * PI;
  if (iI != iJ) {
    K.template middleCols<3>(iJ) += Cr * PJ;
    Rr.template middleCols<3>(iJ) += Krr * PJ;
    K.template middleRows<3>(iJ) += PJ.transpose() * Rr;
    const Vec3 RaJ = PJ.transpose() * H;
    const Mat3 Yg = RI * reference_spin_derivative(phi, Vec3(RI.transpose() * H)) *
                    so3::tangent<double>(phi) * RI.transpose();
    const Mat3 Wi = -so3::skew<double>(RaJ) - Yg + PJ.transpose() * so3::skew<double>(H);
    K.template block<3, 3>(iJ, iI) += Wi;
    K.template block<3, 3>(iJ, iJ) += Yg;
    K.template block<3, 3>(iI, iI) -= Wi;
    K.template block<3, 3>(iI, iJ) -= Yg;
  }
  K.template middleRows<3>(iI) += PI.transpose() * Rr;
}

// P_J = Lambda_I A Lambda_I^T, A = 1/2 T^{-1}(phi/2) T(phi): dtheta_r = (I - P_J) dtheta_I +
// P_J dtheta_J for Lambda_r = Lambda_I exp(phi/2), phi = rv(Lambda_I^T Lambda_J).
inline Mat3 reference_projection_J(const Vec3& phi, const Mat3& RI) {
  const Mat3 A = (so3::tangent_inverse<double>(Vec3(0.5 * phi)) * so3::tangent<double>(phi)) * 0.5;
  return RI * A * RI.transpose();
}

template <int N>
double analytic_tangent(const Impl& im, const std::array<Vec3, N>& x, const std::array<Mat3, N>& R,
                        ResVec<N, double>& res, KMat<N>& K) {
  constexpr int n6 = 6 * N, na = 6 * N + 3;  // augmented: + spatial spin of Lambda_r
  constexpr int I = TriadInterpolation<N, double>::I, J = TriadInterpolation<N, double>::J;
  const TriadInterpolation<N, double> ti(R);
  const Mat3& Lr = ti.Lr;
  std::array<Vec3, N> y, gy, gP;
  std::array<Mat3, N> Tk;
  for (int k = 0; k < N; ++k) {
    y[k] = Lr.transpose() * x[k];
    gy[k].setZero();
    gP[k].setZero();
    Tk[k] = so3::tangent<double>(ti.Psi[k]);
  }
  KMat<N> Hq = KMat<N>::Zero();
  const Vec3 CF = im.CF, CM = im.CM;
  double energy = 0.0;
  for (const auto& p : im.gp) {
    Vec3 Psi = Vec3::Zero(), dPsi = Vec3::Zero(), yp = Vec3::Zero();
    for (int k = 0; k < N; ++k) {
      Psi += p.N[k] * ti.Psi[k];
      dPsi += p.dN[k] * ti.Psi[k];
      yp += p.dN[k] * y[k];
    }
    const double invJ = 1.0 / p.J, wJ = p.w * p.J;
    dPsi *= invJ;
    yp *= invJ;
    const Mat3 E = so3::exp<double>(Psi);
    const Mat3 Tinv = so3::tangent_inverse<double>(Psi);
    const Mat3 TinvT = Tinv.transpose();
    const Vec3 rho = E.transpose() * yp;  // Lambda^T r'
    const Vec3 Kc = TinvT * dPsi;        // T^{-T} Psi'
    const Vec3 Gamma = rho - p.Gamma0, Omega = Kc - p.K0;
    const Vec3 F = CF.cwiseProduct(Gamma), M = CM.cwiseProduct(Omega);
    energy += (Gamma.dot(F) + Omega.dot(M)) * (0.5 * wJ);
    // d(Gamma, Omega)/d(y', Psi, Psi') = [[E^T, S(rho) T^{-T}, 0], [0, D(Psi; Psi'), T^{-T}]]
    const Mat3 GgP = so3::skew<double>(rho) * TinvT;
    const Mat3 GoP = so3::tangent_inverse_transpose_derivative<double>(Psi, dPsi);
    const Vec3 ey = E * (F * wJ);
    const Vec3 eP = (GgP.transpose() * F + GoP.transpose() * M) * wJ;
    const Vec3 eQ = (Tinv * M) * wJ;
    // Gauss point Hessian: G^T C G + stresses times second derivatives of Gamma, Omega.
    const Mat3 CGgP = CF.asDiagonal() * GgP, CGoP = CM.asDiagonal() * GoP;
    const Mat3 Hyy = (E * CF.asDiagonal() * E.transpose()) * wJ;
    // d[E F]/dPsi = -S(E F) T^{-1} (so3::rotation_apply_derivative); Hessians of y'.E F and
    // Psi'.T^{-1} M (so3::rotation_bilinear_hessian, tangent_inverse_bilinear_hessian) with
    // the coefficients evaluated once.
    double c[3], dc[3], ddc[3];
    so3::rotation_coefficients_2(Psi.squaredNorm(), c, dc, ddc);
    const Vec3 EF = E * F;
    const Mat3 HyP = (E * CGgP - so3::skew<double>(EF) * Tinv) * wJ;
    const Mat3 HPP = (GgP.transpose() * CGgP + GoP.transpose() * CGoP +
                      so3::bilinear_hessian_<double>(Psi, yp, F, dc[0], ddc[0], c[1], dc[1], ddc[1]) +
                      so3::bilinear_hessian_<double>(Psi, dPsi, M, dc[1], ddc[1], c[2], dc[2], ddc[2])) *
                     wJ;
    const Mat3 HPQ = (CGoP.transpose() * TinvT +
                      so3::tangent_inverse_apply_derivative<double>(Psi, M).transpose()) * wJ;
    const Mat3 HQQ = (Tinv * CM.asDiagonal() * TinvT) * wJ;
    // z = sum_k (a_k y_k, b_k Psi_k, a_k Psi_k), a_k = N_k'/J, b_k = N_k
    std::array<double, N> a, b;
    for (int k = 0; k < N; ++k) a[k] = p.dN[k] * invJ, b[k] = p.N[k];
    for (int k = 0; k < N; ++k) {
      gy[k] += a[k] * ey;
      gP[k] += b[k] * eP + a[k] * eQ;
      const Mat3 PQk = b[k] * HPP + a[k] * HPQ.transpose();  // Psi_k row, Psi column
      const Mat3 QQk = b[k] * HPQ + a[k] * HQQ;              // Psi_k row, Psi' column
      for (int l = 0; l < N; ++l) {
        Hq.template block<3, 3>(6 * k, 6 * l) += (a[k] * a[l]) * Hyy;
        Hq.template block<3, 3>(6 * k, 6 * l + 3) += (a[k] * b[l]) * HyP;
        Hq.template block<3, 3>(6 * k + 3, 6 * l) += (b[k] * a[l]) * HyP.transpose();
        Hq.template block<3, 3>(6 * k + 3, 6 * l + 3) += b[l] * PQk + a[l] * QQk;
      }
    }
  }
  // Residual r = P^T B_a^T g.
  std::array<Vec3, N> tau;  // T_k^T dPi/dPsi_k
  Vec3 h = Vec3::Zero();    // material moment conjugate to Theta_r
  for (int k = 0; k < N; ++k) {
    tau[k] = Tk[k].transpose() * gP[k];
    res.template segment<3>(6 * k) = Lr * gy[k];
    res.template segment<3>(6 * k + 3) = Lr * tau[k];
    h += gy[k].cross(y[k]) - tau[k];
  }
  const Vec3 H = Lr * h;
  Mat3 PI = Mat3::Identity(), PJ = Mat3::Zero();
  if constexpr (I != J) {
    PJ = reference_projection_J(ti.phi, R[I]);
    PI -= PJ;
    res.template segment<3>(6 * J + 3) += PJ.transpose() * H;
  }
  res.template segment<3>(6 * I + 3) += PI.transpose() * H;

  // Material part B_a^T H_q B_a, first in the frame of Lambda_r (B_a without Lambda_r^T).
  Eigen::Matrix<double, n6, na> X;
  X.template rightCols<3>().setZero();
  for (int l = 0; l < N; ++l) {
    X.template middleCols<3>(6 * l) = Hq.template middleCols<3>(6 * l);
    X.template middleCols<3>(6 * l + 3) = Hq.template middleCols<3>(6 * l + 3) * Tk[l];
    X.template rightCols<3>() += X.template middleCols<3>(6 * l) * so3::skew<double>(y[l]) -
                                 X.template middleCols<3>(6 * l + 3);
  }
  Eigen::Matrix<double, na, na> Y;
  Y.template bottomRows<3>().setZero();
  for (int k = 0; k < N; ++k) {
    Y.template middleRows<3>(6 * k) = X.template middleRows<3>(6 * k);
    Y.template middleRows<3>(6 * k + 3) = Tk[k].transpose() * X.template middleRows<3>(6 * k + 3);
    Y.template bottomRows<3>() -= so3::skew<double>(y[k]) * Y.template middleRows<3>(6 * k) +
                                  Y.template middleRows<3>(6 * k + 3);
  }
  Eigen::Matrix<double, na, na> Ka;
  for (int i = 0; i < na; i += 3)
    for (int j = 0; j < na; j += 3)
      Ka.template block<3, 3>(i, j) = Lr * Y.template block<3, 3>(i, j) * Lr.transpose();

  // Geometric part: variation of B_a^T at fixed g (spatial).
  Mat3 Srr = Mat3::Zero(), Gsum = Mat3::Zero();
  for (int k = 0; k < N; ++k) {
    const Mat3 Sg = so3::skew<double>(Vec3(Lr * gy[k]));
    const Mat3 G = Lr * so3::tangent_transpose_derivative<double>(ti.Psi[k], gP[k]) * Tk[k] *
                   Lr.transpose();
    Ka.template block<3, 3>(6 * k, n6) -= Sg;
    Ka.template block<3, 3>(6 * k + 3, n6) -= so3::skew<double>(Vec3(Lr * tau[k])) + G;
    Ka.template block<3, 3>(6 * k + 3, 6 * k + 3) += G;
    Ka.template block<3, 3>(n6, 6 * k) += Sg;
    Ka.template block<3, 3>(n6, 6 * k + 3) -= G;
    Srr += so3::skew<double>(gy[k]) * so3::skew<double>(y[k]);
    Gsum += G;
  }
  Ka.template block<3, 3>(n6, n6) += Gsum - so3::skew<double>(H) + Lr * Srr * Lr.transpose();

  // K = P^T Ka P + d(P^T)|_H (dtheta_r = P_I dtheta_I + P_J dtheta_J).
  project_reference<n6>(Ka, 6 * I + 3, 6 * J + 3, PI, PJ, R[I], ti.phi, H, K);
  return energy;
}

template <int N>
double residual_ad_n(const Impl& im, const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                     Eigen::VectorXd& residual, Eigen::MatrixXd* tangent) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  residual.resize(6 * N);
  if (!tangent) {
    ResVec<N, double> r;
    const double e = kernel<N, double>(im, xa, Ra, &r, nullptr);
    residual = r;
    return e;
  }
  using Der = Eigen::Matrix<double, 6 * N, 1>;
  using AD = Eigen::AutoDiffScalar<Der>;
  std::array<Vec3T<AD>, N> xd;
  std::array<Mat3T<AD>, N> Rd;
  for (int k = 0; k < N; ++k) {
    Vec3T<AD> w;
    for (int a = 0; a < 3; ++a) {
      xd[k](a) = AD(xa[k](a), 6 * N, 6 * k + a);
      w(a) = AD(0.0, 6 * N, 6 * k + 3 + a);
    }
    Rd[k] = so3::exp<AD>(w) * Ra[k].template cast<AD>();  // left multiplicative seed
  }
  ResVec<N, AD> r;
  const AD e = kernel<N, AD>(im, xd, Rd, &r, nullptr);
  tangent->resize(6 * N, 6 * N);
  for (int i = 0; i < 6 * N; ++i) {
    residual(i) = r(i).value();
    tangent->row(i) = r(i).derivatives().transpose();
  }
  return e.value();
}

template <int N>
double residual_n(const Impl& im, const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                  Eigen::VectorXd& residual, Eigen::MatrixXd* tangent) {
  if (!tangent) return residual_ad_n<N>(im, x, R, residual, nullptr);
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  ResVec<N, double> r;
  KMat<N> K;
  const double e = analytic_tangent<N>(im, xa, Ra, r, K);
  residual = r;
  *tangent = K;
  return e;
}

template <int N>
std::vector<GaussPointOutput> output_n(const Impl& im, const std::vector<Vec3>& x,
                                       const std::vector<Mat3>& R) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  std::vector<GaussPointOutput> out;
  kernel<N, double>(im, xa, Ra, nullptr, &out);
  return out;
}

template <int N>
void interpolate_n(const std::vector<Vec3>& x, const std::vector<Mat3>& R, double xi,
                   Vec3& position, Mat3& triad) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  double Nv[kMaxNodes], dN[kMaxNodes];
  lagrange(N, xi, Nv, dN);
  const TriadInterpolation<N, double> ti(Ra);
  Vec3 psi = Vec3::Zero();
  position.setZero();
  for (int k = 0; k < N; ++k) {
    position += Nv[k] * xa[k];
    psi += Nv[k] * ti.Psi[k];
  }
  triad = ti.Lr * so3::exp<double>(psi);
}

// Generalized spin shape functions at xi (Crisfield & Jelenic 1999). With
// Lambda(xi) = Lambda_r exp(S(Psi)), Psi = sum_k N_k Psi_k:
//   dtheta(xi) = dtheta_r + Lambda_r T^{-1}(Psi) dPsi,
//   dPsi_k = T(Psi_k) Lambda_r^T (dtheta_k - dtheta_r),
//   dtheta_r = P_I dtheta_I + P_J dtheta_J,  P_J = Lambda_I A(phi) Lambda_I^T,
//   A = 1/2 T^{-1}(phi/2) T(phi)  (from Lambda_r = Lambda_I exp(phi/2), phi = rv(L_I^T L_J)).
// So spin_k = N_k C T(Psi_k) Lambda_r^T + (I - C D Lambda_r^T) P_k, C = Lambda_r T^{-1}(Psi),
// D = sum_k N_k T(Psi_k), P_k = 0 except for the reference nodes I, J. A rigid rotation
// (all dtheta_k equal) gives dtheta(xi) = dtheta_k, the check of this formula.
template <int N, typename S>
Eigen::Matrix<S, 3, 3 * N> spin_shape(const std::array<Mat3T<S>, N>& R, const double* Nv) {
  const TriadInterpolation<N, S> ti(R);
  constexpr int I = TriadInterpolation<N, S>::I, J = TriadInterpolation<N, S>::J;
  Vec3T<S> Psi = Vec3T<S>::Zero();
  for (int k = 0; k < N; ++k) Psi += S(Nv[k]) * ti.Psi[k];
  const Mat3T<S> C = ti.Lr * so3::tangent_inverse<S>(Psi);
  std::array<Mat3T<S>, N> Tk;
  Mat3T<S> D = Mat3T<S>::Zero();
  for (int k = 0; k < N; ++k) {
    Tk[k] = so3::tangent<S>(ti.Psi[k]);
    D += S(Nv[k]) * Tk[k];
  }
  const Mat3T<S> LrT = ti.Lr.transpose();
  const Mat3T<S> Er = Mat3T<S>::Identity() - C * D * LrT;  // acts on dtheta_r
  Eigen::Matrix<S, 3, 3 * N> spin;
  for (int k = 0; k < N; ++k) spin.template middleCols<3>(3 * k) = S(Nv[k]) * C * Tk[k] * LrT;
  if constexpr (I == J) {
    spin.template middleCols<3>(3 * I) += Er;
  } else {
    const Vec3T<S> half = ti.phi * S(0.5);
    const Mat3T<S> A = S(0.5) * so3::tangent_inverse<S>(half) * so3::tangent<S>(ti.phi);
    const Mat3T<S> PJ = R[I] * A * R[I].transpose();
    spin.template middleCols<3>(3 * I) += Er * (Mat3T<S>::Identity() - PJ);
    spin.template middleCols<3>(3 * J) += Er * PJ;
  }
  return spin;
}

template <int N>
SectionKinematics section_n(const std::vector<Vec3>& x, const std::vector<Mat3>& R, double xi) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  double Nv[kMaxNodes], dN[kMaxNodes];
  lagrange(N, xi, Nv, dN);
  SectionKinematics s;
  s.xi = xi;
  interpolate_n<N>(x, R, xi, s.position, s.triad);
  s.N.assign(Nv, Nv + N);
  s.spin = spin_shape<N, double>(Ra, Nv);
  return s;
}

// Reference tangent of spin_stiffness: forward AD of spin_shape (left multiplicative seeds).
template <int N>
Eigen::MatrixXd spin_stiffness_ad_n(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                                    double xi, const Vec3& m) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  double Nv[kMaxNodes], dN[kMaxNodes];
  lagrange(N, xi, Nv, dN);
  using Der = Eigen::Matrix<double, 3 * N, 1>;
  using AD = Eigen::AutoDiffScalar<Der>;
  std::array<Mat3T<AD>, N> Rd;
  for (int k = 0; k < N; ++k) {
    Vec3T<AD> w;
    for (int a = 0; a < 3; ++a) w(a) = AD(0.0, 3 * N, 3 * k + a);
    Rd[k] = so3::exp<AD>(w) * Ra[k].template cast<AD>();  // left multiplicative seed
  }
  const Eigen::Matrix<AD, 3, 3 * N> spin = spin_shape<N, AD>(Rd, Nv);
  const Eigen::Matrix<AD, 3 * N, 1> g = spin.transpose() * m.template cast<AD>();
  Eigen::MatrixXd G(3 * N, 3 * N);
  for (int i = 0; i < 3 * N; ++i) G.row(i) = g(i).derivatives().transpose();
  return G;
}

// T(psi) and d[T(psi)^T v]/dpsi from one evaluation of the coefficients (the formulas of
// so3::tangent and so3::tangent_transpose_derivative; one tan instead of two per node).
inline void tangent_and_transpose_derivative(const Vec3& psi, const Vec3& v, Mat3& T, Mat3& Dt) {
  const double t2 = psi.squaredNorm();
  double c, d, dd;
  so3::tangent_coefficients<double>(t2, c, d, dd);
  const double dc = -d - t2 * dd;
  const double pv = psi.dot(v);
  const Mat3 pp = psi * psi.transpose();
  T = c * Mat3::Identity() + d * pp - 0.5 * so3::skew<double>(psi);
  Dt = (2.0 * dc) * (v * psi.transpose()) + (2.0 * dd * pv) * pp +
       d * (pv * Mat3::Identity() + psi * v.transpose()) - 0.5 * so3::skew<double>(v);
}

template <int N>
using SpinMat = Eigen::Matrix<double, 3 * N, 3 * N>;

// Analytic spin stiffness: the derivative of g = spin^T m (spin_shape above) at fixed m.
// With B_k = N_k T(Psi_k) Lambda_r^T and nu = T^{-T}(Psi) Lambda_r^T m, the work of m on the
// section spin splits over the nodal spins and the spin of the reference triad:
//   m.dtheta(xi) = sum_k g_k.dtheta_k + H.dtheta_r,  g_k = B_k^T nu,  H = m - sum_k g_k.
// Varying g_k with dLambda_r = S(dtheta_r) Lambda_r, dPsi_k = T_k Lambda_r^T (dtheta_k -
// dtheta_r), d[T^{-T}(Psi) u]/dPsi = D(Psi; u) and d[T_k^T v]/dPsi_k = Dt_k(v) gives, on the
// augmented spins (dtheta_0 .. dtheta_{n-1}, dtheta_r),
//   dg_k/dtheta_l = X_k B_l + delta_kl Lambda_r Dt_k(nu) B_k,      X_k = B_k^T D(Psi; mu),
//   dg_k/dtheta_r = -sum_l dg_k/dtheta_l - S(g_k) + B_k^T T^{-T}(Psi) Lambda_r^T S(m),
//   dH = -sum_k dg_k (m fixed),
// and project_reference folds dtheta_r into the reference nodes (with the variation of P_J).
template <int N>
void spin_stiffness_fixed(const std::array<Mat3, N>& R, const double* Nv, const Vec3& m,
                          SpinMat<N>& G) {
  constexpr int n3 = 3 * N, na = 3 * N + 3;
  constexpr int I = TriadInterpolation<N, double>::I, J = TriadInterpolation<N, double>::J;
  const TriadInterpolation<N, double> ti(R);
  const Mat3 LrT = ti.Lr.transpose();
  Vec3 Psi = Vec3::Zero();
  for (int k = 0; k < N; ++k) Psi += Nv[k] * ti.Psi[k];
  const Vec3 mu = LrT * m;
  const Mat3 TinvT = so3::tangent_inverse<double>(Psi).transpose();
  const Vec3 nu = TinvT * mu;
  const Mat3 Dmu = so3::tangent_inverse_transpose_derivative<double>(Psi, mu);
  const Mat3 Y = TinvT * LrT * so3::skew<double>(m);
  std::array<Mat3, N> B, X;
  Eigen::Matrix<double, na, na> Ka;
  Vec3 H = m;
  for (int k = 0; k < N; ++k) {
    Mat3 Tk, Dt;
    tangent_and_transpose_derivative(ti.Psi[k], nu, Tk, Dt);
    B[k] = Nv[k] * (Tk * LrT);
    X[k] = B[k].transpose() * Dmu;
    const Vec3 gk = B[k].transpose() * nu;
    H -= gk;
    Ka.template block<3, 3>(3 * k, 3 * k) = ti.Lr * Dt * B[k];
    Ka.template block<3, 3>(3 * k, n3) = B[k].transpose() * Y - so3::skew<double>(gk);
  }
  for (int k = 0; k < N; ++k) {
    Mat3 rowsum = Mat3::Zero();
    for (int l = 0; l < N; ++l) {
      Mat3 b = X[k] * B[l];
      if (l == k) b += Ka.template block<3, 3>(3 * k, 3 * k);
      Ka.template block<3, 3>(3 * k, 3 * l) = b;
      rowsum += b;
    }
    Ka.template block<3, 3>(3 * k, n3) -= rowsum;
  }
  for (int l = 0; l <= N; ++l) {
    Mat3 colsum = Mat3::Zero();
    for (int k = 0; k < N; ++k) colsum += Ka.template block<3, 3>(3 * k, 3 * l);
    Ka.template block<3, 3>(n3, 3 * l) = -colsum;
  }
  Mat3 PI = Mat3::Identity(), PJ = Mat3::Zero();
  if constexpr (I != J) {
    PJ = reference_projection_J(ti.phi, R[I]);
    PI -= PJ;
  }
  project_reference<n3>(Ka, 3 * I, 3 * J, PI, PJ, R[I], ti.phi, H, G);
}

template <int N>
void spin_stiffness_n(const std::vector<Vec3>& x, const std::vector<Mat3>& R, double xi,
                      const Vec3& m, SpinMat<N>& G) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(x, R, xa, Ra);
  double Nv[kMaxNodes], dN[kMaxNodes];
  lagrange(N, xi, Nv, dN);
  spin_stiffness_fixed<N>(Ra, Nv, m, G);
}

// Reference curvature K0 and strain Lambda0^T X0' at a point, from the same interpolation.
template <int N>
void reference_strains(const std::vector<Vec3>& X0, const std::vector<Mat3>& L0, Impl::Point& p) {
  std::array<Vec3, N> xa;
  std::array<Mat3, N> Ra;
  to_arrays<N>(X0, L0, xa, Ra);
  const TriadInterpolation<N, double> ti(Ra);
  Vec3 Psi = Vec3::Zero(), dPsi = Vec3::Zero(), Xp = Vec3::Zero();
  for (int k = 0; k < N; ++k) {
    Psi += p.N[k] * ti.Psi[k];
    dPsi += p.dN[k] * ti.Psi[k];
    Xp += p.dN[k] * xa[k];
  }
  p.J = Xp.norm();
  if (!(p.J > 0.0)) throw std::invalid_argument("SimoReissnerElement: degenerate reference geometry");
  dPsi /= p.J;
  Xp /= p.J;
  p.K0 = so3::tangent_inverse<double>(Psi).transpose() * dPsi;
  p.Gamma0 = (ti.Lr * so3::exp<double>(Psi)).transpose() * Xp;
}

template <typename F>
decltype(auto) dispatch(int n, F&& f) {
  switch (n) {
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    default: throw std::invalid_argument("SimoReissnerElement: 2..5 nodes supported");
  }
}

std::vector<Impl::Point> make_rule(int n, int points, const std::vector<Vec3>& X0,
                                   const std::vector<Mat3>& L0) {
  std::vector<double> xs, ws;
  gauss_legendre(points, xs, ws);
  std::vector<Impl::Point> rule(points);
  for (int q = 0; q < points; ++q) {
    auto& p = rule[q];
    p.xi = xs[q];
    p.w = ws[q];
    p.N.fill(0.0);
    p.dN.fill(0.0);
    lagrange(n, p.xi, p.N.data(), p.dN.data());
    dispatch(n, [&](auto c) { reference_strains<decltype(c)::value>(X0, L0, p); });
  }
  return rule;
}

}  // namespace

struct SimoReissnerElement::Impl : ElementData {};

namespace {
void fill_element_data(ElementData& d, std::vector<Vec3> X0, std::vector<Mat3> Lambda0,
                       const section::SectionStiffness& k, int gauss_points) {
  const int n = int(X0.size());
  if (n < 2 || n > kMaxNodes) throw std::invalid_argument("SimoReissnerElement: 2..5 nodes supported");
  if (int(Lambda0.size()) != n) throw std::invalid_argument("SimoReissnerElement: X0 and Lambda0 sizes differ");
  for (const auto& L : Lambda0)
    if ((L.transpose() * L - Mat3::Identity()).norm() > 1e-8 || L.determinant() < 0.0)
      throw std::invalid_argument("SimoReissnerElement: reference triad is not a rotation");
  if (gauss_points == 0) gauss_points = n - 1;
  if (gauss_points < 1 || gauss_points > 20) throw std::invalid_argument("SimoReissnerElement: 1..20 Gauss points");
  ElementData* im = &d;
  im->n = n;
  im->CF = Vec3(k.EA, k.GA2, k.GA3);
  im->CM = Vec3(k.GIT, k.EI2, k.EI3);
  im->gp = make_rule(n, gauss_points, X0, Lambda0);
  im->load = make_rule(n, n + 3, X0, Lambda0);
  im->X0 = std::move(X0);
  im->L0 = std::move(Lambda0);
}
}  // namespace

SimoReissnerElement::SimoReissnerElement(std::vector<Vec3> X0, std::vector<Mat3> Lambda0,
                                         section::SectionStiffness k, int gauss_points) {
  auto im = std::make_shared<Impl>();
  fill_element_data(*im, std::move(X0), std::move(Lambda0), k, gauss_points);
  impl_ = std::move(im);
}

// Reference tangent by forward AD of the residual kernel (declared in the header).
double residual_ad_tangent(const std::vector<Vec3>& X0, const std::vector<Mat3>& Lambda0,
                           const section::SectionStiffness& k, int gauss_points,
                           const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                           Eigen::VectorXd& residual, Eigen::MatrixXd& tangent) {
  ElementData im;
  fill_element_data(im, X0, Lambda0, k, gauss_points);
  return dispatch(im.n, [&](auto c) {
    return residual_ad_n<decltype(c)::value>(im, x, R, residual, &tangent);
  });
}

int SimoReissnerElement::num_nodes() const { return impl_->n; }

double SimoReissnerElement::reference_length() const {
  double L = 0.0;
  for (const auto& p : impl_->load) L += p.w * p.J;
  return L;
}

double SimoReissnerElement::energy(const std::vector<Vec3>& x, const std::vector<Mat3>& R) const {
  return dispatch(impl_->n, [&](auto c) { return energy_n<decltype(c)::value>(*impl_, x, R); });
}

double SimoReissnerElement::residual(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                                     Eigen::VectorXd& residual, Eigen::MatrixXd* tangent) const {
  return dispatch(impl_->n, [&](auto c) {
    return residual_n<decltype(c)::value>(*impl_, x, R, residual, tangent);
  });
}

std::vector<GaussPointOutput> SimoReissnerElement::gauss_output(const std::vector<Vec3>& x,
                                                                const std::vector<Mat3>& R) const {
  return dispatch(impl_->n, [&](auto c) { return output_n<decltype(c)::value>(*impl_, x, R); });
}

Eigen::VectorXd SimoReissnerElement::line_load(const Vec3& q) const {
  const int n = impl_->n;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6 * n);
  for (const auto& p : impl_->load)
    for (int k = 0; k < n; ++k) f.segment<3>(6 * k) += (p.w * p.J * p.N[k]) * q;
  return f;
}

void SimoReissnerElement::interpolate(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                                      double xi, Vec3& position, Mat3& triad) const {
  dispatch(impl_->n, [&](auto c) { interpolate_n<decltype(c)::value>(x, R, xi, position, triad); });
}

SectionKinematics SimoReissnerElement::section(const std::vector<Vec3>& x,
                                               const std::vector<Mat3>& R, double xi) const {
  return dispatch(impl_->n, [&](auto c) { return section_n<decltype(c)::value>(x, R, xi); });
}

Eigen::MatrixXd SimoReissnerElement::spin_stiffness(const std::vector<Vec3>& x,
                                                    const std::vector<Mat3>& R, double xi,
                                                    const Vec3& m) const {
  return dispatch(impl_->n, [&](auto c) -> Eigen::MatrixXd {
    SpinMat<decltype(c)::value> G;
    spin_stiffness_n<decltype(c)::value>(x, R, xi, m, G);
    return G;
  });
}

void SimoReissnerElement::add_spin_stiffness(const std::vector<Vec3>& x,
                                             const std::vector<Mat3>& R, double xi,
                                             const Vec3& m, Eigen::Ref<Eigen::MatrixXd> tangent,
                                             int offset) const {
  const int n = impl_->n;
  if (offset < 0 || tangent.rows() < offset + 6 * n || tangent.cols() < offset + 6 * n)
    throw std::invalid_argument("SimoReissnerElement::add_spin_stiffness: tangent too small");
  dispatch(n, [&](auto c) {
    constexpr int N = decltype(c)::value;
    SpinMat<N> G;
    spin_stiffness_n<N>(x, R, xi, m, G);
    for (int k = 0; k < N; ++k)
      for (int l = 0; l < N; ++l)
        tangent.template block<3, 3>(offset + 6 * k + 3, offset + 6 * l + 3) +=
            G.template block<3, 3>(3 * k, 3 * l);
  });
}

Eigen::MatrixXd SimoReissnerElement::spin_stiffness_ad(const std::vector<Vec3>& x,
                                                       const std::vector<Mat3>& R, double xi,
                                                       const Vec3& m) const {
  return dispatch(impl_->n,
                  [&](auto c) { return spin_stiffness_ad_n<decltype(c)::value>(x, R, xi, m); });
}

void SimoReissnerElement::reference_section(double xi, Vec3& position, Mat3& triad) const {
  interpolate(impl_->X0, impl_->L0, xi, position, triad);
}

double SimoReissnerElement::reference_jacobian(double xi) const {
  double Nv[kMaxNodes], dN[kMaxNodes];
  lagrange(impl_->n, xi, Nv, dN);
  Vec3 Xp = Vec3::Zero();
  for (int k = 0; k < impl_->n; ++k) Xp += dN[k] * impl_->X0[k];
  return Xp.norm();
}

}  // namespace sectio::beam
