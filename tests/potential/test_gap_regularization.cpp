// Regularization of the small-gap disk law near contact (disk_closed_form_law.hpp): the
// Taylor continuation below g_reg (constant or linear force), its continuity at g_reg (C1 /
// C2), exact gradient and Hessian on both sides of g_reg and across it, the core near
// R21 = 0, and the pair tangent and objectivity in penetration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "potential/disk_closed_form_law.hpp"
#include "potential/law_checks.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {
using RK = GapRegularization::Kind;
const double kR1 = 0.5, kR2 = 0.3, kRho1 = 1.2, kRho2 = 0.8, kGreg = 0.02;

struct Case {
  const char* name;
  std::vector<DiskSmallGapLaw::Term> terms;
};
std::vector<Case> cases() {
  return {
      {"vdw", {{-1.0, 6.0}}},
      {"lennard_jones", DiskSmallGapLaw::power_terms(MoleculePotential::lennard_jones(0.25, 0.05))},
      {"power 4.5 + 9", {{-0.3, 4.5}, {2e-7, 9.0}}}};
}
DiskSmallGapLaw make(const Case& c, RK kind) {
  return DiskSmallGapLaw(c.terms, kRho1, kR1, kRho2, kR2, {kind, kGreg});
}
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
}  // namespace

TEST(GapRegularization, ContinuesTheLawByItsTaylorPolynomialBelowGreg) {
  for (const Case& c : cases()) {
    const DiskSmallGapLaw plain(c.terms, kRho1, kR1, kRho2, kR2);
    const auto p = plain.of_gap(kGreg);  // pi, pi', pi'' at g_reg
    for (RK kind : {RK::ConstantForce, RK::LinearForce}) {
      const DiskSmallGapLaw law = make(c, kind);
      // Unchanged at and above g_reg (bit for bit).
      for (double g : {kGreg, 1.5 * kGreg, 0.3}) {
        EXPECT_EQ(law.of_gap(g).pi, plain.of_gap(g).pi);
        EXPECT_EQ(law.of_gap(g).d1, plain.of_gap(g).d1);
      }
      // Below: pi(g_reg) + pi'(g_reg) dg [+ pi''(g_reg) dg^2 / 2], for any g, also g <= 0.
      for (double g : {0.9 * kGreg, 0.5 * kGreg, 0.0, -0.2, -0.7}) {
        const double dg = g - kGreg;
        const bool lin = kind == RK::LinearForce;
        const double pi = p.pi + p.d1 * dg + (lin ? 0.5 * p.d2 * dg * dg : 0.0);
        const auto v = law.of_gap(g);
        EXPECT_LT(rel(v.pi, pi), 1e-13) << c.name << " g = " << g;
        EXPECT_LT(rel(v.d1, p.d1 + (lin ? p.d2 * dg : 0.0)), 1e-13) << c.name;
        EXPECT_EQ(v.d2, lin ? p.d2 : 0.0);
      }
    }
  }
}

TEST(GapRegularization, IsC1WithConstantForceAndC2WithLinearForceAtGreg) {
  for (const Case& c : cases()) {
    const DiskSmallGapLaw plain(c.terms, kRho1, kR1, kRho2, kR2);
    // The plain law's own g-derivatives by central differences.
    const double h = 1e-5 * kGreg;
    const auto p = plain.of_gap(kGreg), pp = plain.of_gap(kGreg + h), pm = plain.of_gap(kGreg - h);
    EXPECT_LT(rel((pp.pi - pm.pi) / (2 * h), p.d1), 1e-8) << c.name;
    EXPECT_LT(rel((pp.d1 - pm.d1) / (2 * h), p.d2), 1e-8) << c.name;
    for (RK kind : {RK::ConstantForce, RK::LinearForce}) {
      const DiskSmallGapLaw law = make(c, kind);
      const auto below = law.of_gap(std::nextafter(kGreg, 0.0)), at = law.of_gap(kGreg);
      EXPECT_LT(rel(below.pi, at.pi), 1e-14) << c.name;  // C0
      EXPECT_LT(rel(below.d1, at.d1), 1e-13) << c.name;  // C1: the force is continuous
      if (kind == RK::LinearForce) {
        EXPECT_LT(rel(below.d2, at.d2), 1e-13) << c.name;  // C2: and so is the stiffness
      } else {
        EXPECT_EQ(below.d2, 0.0);  // the documented stiffness jump of the constant force
      }
      // Across g_reg the central difference of the force sees the mean stiffness of the
      // two sides: pi'' for the linear force, pi''/2 for the constant force.
      const double fd = (law.of_gap(kGreg + h).d1 - law.of_gap(kGreg - h).d1) / (2 * h);
      const double expect = kind == RK::LinearForce ? p.d2 : 0.5 * p.d2;
      EXPECT_LT(rel(fd, expect), 1e-4) << c.name;
    }
  }
}

