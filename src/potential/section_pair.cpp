#include "potential/section_pair.hpp"

#include "so3/so3.hpp"

namespace sectio::potential {

RelativeCoordinates relative_coordinates(const Vec3& r1, const Mat3& Lambda1, const Vec3& r2,
                                         const Mat3& Lambda2) {
  RelativeCoordinates q;
  q.r21 = r2 - r1;                                           // eq. (25a)
  q.R21 = Lambda1.transpose() * q.r21;                       // eq. (28)
  q.Psi21 = so3::log<double>(Lambda1.transpose() * Lambda2);  // eq. (29)
  q.psi21 = Lambda1 * q.Psi21;                               // eq. (28) = rv(Lambda2 Lambda1^T)
  return q;
}

Mat6x12 variation_matrix(const RelativeCoordinates& q, const Mat3& Lambda1) {
  Mat6x12 B = Mat6x12::Zero();
  const Mat3 Lt = Lambda1.transpose();
  // eq. (33a): dR21 = Lambda1^T (dr2 - dr1 - dtheta1 x r21)
  B.block<3, 3>(0, 0) = -Lt;
  B.block<3, 3>(0, 3) = Lt * so3::skew<double>(q.r21);
  B.block<3, 3>(0, 6) = Lt;
  // eq. (33b): dPsi21 = T(Psi21) Lambda1^T (dtheta2 - dtheta1)
  const Mat3 TLt = so3::tangent<double>(q.Psi21) * Lt;
  B.block<3, 3>(3, 3) = -TLt;
  B.block<3, 3>(3, 9) = TLt;
  return B;
}

Mat3 tangent_transpose_derivative(const Vec3& psi, const Vec3& v) {
  // T^T(psi) v = c v + d psi (psi.v) + 1/2 psi x v with c = (t/2) cot(t/2), d = (1-c)/t^2,
  // both functions of t2 = psi.psi; c' = dc/dt2 = -d - t2 d'.
  const double t2 = psi.squaredNorm();
  double d, dd;  // d and dd = d d/d t2
  if (t2 < 1e-2) {
    // (t/2)cot(t/2) = 1 - t2/12 - t2^2/720 - t2^3/30240 - t2^4/1209600 - t2^5/47900160
    d = 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0 +
                                                                       t2 / 47900160.0)));
    dd = 1.0 / 720.0 +
         t2 * (2.0 / 30240.0 + t2 * (3.0 / 1209600.0 + t2 * (4.0 / 47900160.0)));
  } else {
    const double t = std::sqrt(t2);
    const double h = 0.5 * t;
    const double sh = std::sin(h);
    const double cot = std::cos(h) / sh;
    const double c = h * cot;
    d = (1.0 - c) / t2;
    const double dc_dt = 0.5 * cot - t / (4.0 * sh * sh);
    const double dc = dc_dt / (2.0 * t);
    dd = (-dc - d) / t2;
  }
  const double dc = -d - t2 * dd;
  const double pv = psi.dot(v);
  Mat3 D = 2.0 * dc * v * psi.transpose() + 2.0 * dd * pv * psi * psi.transpose() +
           d * (pv * Mat3::Identity() + psi * v.transpose()) -
           0.5 * so3::skew<double>(v);
  return D;
}

PairResult evaluate_pair(const SsipLaw& law, const Vec3& r1, const Mat3& Lambda1, const Vec3& r2,
                         const Mat3& Lambda2, bool want_tangent) {
  PairResult out;
  out.q = relative_coordinates(r1, Lambda1, r2, Lambda2);
  const RelativeCoordinates& q = out.q;
  const LawValue lv = law.evaluate(q.R21, q.Psi21, want_tangent ? Order::hessian : Order::gradient);
  out.pi = lv.pi;
  const Vec3 gR = lv.gradient.head<3>();
  const Vec3 gP = lv.gradient.tail<3>();
  const Mat3 Tt = so3::tangent<double>(q.Psi21).transpose();
  out.F2 = gR;       // eq. (53b)
  out.M2 = Tt * gP;  // eq. (53b), multiplicative derivative
  out.f2 = Lambda1 * out.F2;
  out.m2 = Lambda1 * out.M2;
  out.f1 = -out.f2;                           // eq. (46a)
  out.m1 = -out.m2 - q.r21.cross(out.f2);     // eq. (46b)
  out.residual << out.f1, out.m1, out.f2, out.m2;
  if (!want_tangent) return out;

  const Mat6x12 B = variation_matrix(q, Lambda1);
  // K = d(F2, M2)/d(R21, Psi21)
  Mat6 K;
  K.topRows<3>() = lv.hessian.topRows<3>();
  K.bottomRows<3>() = Tt * lv.hessian.bottomRows<3>();
  K.block<3, 3>(3, 3) += tangent_transpose_derivative(q.Psi21, gP);
  Mat6 P = Mat6::Zero();
  P.block<3, 3>(0, 0) = Lambda1;
  P.block<3, 3>(3, 3) = Lambda1;
  Mat6x12 G = P * K * B;  // d(f2, m2) from the change of (F2, M2)
  // f2 = Lambda1 F2, m2 = Lambda1 M2: the spin dtheta1 rotates them, d(Lambda1 A) = -S(a) dth1.
  G.block<3, 3>(0, 3) -= so3::skew<double>(out.f2);
  G.block<3, 3>(3, 3) -= so3::skew<double>(out.m2);
  Mat12& Kt = out.tangent;
  Kt.block<6, 12>(6, 0) = G;
  Kt.block<3, 12>(0, 0) = -G.topRows<3>();
  // m1 = -m2 - r21 x f2: d m1 = -d m2 - S(r21) d f2 + S(f2) (dr2 - dr1)
  Kt.block<3, 12>(3, 0) = -G.bottomRows<3>() - so3::skew<double>(q.r21) * G.topRows<3>();
  Kt.block<3, 3>(3, 0) -= so3::skew<double>(out.f2);
  Kt.block<3, 3>(3, 6) += so3::skew<double>(out.f2);
  return out;
}

}  // namespace sectio::potential
