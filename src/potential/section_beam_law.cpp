#include "potential/section_beam_law.hpp"

#include <type_traits>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "so3/so3.hpp"

namespace sectio::potential {

namespace {

using Vec3 = Eigen::Vector3d;

// Gap g between the disk (c1, t1, R1) and the cylinder (axis p2 + R d2, radius R2), and
// sqrt(2 R*), on any scalar (double or nested forward AD). The disk's closest point to the
// axis is c1 + R1 (cos phi a + sin phi b), a = u* (the unit projection of -n onto the disk
// plane, n the unit normal from the axis to c1), b = t1 x a, phi minimizing the squared
// distance f(phi) from the axis: Newton in double to convergence, then two Newton steps in
// the scalar S, which carry the exact first and second derivatives of phi (the Newton map
// has zero slope at its fixed point). For a section parallel or perpendicular to the axis
// phi = 0; at an oblique crossing phi != 0 away from the crossing point, and u* alone would
// give the profile of g_s along beam 1 wrong at leading order (docs/sbip.md).
// The gap depends on c1 and p2 through delta = c1 - p2 only (translation invariance), so the
// AD runs in the 9 variables (delta, t1, d2).
template <typename S>
void geometry(const Eigen::Matrix<S, 3, 1>& delta, const Eigen::Matrix<S, 3, 1>& t1,
              const Eigen::Matrix<S, 3, 1>& d2, double R1, double R2, double eps, S& gap,
              S& root_2R) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using V = Eigen::Matrix<S, 3, 1>;
  const V t2 = d2 / sqrt(d2.dot(d2));
  auto perp = [&](const V& x) -> V { return x - x.dot(t2) * t2; };
  const V w = perp(delta);                              // from the axis to c1
  const V n = w / sqrt(w.dot(w) + S(eps * eps));        // unit normal (smoothed)
  const V v = n.dot(t1) * t1 - n;                       // -n projected onto the disk plane
  const V a = v / sqrt(v.dot(v) + S(1e-12));            // unit (smoothed, dimensionless)
  const V b = t1.cross(a);
  const V pa = perp(a), pb = perp(b);
  const S al = w.dot(a), be = w.dot(b), ga = pa.dot(pa), de = pa.dot(pb), ep = pb.dot(pb);
  const S r1(R1);
  // f(phi) = |w|^2 + 2 R1 (al cos + be sin) + R1^2 (ga cos^2 + 2 de cos sin + ep sin^2)
  auto step = [&](const auto& phi, const auto& A, const auto& B, const auto& G, const auto& D,
                  const auto& E, const auto& r) {
    // (Named types, not auto: AutoDiff returns a different expression type for each call,
    // which clang refuses in one declaration.)
    using T = std::decay_t<decltype(phi)>;
    const T c = cos(phi), s = sin(phi), c2 = cos(2.0 * phi), s2 = sin(2.0 * phi);
    const T d1 = 2.0 * r * (B * c - A * s) + r * r * ((E - G) * s2 + 2.0 * D * c2);
    const T dd = -2.0 * r * (A * c + B * s) + r * r * (2.0 * (E - G) * c2 - 4.0 * D * s2);
    return std::make_pair(d1, dd);
  };
  double phi = 0;
  {
    const double A = so3::value_of(al), B = so3::value_of(be), G = so3::value_of(ga),
                 D = so3::value_of(de), E = so3::value_of(ep);
    for (int it = 0; it < 40; ++it) {
      const auto [d1, dd] = step(phi, A, B, G, D, E, R1);
      if (!(dd > 0)) break;  // not near a minimum (far outside the SBIP's range): keep u*
      const double dphi = d1 / dd;
      phi -= dphi;
      if (std::abs(dphi) < 1e-15) break;
    }
    if (!std::isfinite(phi) || std::abs(phi) > 1.5) phi = 0;
  }
  S ph(phi);
  for (int k = 0; k < 2; ++k) {
    const auto [d1, dd] = step(ph, al, be, ga, de, ep, r1);
    if (so3::value_of(dd) > 0) ph = ph - d1 / dd;
  }
  const S c = cos(ph), s = sin(ph);
  const S f = w.dot(w) + 2.0 * r1 * (al * c + be * s) +
              r1 * r1 * (ga * c * c + 2.0 * de * c * s + ep * s * s);
  gap = sqrt(f + S(eps * eps)) - R2;
  const S ca = t1.dot(t2);
  const S inv_R = S(1.0 / R1) + ca * ca * S(1.0 / R2);
  root_2R = sqrt(S(2.0) / inv_R);
}

}  // namespace