TEST(GapRegularization, ExactGradientAndHessianOnBothSidesOfGregAndAcrossIt) {
  DeterministicRandom rng(4);
  for (const Case& c : cases()) {
    for (RK kind : {RK::ConstantForce, RK::LinearForce}) {
      const DiskSmallGapLaw law = make(c, kind);
      const double Rs = law.radius_sum(), dc = law.core_distance();
      // gaps above, just above, just below, far below g_reg, contact, penetration, and
      // distances just outside and inside the core
      for (double d : {Rs + 3 * kGreg, Rs + 1.2 * kGreg, Rs + 0.8 * kGreg, Rs + 0.2 * kGreg, Rs,
                       0.5 * Rs, 2 * dc, 0.5 * dc}) {
        const Vec3 R = d * rng.unit_vector(), Psi = rng.vector_in_ball(0.5);
        const double h = 3e-5 * std::min(std::max(d - Rs, kGreg), d);
        EXPECT_LT(check_law_gradient(law, R, Psi, h).relative_error, 1e-7) << c.name << " d=" << d;
        EXPECT_LT(check_law_hessian(law, R, Psi, h).relative_error, 1e-7) << c.name << " d=" << d;
        EXPECT_LT(law_hessian_asymmetry(law, R, Psi), 1e-14);
      }
      // Straddling g_reg: the differences converge where the law is smooth enough
      // (linear force: the third g-derivative jumps, constant force: the second) and the
      // Hessian at g_reg is the one of the law above g_reg.
      const Vec3 n = rng.unit_vector(), R = (Rs + kGreg * (1 + 1e-12)) * n;  // just above
      const Vec3 below = (Rs + kGreg * (1 - 1e-12)) * n;                     // just below g_reg
      const Mat6 H_above = law.evaluate(R, Vec3::Zero(), true).hessian;
      const Mat6 H_below = law.evaluate(below, Vec3::Zero(), true).hessian;
      for (double h : {1e-4 * kGreg, 1e-5 * kGreg}) {
        const double eg = check_law_gradient(law, R, Vec3::Zero(), h).relative_error;
        const Mat6 fd = fd_law_hessian(law, R, Vec3::Zero(), h);
        if (kind == RK::LinearForce) {
          EXPECT_LT(eg, 1e-6) << c.name;
          EXPECT_LT((fd - H_above).cwiseAbs().maxCoeff(), 20 * h / kGreg * H_above.norm())
              << c.name;
        } else {
          // C1 only: the force difference is first order in h, and the difference Hessian
          // is the mean of the two one-sided Hessians (the stiffness jump is split).
          EXPECT_LT(eg, 20 * h / kGreg) << c.name;
          const Mat6 mean = 0.5 * (H_above + H_below);
          EXPECT_LT((fd - mean).cwiseAbs().maxCoeff(), 20 * h / kGreg * H_above.norm()) << c.name;
          EXPECT_GT((H_above - H_below).norm(), 0.1 * H_above.norm());
        }
      }
    }
  }
}

