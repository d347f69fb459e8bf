// The small-gap disk-disk law for any power m > 3.5 and for Lennard-Jones (Grill, Wall &
// Meier 2020): its prefactor against the published formula, m = 6 against the vdW law, LJ as
// two power terms, and the law against an independent resolved disk-disk integral.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "potential/disk_closed_form_law.hpp"
#include "potential/law_checks.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {
const double kPi = std::numbers::pi;

// The published prefactor coded independently (tgamma, not lgamma): pi = c g^(3.5-m).
double published_prefactor(double k, double m, double rho1, double R1, double rho2, double R2) {
  const double Cm = std::tgamma(m - 3.5) * std::tgamma(0.5 * (m - 1)) /
                    (std::tgamma(m - 2) * std::tgamma(0.5 * m - 1));
  return k * rho1 * rho2 * 2 * kPi / ((m - 2) * (m - 2)) * std::sqrt(2 * R1 * R2 / (R1 + R2)) * Cm;
}

// Independent reference for coplanar disks and Phi = x^-m (k = rho = 1), organised by the
// distance D of a point of disk 1 from the centre of disk 2:
//   pi = int_{d-R1}^{d+R1} P(D) L(D) dD,  L(D) = 2 D acos((D^2 + d^2 - R1^2) / (2 D d))
// (arc of the circle of radius D about centre 2 inside disk 1), and P(D) the integral of
// |p - y|^-m over disk 2 along rays from p: int r^(1-m) dr = (r_in^(2-m) - r_out^(2-m))/(m-2),
// r_in r_out = D^2 - R2^2 (power of the point, no cancellation near the rim).
class CoplanarReference {
 public:
  CoplanarReference(double m, int points) : m_(m) { section::gauss_legendre(points, x_, w_); }

  double operator()(double R1, double R2, double g) const {
    const double d = R1 + R2 + g, D0 = d - R1, D1 = d + R1, Dm = 0.5 * (D0 + D1);
    auto f = [&](double D) {
      const double c = std::clamp((D * D + d * d - R1 * R1) / (2 * D * d), -1.0, 1.0);
      return P(D, R2) * 2 * D * std::acos(c);
    };
    // D = D0 + u^2 and D = D1 - u^2 remove the square-root ends of L; graded toward the gap.
    const double lower = graded(0, std::sqrt(Dm - D0), 0.25 * std::sqrt(g),
                                [&](double u) { return f(D0 + u * u) * 2 * u; });
    const double upper =
        graded(0, std::sqrt(D1 - Dm), 1e300, [&](double u) { return f(D1 - u * u) * 2 * u; });
    return lower + upper;
  }

 private:
  double P(double D, double R2) const {
    const double tmax = std::asin(R2 / D), pw = D * D - R2 * R2, e = 2 - m_;
    auto ray = [&](double t) {
      const double ro =
          D * std::cos(t) + std::sqrt(std::max(0.0, R2 * R2 - std::pow(D * std::sin(t), 2)));
      return (std::pow(pw / ro, e) - std::pow(ro, e)) / (m_ - 2);
    };
    const double half = 0.5 * tmax, width = std::sqrt((D - R2) / D);
    const double near = graded(0, half, 0.25 * width, ray);
    const double rim = graded(0, std::sqrt(tmax - half), 1e300,
                              [&](double u) { return ray(tmax - u * u) * 2 * u; });
    return 2 * (near + rim);
  }
  template <class F>
  double gauss(double a, double b, F&& f) const {
    double s = 0;
    for (std::size_t i = 0; i < x_.size(); ++i) s += w_[i] * f(a + 0.5 * (b - a) * (x_[i] + 1));
    return 0.5 * (b - a) * s;
  }
  // Panels [a, a+h], [a+h, a+2h], [a+2h, a+4h], ... : resolves a peak of width h at a.
  template <class F>
  double graded(double a, double b, double h, F&& f) const {
    double s = 0, lo = a, hi = a + std::min(h, b - a);
    while (lo < b) {
      s += gauss(lo, hi, f);
      lo = hi;
      hi = std::min(b, a + 2 * (hi - a));
    }
    return s;
  }
  double m_;
  std::vector<double> x_, w_;
};
}  // namespace