namespace {
constexpr const char* kTouch = "section_beam: the section touches or penetrates the partner beam";
}  // namespace

double SectionBeamLaw::prefactor(double k, double m, double rho1, double rho2) {
  if (!(m > 4.5)) throw std::invalid_argument("section_beam needs m > 4.5");
  const double n = m - 4.0;
  const double Cn = 2.0 * std::numbers::pi * k * rho1 * rho2 / ((m - 2.0) * (m - 3.0) * (m - 4.0));
  // B(1/2, n - 1/2) = sqrt(pi) Gamma(n - 1/2) / Gamma(n), through lgamma (large m)
  const double B = std::sqrt(std::numbers::pi) * std::exp(std::lgamma(n - 0.5) - std::lgamma(n));
  return Cn * B;
}

std::vector<SectionBeamLaw::Term> SectionBeamLaw::power_terms(const MoleculePotential& phi) {
  for (const PotentialTerm& t : phi.terms())
    if (t.kind == PotentialTerm::Kind::Power && !(t.m > 4.5)) {
      std::ostringstream m;
      m << "section_beam exists for power terms with m > 4.5 only (got m = " << t.m
        << "): its Derjaguin integral across the disk, int (g + w^2/2R)^(4-m) dw, converges "
           "only for m - 4 > 1/2";
      throw std::invalid_argument(m.str());
    }
  try {  // the same terms as small_gap (Lennard-Jones as m = 12 and m = 6)
    return DiskSmallGapLaw::power_terms(phi);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("section_beam, like small_gap: ") + e.what());
  }
}

SectionBeamLaw::SectionBeamLaw(const std::vector<Term>& terms, double rho1, double radius1,
                               double rho2, double radius2, const GapRegularization& regularization)
    : R1_(radius1), R2_(radius2), eps_(1e-6 * (radius1 + radius2)) {
  if (!(radius1 > 0 && radius2 > 0)) throw std::invalid_argument("section_beam needs positive radii");
  if (!(rho1 > 0 && rho2 > 0)) throw std::invalid_argument("section_beam needs positive densities");
  if (terms.empty()) throw std::invalid_argument("section_beam needs a molecule law");
  for (const Term& t : terms) sum_.powers.push_back({prefactor(t.k, t.m, rho1, rho2), 4.5 - t.m});
  sum_.regularize(regularization);
}

GapPowerSum::Value SectionBeamLaw::of_gap(double g) const {
  return sum_.of_gap(g, kTouch);
}

double SectionBeamLaw::gap(const Vec3& c1, const Vec3& t1, const Vec3& p2, const Vec3& d2) const {
  double g = 0, rf = 0;
  geometry<double>(Vec3(c1 - p2), t1, d2, R1_, R2_, eps_, g, rf);
  return g;
}

SectionBeamLaw::Value SectionBeamLaw::evaluate(const Vec3& c1, const Vec3& t1, const Vec3& p2,
                                               const Vec3& d2, bool want_hessian) const {
  return evaluate(c1, t1, p2, d2, want_hessian ? Order::hessian : Order::gradient);
}

