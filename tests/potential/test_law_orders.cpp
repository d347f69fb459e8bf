// Order paths of the laws other than the molecular one (issue 16.1): the disk closed forms
// (large separation, small gap with and without a gap regularization, the vdW variant), the
// tabulated law, the quadratic, penalty and Lagrange laws, and the section-beam law. Each has
// its own value path (no derivatives), value + gradient path (no Hessian) and full path; at
// points across each law's range (small gaps, the regularized zone, the core near R21 = 0, near
// and beyond the table's cutoff), Order::value gives the full path's value and Order::gradient
// its value and gradient, bit for bit (the paths share their arithmetic); the full path equals
// the previous code (evaluate_reference: second-order jets on every order) bit for bit; and the
// gradient path agrees with central differences of the value path (an independent check: a
// wrong path fails it even where the paths were changed together).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "potential/disk_closed_form_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/section_beam_law.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {
struct Point {
  Vec3 R, Psi;
};

// R21 = d u for a few directions u and rotations Psi (small, general, beyond pi).
std::vector<Point> points_at(const std::vector<double>& distances) {
  const Vec3 dirs[] = {Vec3(0.0, 1.0, 0.0), Vec3(0.3, 0.8, -0.52).normalized(),
                       Vec3(-0.6, 0.2, 0.77).normalized()};
  const Vec3 rots[] = {Vec3::Zero(), Vec3(0.3, -0.5, 1.1), Vec3(-2.0, 1.5, 1.2)};
  std::vector<Point> out;
  for (double d : distances)
    for (const Vec3& u : dirs)
      for (const Vec3& p : rots) out.push_back({d * u, p});
  return out;
}

// Order::value and Order::gradient against Order::hessian (and the bool form) bit for bit;
// the gradient path against central differences of the value path.
void expect_orders_consistent(const SsipLaw& law, const std::vector<Point>& pts,
                              double fd_tol = 1e-6, double step = 1e-6) {
  for (const Point& p : pts) {
    const std::string at = law.name() + " at R21 = (" + std::to_string(p.R(0)) + ", " +
                           std::to_string(p.R(1)) + ", " + std::to_string(p.R(2)) + ")";
    const LawValue h = law.evaluate(p.R, p.Psi, Order::hessian);
    const LawValue g = law.evaluate(p.R, p.Psi, Order::gradient);
    const LawValue v = law.evaluate(p.R, p.Psi, Order::value);
    ASSERT_TRUE(std::isfinite(h.pi)) << at;
    EXPECT_EQ(v.pi, h.pi) << at;
    EXPECT_EQ(g.pi, h.pi) << at;
    EXPECT_TRUE(g.gradient == h.gradient) << at << "\n" << g.gradient.transpose() << "\n"
                                          << h.gradient.transpose();
    EXPECT_TRUE(g.hessian.isZero(0.0)) << at;  // the gradient path computes no Hessian
    const LawValue bh = law.evaluate(p.R, p.Psi, true), bg = law.evaluate(p.R, p.Psi, false);
    EXPECT_TRUE(bh.hessian == h.hessian && bh.gradient == h.gradient && bh.pi == h.pi) << at;
    EXPECT_TRUE(bg.gradient == g.gradient && bg.pi == g.pi) << at;
    // Central differences of the value path.
    Vec6 fd;
    double scale = 0;
    for (int k = 0; k < 6; ++k) {
      Vec3 Rp = p.R, Rm = p.R, Pp = p.Psi, Pm = p.Psi;
      (k < 3 ? Rp(k) : Pp(k - 3)) += step;
      (k < 3 ? Rm(k) : Pm(k - 3)) -= step;
      fd(k) = (law.evaluate(Rp, Pp, Order::value).pi - law.evaluate(Rm, Pm, Order::value).pi) /
              (2 * step);
      scale = std::max(scale, std::abs(g.gradient(k)));
    }
    EXPECT_LE((fd - g.gradient).cwiseAbs().maxCoeff(), fd_tol * std::max(scale, 1e-300))
        << at << "\n fd " << fd.transpose() << "\n gradient " << g.gradient.transpose();
  }
}

section::CrossSection disk(double r) { return {section::circle(r), {}}; }
}  // namespace