TEST(DiskSmallGapLaw, PrefactorIsThePublishedFormulaForAnyPower) {
  EXPECT_NEAR(DiskSmallGapLaw::gamma_factor(6), 3 * kPi / 32, 1e-16);
  for (double m : {3.6, 4.0, 4.5, 5.0, 6.0, 7.5, 9.0, 12.0, 20.0}) {
    const double ref = published_prefactor(-1.7, m, 1.3, 0.5, 0.8, 0.3);
    EXPECT_NEAR(DiskSmallGapLaw::prefactor(-1.7, m, 1.3, 0.5, 0.8, 0.3), ref, 1e-13 * std::abs(ref))
        << "m = " << m;
  }
  // lgamma keeps it finite where tgamma overflows.
  EXPECT_TRUE(std::isfinite(DiskSmallGapLaw::prefactor(1, 400, 1, 0.5, 1, 0.5)));
  EXPECT_THROW(DiskSmallGapLaw::prefactor(1, 3.5, 1, 0.5, 1, 0.5), std::invalid_argument);
}

TEST(DiskSmallGapLaw, PowerSixIsTheVanDerWaalsLaw) {
  const DiskSmallGapLaw general({{-1.3, 6.0}}, 1.2, 0.5, 0.9, 0.3);
  const DiskSmallGapVdwLaw vdw(-1.3, 1.2, 0.5, 0.9, 0.3);
  EXPECT_EQ(general.name(), "disk_small_gap");
  EXPECT_EQ(vdw.name(), "disk_small_gap_vdw");
  // The historical closed form, k rho1 rho2 (3 pi^2/256) sqrt(2 R_eff) g^-5/2.
  const double C = -1.3 * 1.2 * 0.9 * 3 * kPi * kPi / 256 * std::sqrt(2 * 0.15 / 0.8);
  for (const Vec3 R : {Vec3(0, 0.82, 0), Vec3(0.3, 0.75, -0.2), Vec3(0.0, 0.0, 1.5)}) {
    const LawValue a = general.evaluate(R, Vec3(0.1, 0.2, 0.3), true);
    const LawValue b = vdw.evaluate(R, Vec3::Zero(), true);
    const double g = R.norm() - 0.8;
    EXPECT_NEAR(b.pi, C * std::pow(g, -2.5), 1e-14 * std::abs(b.pi));
    EXPECT_NEAR(a.pi, b.pi, 1e-15 * std::abs(b.pi));
    EXPECT_LT((a.gradient - b.gradient).norm(), 1e-15 * b.gradient.norm());
    EXPECT_LT((a.hessian - b.hessian).norm(), 1e-15 * b.hessian.norm());
    // Steps scaled by the gap: the law varies on the scale g.
    EXPECT_LT(check_law_gradient(general, R, Vec3::Zero(), 1e-4 * g).relative_error, 1e-7);
    EXPECT_LT(check_law_hessian(general, R, Vec3::Zero(), 1e-4 * g).relative_error, 1e-7);
  }
}