SectionBeamLaw::Value SectionBeamLaw::evaluate(const Vec3& c1, const Vec3& t1, const Vec3& p2,
                                               const Vec3& d2, Order order) const {
  if (order == Order::value) {  // the geometry without derivatives, the gap sum without d1, d2
    // On an AD scalar with no derivatives (zero-size: no derivative work): Eigen then runs the
    // same scalar arithmetic as on the AD paths (not its vectorized double kernels), so that the
    // value is theirs bit for bit (in doubles it differs by round-off, which the cancellation
    // in the gap amplifies to ~2e-14 relative).
    using Plain = Eigen::AutoDiffScalar<Eigen::Matrix<double, 0, 1>>;
    using V = Eigen::Matrix<Plain, 3, 1>;
    const Vec3 delta = c1 - p2;
    const V x = delta.cast<Plain>(), t = t1.cast<Plain>(), d = d2.cast<Plain>();
    Plain G, R;
    geometry<Plain>(x, t, d, R1_, R2_, eps_, G, R);
    Value out;
    const double g = G.value(), rf = R.value();
    out.gap = g;
    out.inv_R_star = 2.0 / (rf * rf);
    out.pi = rf * sum_.of_gap(g, kTouch, Order::value).pi;
    return out;
  }
  const bool want_hessian = order == Order::hessian;
  constexpr int N = 9;  // (delta = c1 - p2, t1, d2)
  using VN = Eigen::Matrix<double, N, 1>;
  using MN = Eigen::Matrix<double, N, N>;
  using Inner = Eigen::AutoDiffScalar<VN>;
  Value out;
  VN gg9, gr9;  // gradients of the gap and of sqrt(2 R*)
  MN Hg9 = MN::Zero(), Hr9 = MN::Zero();
  double g = 0, rf = 0;
  const Vec3 delta = c1 - p2;
  const Vec3* in[3] = {&delta, &t1, &d2};
  if (!want_hessian) {
    Eigen::Matrix<Inner, 3, 1> v[3];
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < 3; ++i) v[b](i) = Inner((*in[b])(i), N, 3 * b + i);
    Inner G, R;
    geometry<Inner>(v[0], v[1], v[2], R1_, R2_, eps_, G, R);
    g = G.value();
    rf = R.value();
    gg9 = G.derivatives();
    gr9 = R.derivatives();
  } else {
    using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, N, 1>>;
    Eigen::Matrix<Outer, 3, 1> v[3];
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < 3; ++i) {
        const int k = 3 * b + i;
        Outer x;
        x.value() = Inner((*in[b])(i), N, k);
        x.derivatives().setConstant(Inner(0.0, VN::Zero()));
        x.derivatives()(k) = Inner(1.0, VN::Zero());
        v[b](i) = x;
      }
    Outer G, R;
    geometry<Outer>(v[0], v[1], v[2], R1_, R2_, eps_, G, R);
    g = G.value().value();
    rf = R.value().value();
    gg9 = G.value().derivatives();
    gr9 = R.value().derivatives();
    for (int k = 0; k < N; ++k) {
      Hg9.row(k) = G.derivatives()(k).derivatives().transpose();
      Hr9.row(k) = R.derivatives()(k).derivatives().transpose();
    }
  }
  // back to z = (c1, t1, p2, d2): y = P z
  Eigen::Matrix<double, N, 12> P = Eigen::Matrix<double, N, 12>::Zero();
  P.block<3, 3>(0, 0).setIdentity();
  P.block<3, 3>(0, 6) = -Eigen::Matrix3d::Identity();
  P.block<3, 3>(3, 3).setIdentity();
  P.block<3, 3>(6, 9).setIdentity();
  const Vec12 gg = P.transpose() * gg9, gr = P.transpose() * gr9;
  Mat12 Hg = Mat12::Zero(), Hr = Mat12::Zero();
  if (want_hessian) {
    Hg = P.transpose() * Hg9 * P;
    Hr = P.transpose() * Hr9 * P;
  }
  const GapPowerSum::Value f = sum_.of_gap(g, kTouch, order);
  out.gap = g;
  out.inv_R_star = 2.0 / (rf * rf);
  out.pi = rf * f.pi;
  out.gradient = f.pi * gr + rf * f.d1 * gg;
  if (want_hessian) {
    const Mat12 cross = gr * gg.transpose();
    out.hessian = f.pi * Hr + f.d1 * (cross + cross.transpose()) +
                  rf * (f.d2 * gg * gg.transpose() + f.d1 * Hg);
  }
  return out;
}

}  // namespace sectio::potential