TEST(GapRegularization, FiniteAndSmoothThroughFullOverlapAndAtZeroDistance) {
  for (const Case& c : cases()) {
    for (RK kind : {RK::ConstantForce, RK::LinearForce}) {
      const DiskSmallGapLaw law = make(c, kind);
      const double dc = law.core_distance();
      EXPECT_NEAR(dc, 0.01 * (kR1 + kR2), 1e-16);
      // The core polynomial in d^2 meets the extrapolated law with value, slope and curvature.
      const auto in = law.of_distance(std::nextafter(dc, 0.0)), out = law.of_distance(dc);
      EXPECT_LT(rel(in.pi, out.pi), 1e-13) << c.name;
      EXPECT_LT(rel(in.d1, out.d1), 1e-12) << c.name;
      EXPECT_LT(std::abs(in.d2 - out.d2), 1e-10 * (std::abs(out.d2) + std::abs(out.d1) / dc))
          << c.name;
      // At R21 = 0: finite value, zero force, isotropic finite Hessian, matching differences.
      const LawValue z = law.evaluate(Vec3::Zero(), Vec3::Zero(), true);
      EXPECT_TRUE(std::isfinite(z.pi));
      EXPECT_EQ(z.gradient.norm(), 0.0);
      EXPECT_TRUE(z.hessian.allFinite());
      EXPECT_LT((z.hessian.topLeftCorner<3, 3>() - z.hessian(0, 0) * Mat3::Identity()).norm(),
                1e-14 * std::abs(z.hessian(0, 0)));
      const Mat6 fd = fd_law_hessian(law, Vec3::Zero(), Vec3::Zero(), 1e-4 * dc);
      EXPECT_LT((fd - z.hessian).norm(), 1e-7 * z.hessian.norm()) << c.name;
      // Everything finite on a sweep of d from 1e-12 to twice the radius sum.
      for (double d = 1e-12; d < 2 * (kR1 + kR2); d *= 1.7) {
        const LawValue v = law.evaluate(Vec3(0.6, 0, 0.8) * d, Vec3::Zero(), true);
        EXPECT_TRUE(std::isfinite(v.pi) && v.gradient.allFinite() && v.hessian.allFinite())
            << c.name << " d = " << d;
      }
    }
  }
}

TEST(GapRegularization, WithoutItOverlapIsAnErrorAndBadParametersAreRefused) {
  const DiskSmallGapLaw plain({{-1.0, 6.0}}, kRho1, kR1, kRho2, kR2);
  for (double d : {kR1 + kR2, 0.5, 0.0}) {
    try {
      plain.evaluate(Vec3(0, d, 0), Vec3::Zero(), false);
      ADD_FAILURE() << "no error at d = " << d;
    } catch (const std::domain_error& e) {
      EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(plain.core_distance(), 0.0);
  for (double g : {0.0, -0.01, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(DiskSmallGapLaw({{-1.0, 6.0}}, 1, 0.5, 1, 0.5, {RK::LinearForce, g}),
                 std::invalid_argument);
  EXPECT_THROW(DiskSmallGapLaw({{-1.0, 3.0}}, 1, 0.5, 1, 0.5), std::invalid_argument);
}

TEST(GapRegularization, PairTangentAndObjectivityInPenetration) {
  DeterministicRandom rng(17);
  for (const Case& c : cases()) {
    for (RK kind : {RK::ConstantForce, RK::LinearForce}) {
      const DiskSmallGapLaw law = make(c, kind);
      for (double d : {0.85, 0.79, 0.6, 0.004}) {  // above g_reg, in it, penetration, core
        PairConfiguration cfg = random_pair_configuration(rng, 1.0, 2.0);
        cfg.r2 = cfg.r1 + d * (cfg.r2 - cfg.r1).normalized();
        EXPECT_LT(check_pair_tangent(law, cfg, 1e-4 * std::min(d, kGreg)).relative_error, 1e-6)
            << c.name << " d = " << d;
        EXPECT_TRUE(check_objectivity(law, cfg, rng.rotation()).passes(1e-10)) << c.name;
      }
    }
  }
}