TEST(DiskSmallGapLaw, LennardJonesIsTwoPowerTermsAndOthersAreRefused) {
  const double eps = 0.25, sigma = 0.05;
  const auto terms = DiskSmallGapLaw::power_terms(MoleculePotential::lennard_jones(eps, sigma));
  ASSERT_EQ(terms.size(), 2u);
  const DiskSmallGapLaw lj(terms, 1.0, 0.5, 2.0, 0.4);
  const DiskSmallGapLaw rep({{4 * eps * std::pow(sigma, 12), 12.0}}, 1.0, 0.5, 2.0, 0.4);
  const DiskSmallGapLaw att({{-4 * eps * std::pow(sigma, 6), 6.0}}, 1.0, 0.5, 2.0, 0.4);
  for (double g : {0.005, 0.03, 0.2}) {
    const Vec3 R = (0.9 + g) * Vec3(0.6, 0.8, 0);
    const LawValue v = lj.evaluate(R, Vec3::Zero(), true);
    const LawValue a = rep.evaluate(R, Vec3::Zero(), true), b = att.evaluate(R, Vec3::Zero(), true);
    EXPECT_NEAR(v.pi, a.pi + b.pi, 1e-13 * (std::abs(a.pi) + std::abs(b.pi)));
    EXPECT_LT((v.hessian - a.hessian - b.hessian).norm(),
              1e-13 * (a.hessian.norm() + b.hessian.norm()));
    // (1e-6: the two terms cancel in part, which costs round-off in the differences)
    EXPECT_LT(check_law_gradient(lj, R, Vec3::Zero(), 1e-4 * g).relative_error, 1e-6);
    EXPECT_LT(check_law_hessian(lj, R, Vec3::Zero(), 1e-4 * g).relative_error, 1e-6);
  }
  // Repulsive at contact, attractive further out: the law changes sign between.
  EXPECT_GT(lj.of_gap(0.005).pi, 0);
  EXPECT_LT(lj.of_gap(0.2).pi, 0);
  // A sum of a power and an LJ term keeps all three powers.
  PotentialTerm p;
  p.k = -0.5;
  p.m = 4.5;
  PotentialTerm l;
  l.kind = PotentialTerm::Kind::LennardJones;
  l.epsilon = eps;
  l.sigma = sigma;
  EXPECT_EQ(DiskSmallGapLaw::power_terms(MoleculePotential({p, l})).size(), 3u);
  for (const MoleculePotential& bad :
       {MoleculePotential::coulomb(1.0), MoleculePotential::power(1.0, 3.5),
        MoleculePotential::debye(1.0, 0.3), MoleculePotential::soft_exponential(1.0, 0.1)})
    EXPECT_THROW(DiskSmallGapLaw::power_terms(bad), std::invalid_argument) << bad.describe();
}

TEST(DiskSmallGapLaw, ApproachesTheResolvedDiskIntegralAsTheGapCloses) {
  // Relative error of the leading-order law against the resolved integral at g/R = 0.04,
  // 0.01, 0.0025 (R1 = R2 = 0.5): it falls like g (first order) for every power. Measured
  // at g/R = 0.0025: m = 4.5 +1.4 %, 6 +0.20 % (and +3.2 %, +0.8 % at 0.04, 0.01, as the
  // molecular test's reference finds), 9 +0.11 %, 12 +0.09 %.
  for (double m : {4.5, 6.0, 9.0, 12.0}) {
    const CoplanarReference ref(m, 20), fine(m, 28);
    const DiskSmallGapLaw law({{1.0, m}}, 1.0, 0.5, 1.0, 0.5);
    double prev = 1e300;
    for (double g : {0.02, 0.005, 0.00125}) {
      const double r = ref(0.5, 0.5, g);
      EXPECT_NEAR(r, fine(0.5, 0.5, g), 1e-6 * r);  // the reference is converged
      const double ratio = law.of_gap(g).pi / r;
      std::printf("m = %4.1f  g/R = %.4f  small-gap law / resolved integral = %.5f\n", m, g / 0.5,
                  ratio);
      const double err = std::abs(ratio - 1);
      EXPECT_GT(ratio, 1.0);       // the leading order overestimates |pi|
      EXPECT_GT(prev / err, 3.0);  // first order in g: a factor ~4 per quartered gap
      prev = err;
    }
    EXPECT_LT(prev, m < 6 ? 0.02 : 0.003);
  }
}