TEST(LawOrders, DiskLargeSeparation) {
  for (int terms : {0, 2}) {
    const auto law = DiskLargeSeparationLaw::from_sections(
        disk(0.5), disk(0.4), MoleculePotential::power(-1.0, 6), terms);
    const auto pts = points_at({0.95, 1.3, 3.0, 12.0});
    expect_orders_consistent(law, pts);
    for (const Point& p : pts) {  // the full path is the previous code, bit for bit
      const LawValue h = law.evaluate(p.R, p.Psi, Order::hessian);
      const LawValue r = law.evaluate_reference(p.R, p.Psi, true);
      EXPECT_TRUE(h.pi == r.pi && h.gradient == r.gradient && h.hessian == r.hessian);
    }
  }
}

TEST(LawOrders, DiskSmallGapWithAndWithoutRegularization) {
  using K = GapRegularization::Kind;
  const double R1 = 0.5, R2 = 0.4, Rs = R1 + R2;
  const auto lj = DiskSmallGapLaw::power_terms(MoleculePotential::lennard_jones(0.2, 0.3));
  // Gaps 1e-3 R .. 0.5 R (all laws), and with a regularization g_reg = 0.02: below g_reg,
  // penetration (g < 0) and the core d < 0.01 (R1 + R2), down to R21 = 0.
  const std::vector<double> outside = {Rs + 1e-3 * R2, Rs + 0.01, Rs + 0.05, Rs + 0.2};
  std::vector<double> inside = outside;
  for (double d : {Rs + 0.005, Rs - 0.05, 0.5 * Rs, 0.02 * Rs, 0.005 * Rs}) inside.push_back(d);
  // (steps of 1e-8: the smallest gap is 4e-4)
  expect_orders_consistent(DiskSmallGapLaw(lj, 1.0, R1, 1.0, R2), points_at(outside), 1e-6, 1e-8);
  expect_orders_consistent(DiskSmallGapVdwLaw(1.0, 1.0, R1, 1.0, R2), points_at(outside), 1e-6,
                           1e-8);
  for (K kind : {K::ConstantForce, K::LinearForce}) {
    const DiskSmallGapLaw law(lj, 1.0, R1, 1.0, R2, {kind, 0.02});
    expect_orders_consistent(law, points_at(inside), 1e-6, 1e-8);
    // R21 = 0 exactly: finite, zero gradient on both paths.
    const LawValue v = law.evaluate(Vec3::Zero(), Vec3::Zero(), Order::value);
    const LawValue g = law.evaluate(Vec3::Zero(), Vec3::Zero(), Order::gradient);
    EXPECT_EQ(v.pi, law.evaluate(Vec3::Zero(), Vec3::Zero(), Order::hessian).pi);
    EXPECT_TRUE(g.gradient.isZero(0.0));
  }
  // Without a regularization an overlap throws on every order.
  const DiskSmallGapLaw plain(lj, 1.0, R1, 1.0, R2);
  for (Order o : {Order::value, Order::gradient, Order::hessian})
    EXPECT_THROW(plain.evaluate(Vec3(0.0, Rs - 0.01, 0.0), Vec3::Zero(), o), std::domain_error);
}

TEST(LawOrders, TabulatedInsideNearAndBeyondTheCutoff) {
  TableOptions o;
  o.order = 6;
  o.n_d = 8;
  o.n_a = o.n_b = o.n_w = 5;
  const TabulatedLaw law =
      TabulatedLaw::build(disk(0.5), disk(0.4), MoleculePotential::power(-1.0, 6), o);
  const double dc = law.cutoff();
  // Below d_min (extrapolated cell), inside, just inside the cutoff.
  const auto pts = points_at({1.0, 1.5, 3.0, 0.999 * dc});
  expect_orders_consistent(law, pts, 1e-5);
  for (const Point& p : pts) {
    const LawValue h = law.evaluate(p.R, p.Psi, Order::hessian);
    const LawValue r = law.evaluate_reference(p.R, p.Psi, true);
    EXPECT_TRUE(h.pi == r.pi && h.gradient == r.gradient && h.hessian == r.hessian);
  }
  for (Order ord : {Order::value, Order::gradient, Order::hessian}) {  // beyond: zero
    const LawValue b = law.evaluate(Vec3(0.0, 1.001 * dc, 0.0), Vec3(0.1, 0.2, 0.3), ord);
    EXPECT_EQ(b.pi, 0.0);
    EXPECT_TRUE(b.gradient.isZero(0.0));
  }
  // coordinates() (the value path's coordinates) are the jets' values.
  const auto y = TabulatedLaw::coordinates(pts[4].R, pts[4].Psi);
  EXPECT_TRUE(std::isfinite(y[0] + y[1] + y[2] + y[3]));
}

