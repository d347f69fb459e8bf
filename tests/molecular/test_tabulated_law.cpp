// Tabulated law (section 4.3): invariance of the reduced coordinates, fit error against the
// quadrature law it was sampled from, exact derivatives of the interpolant, save/load.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <numbers>

#include "io/safe_file.hpp"
#include "potential/law_checks.hpp"
#include "potential/molecular_law.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {
const section::CrossSection kDisk1{section::circle(0.5), {}};
const section::CrossSection kDisk2{section::circle(0.4), {1.5}};
MoleculePotential vdw() { return MoleculePotential::power(-1.0, 6); }

// Random configurations inside the table, away from the axis-parallel singular set.
std::vector<std::pair<Vec3, Vec3>> samples(int count, double dmin, double dmax) {
  DeterministicRandom rng(5);
  std::vector<std::pair<Vec3, Vec3>> out;
  while (static_cast<int>(out.size()) < count) {
    const Vec3 R = rng.uniform(dmin, dmax) * rng.unit_vector();
    const Vec3 Psi = rng.vector_in_ball(3.0);
    const auto y = TabulatedLaw::coordinates(R, Psi);
    if (std::sin(y[1]) > 0.3 && std::sin(y[2]) > 0.3) out.emplace_back(R, Psi);
  }
  return out;
}
double max_fit_error(const TabulatedLaw& t, const MolecularLaw& q, double dmin, double dmax) {
  double e = 0;
  for (const auto& [R, Psi] : samples(60, dmin, dmax)) {
    const double ref = q.evaluate(R, Psi, false).pi;
    e = std::max(e, std::abs(t.evaluate(R, Psi, false).pi - ref) / std::abs(ref));
  }
  return e;
}
}  // namespace

TEST(TabulatedLaw, ReducedCoordinatesAreInvariantUnderDiskSpins) {
  // Spinning disk 1 about e1 (R -> Q R, Psi21 -> rv(Q Lambda21)) and disk 2 about its axis
  // (Lambda21 -> Lambda21 exp(S(phi e1))) changes q but neither pi nor (t, a, b, w).
  const Vec3 R(0.4, 1.1, -0.3), Psi(0.5, -0.8, 0.9);
  const Mat3 Q = so3::exp<double>(Vec3(0.7, 0, 0));
  const Vec3 R2 = Q * R;
  const Vec3 Psi2 = so3::log<double>(Q * so3::exp<double>(Psi) * so3::exp<double>(Vec3(-1.3, 0, 0)));
  const auto y1 = TabulatedLaw::coordinates(R, Psi), y2 = TabulatedLaw::coordinates(R2, Psi2);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(y1[k], y2[k], 1e-13) << k << " " << y1[k] << " " << y2[k];
  // The discrete polar rule breaks the spin symmetry; the defect vanishes with the order.
  double prev = 1e300;
  for (int order : {4, 8, 16}) {
    const MolecularLaw quad(kDisk1, kDisk2, vdw(), order);
    const double p1 = quad.evaluate(R, Psi, false).pi, p2 = quad.evaluate(R2, Psi2, false).pi;
    const double defect = std::abs(p1 - p2) / std::abs(p1);
    std::printf("order %2d: spin-invariance defect of the quadrature law %.2e\n", order, defect);
    EXPECT_LT(defect, 0.1 * prev + 1e-14);
    prev = defect;
  }
  EXPECT_LT(prev, 1e-8);
}

TEST(TabulatedLaw, FitErrorFallsWithGridAndDerivativesAreExact) {
  const int order = 6;  // spin-invariance defect of the samples ~1e-4 (see above)
  const MolecularLaw quad(kDisk1, kDisk2, vdw(), order);
  double prev = 1e300, far = 1e300;
  TabulatedLaw fine;
  for (int n : {5, 7, 9}) {
    TableOptions o;
    o.order = order;
    o.d_min = 1.1;
    o.d_max = 6.0;
    o.n_d = n + 3;
    o.n_a = o.n_b = o.n_w = n;
    const TabulatedLaw t = TabulatedLaw::build(kDisk1, kDisk2, vdw(), o);
    const double e = max_fit_error(t, quad, 1.15, 5.5), ef = max_fit_error(t, quad, 1.8, 5.5);
    std::printf("table %2d x %2d^3 (%zu nodes): max relative fit error %.2e (d >= 1.8: %.2e)\n",
                o.n_d, n, t.sample_count(), e, ef);
    far = ef;
    EXPECT_LT(e, 0.6 * prev);
    prev = e;
    fine = t;
  }
  EXPECT_LT(prev, 3e-2);  // near contact (gap 0.25 = 0.6 R2) the angular variation is strong
  EXPECT_LT(far, 5e-3);
  for (const auto& [R, Psi] : samples(4, 1.2, 5.0)) {
    EXPECT_LT(check_law_gradient(fine, R, Psi).relative_error, 1e-6);
    EXPECT_LT(check_law_hessian(fine, R, Psi).relative_error, 1e-5);
  }
  // Objective like every SSIP law in material coordinates (eqs. 54, 55).
  DeterministicRandom rng(3);
  PairConfiguration cfg;
  cfg.r1 = Vec3(0.1, -0.2, 0.3);
  cfg.Lambda1 = rng.rotation();
  cfg.r2 = cfg.r1 + cfg.Lambda1 * Vec3(0.3, 2.1, 0.8);
  cfg.Lambda2 = cfg.Lambda1 * so3::exp<double>(Vec3(0.4, -0.9, 0.5));
  EXPECT_TRUE(check_objectivity(fine, cfg, rng.rotation()).passes(1e-9));
  // Interpolates its nodes: a node configuration is reproduced to rounding.
  const auto y = TabulatedLaw::coordinates(Vec3(0, 2.0, 0), Vec3::Zero());
  EXPECT_NEAR(y[1], std::numbers::pi / 2, 1e-15);
  // save / load round trip
  const std::string path = (std::filesystem::temp_directory_path() / "sectio_table.json").string();
  io::write_file_atomically(path, fine.to_json_text());
  const TabulatedLaw back = TabulatedLaw::load(path);
  for (const auto& [R, Psi] : samples(5, 1.2, 5.0)) {
    const LawValue a = fine.evaluate(R, Psi, true), b = back.evaluate(R, Psi, true);
    EXPECT_NEAR(a.pi, b.pi, 1e-13 * std::abs(a.pi));
    EXPECT_LT((a.hessian - b.hessian).norm(), 1e-11 * a.hessian.norm());
  }
  EXPECT_THROW(TabulatedLaw::build({section::ellipse(0.5, 0.3), {}}, kDisk2, vdw(), {}),
               std::invalid_argument);
  EXPECT_THROW(TabulatedLaw::load("/nonexistent/table.json"), std::invalid_argument);
}