TEST(LawOrders, QuadraticPenaltyAndLagrange) {
  Mat3 CR;
  CR << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 1.5;
  const auto pts = points_at({0.0, 0.01, 0.7, 3.0});
  expect_orders_consistent(QuadraticLaw(CR, 0.5 * CR, Vec3(0.1, 0.0, 0.0), Vec3(0.0, 0.1, 0.0)),
                           pts);
  expect_orders_consistent(PenaltyLaw(10.0, 2.0, Vec3(0.0, 0.5, 0.0)), pts);
  const LagrangeLaw lagrange(Vec3(0.3, -0.2, 1.0), Vec3(0.1, 0.4, -0.5), Vec3(0.0, 0.5, 0.0));
  expect_orders_consistent(lagrange, pts);
  EXPECT_TRUE(lagrange.evaluate(pts[5].R, pts[5].Psi, Order::hessian).hessian.isZero(0.0));
}

TEST(LawOrders, SectionBeam) {
  using K = GapRegularization::Kind;
  const auto lj = SectionBeamLaw::power_terms(MoleculePotential::lennard_jones(0.2, 0.3));
  const double R1 = 0.5, R2 = 0.4;
  for (K kind : {K::None, K::LinearForce}) {
    const SectionBeamLaw law(lj, 1.0, R1, 1.0, R2, {kind, kind == K::None ? 0.0 : 0.02});
    const Vec3 p2(0.0, 0.0, 0.0), d2(1.0, 0.1, 0.05);
    const Vec3 t1s[] = {Vec3(1.0, 0.0, 0.0), Vec3(0.6, 0.8, 0.0), Vec3(0.3, 0.2, 0.93)};
    std::vector<double> gaps = {1e-3 * R1, 0.01, 0.05, 0.3};
    if (kind != K::None) gaps.insert(gaps.end(), {0.005, -0.05});
    for (double gap : gaps)
      for (const Vec3& t1 : t1s) {
        Vec3 c1(0.2, 0.0, R1 + R2 + gap);  // above the axis of beam 2 (along x)
        for (int it = 0; it < 4; ++it) c1(2) += gap - law.gap(c1, t1, p2, d2);  // this gap
        const std::string at = "gap " + std::to_string(gap);
        const auto h = law.evaluate(c1, t1, p2, d2, Order::hessian);
        const auto g = law.evaluate(c1, t1, p2, d2, Order::gradient);
        const auto v = law.evaluate(c1, t1, p2, d2, Order::value);
        ASSERT_TRUE(std::isfinite(h.pi)) << at;
        // The value path runs the geometry on a derivative-free AD scalar: the same value
        // arithmetic as the AD paths, bit for bit.
        EXPECT_EQ(v.pi, h.pi) << at;
        EXPECT_EQ(v.gap, h.gap) << at;
        EXPECT_EQ(v.inv_R_star, h.inv_R_star) << at;
        EXPECT_TRUE(v.gradient.isZero(0.0)) << at;
        EXPECT_EQ(g.pi, h.pi) << at;
        EXPECT_TRUE(g.gradient == h.gradient) << at;
        EXPECT_TRUE(g.hessian.isZero(0.0)) << at;
        const auto bh = law.evaluate(c1, t1, p2, d2, true);
        EXPECT_TRUE(bh.hessian == h.hessian && bh.gradient == h.gradient && bh.pi == h.pi) << at;
        // Central differences of the value path in c1 (z components 0..2).
        for (int k = 0; k < 3; ++k) {
          const double step = 1e-7;
          Vec3 cp = c1, cm = c1;
          cp(k) += step;
          cm(k) -= step;
          const double fd = (law.evaluate(cp, t1, p2, d2, Order::value).pi -
                             law.evaluate(cm, t1, p2, d2, Order::value).pi) /
                            (2 * step);
          EXPECT_NEAR(fd, g.gradient(k), 1e-5 * g.gradient.head<3>().norm()) << at << " k " << k;
        }
      }
  }
}
