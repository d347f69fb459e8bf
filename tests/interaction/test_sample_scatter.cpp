// The scatter of section pairs to element dofs (issue 16.3): the block-structured
// scatter_pair and the per-sample-point SampleScatter (as integrate_pairs uses it) against
// the dense reference (B formed as a 6 x 6n matrix, as before), to 1e-13 of the largest
// entry, for 2..5-node elements, fixed frames (nullptr sections), cutoffs that skip pairs,
// self pairs and reference offsets. A wrong block (a transposed spin block, a missing
// off-diagonal term) differs by O(1) of the entries, far above the tolerance.
#include <gtest/gtest.h>

#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "interaction/element_pair.hpp"
#include "interaction/section_pair_assembly.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/quadratic_law.hpp"
#include "so3/so3.hpp"

namespace {

using namespace sectio;
using interaction::ElementView;
using interaction::LocalSystem;
using interaction::PairTerm;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

section::SectionStiffness stiffness() {
  section::SectionStiffness k;
  k.EA = 10, k.GA2 = 4, k.GA3 = 3, k.GIT = 2, k.EI2 = 1.5, k.EI3 = 1.2;
  return k;
}

Vec3 rnd(std::mt19937& g, double s) {
  std::uniform_real_distribution<double> u(-1, 1);
  return s * Vec3(u(g), u(g), u(g));
}

struct Beam {
  std::unique_ptr<beam::SimoReissnerElement> element;
  ElementView view;
};

// A deformed element of `nodes` nodes from `from` to `to`.
Beam make_beam(int nodes, const Vec3& from, const Vec3& to, std::mt19937& g) {
  Beam b;
  auto line = beam::make_line(from, to, Vec3(0, 0, 1));
  const beam::BeamMesh m = beam::mesh_curve(*line, 1, nodes - 1);
  b.element = std::make_unique<beam::SimoReissnerElement>(m.X, m.Lambda, stiffness());
  for (std::size_t k = 0; k < m.X.size(); ++k) {
    b.view.x.push_back(m.X[k] + rnd(g, 0.05));
    b.view.R.push_back(so3::exp<double>(rnd(g, 0.5)) * m.Lambda[k]);
  }
  b.view.element = b.element.get();
  return b;
}

double max_abs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

void expect_equal(const LocalSystem& a, const LocalSystem& b, const std::string& what) {
  ASSERT_EQ(a.residual.size(), b.residual.size()) << what;
  ASSERT_EQ(a.tangent.rows(), b.tangent.rows()) << what;
  const double rs = max_abs(b.residual), ks = max_abs(b.tangent);
  EXPECT_GT(rs, 0.0) << what;
  EXPECT_LE(max_abs(a.residual - b.residual), 1e-13 * rs) << what;
  if (b.tangent.size()) {
    EXPECT_GT(ks, 0.0) << what;
    EXPECT_LE(max_abs(a.tangent - b.tangent), 1e-13 * ks) << what;
  }
  EXPECT_EQ(a.energy, b.energy) << what;  // energies are summed as before
}

TEST(SampleScatter, ScatterPairEqualsDenseReference) {
  std::mt19937 g(5);
  for (int na = 2; na <= 5; ++na)
    for (int nb = 2; nb <= 5; ++nb) {
      const Beam a = make_beam(na, Vec3(0, 0, 0), Vec3(1, 0.1, 0), g);
      const Beam b = make_beam(nb, Vec3(0.5, -0.5, 0.3), Vec3(0.4, 0.6, 0.2), g);
      const auto sa = a.element->section(a.view.x, a.view.R, 0.3);
      const auto sb = b.element->section(b.view.x, b.view.R, -0.7);
      potential::Vec12 rs = potential::Vec12::Random();
      potential::Mat12 K = potential::Mat12::Random();
      for (int fixed = 0; fixed < 3; ++fixed) {  // 0: both, 1: a fixed frame, 2: b fixed
        const auto* pa = fixed == 1 ? nullptr : &sa;
        const auto* pb = fixed == 2 ? nullptr : &sb;
        for (const bool tangent : {true, false}) {
          LocalSystem fast, ref;
          fast.resize(6 * (na + nb), tangent);
          ref.resize(6 * (na + nb), tangent);
          interaction::scatter_pair(pa, 0, pb, 6 * na, rs, &K, 0.37, fast);
          interaction::scatter_pair_reference(pa, 0, pb, 6 * na, rs, &K, 0.37, ref);
          expect_equal(fast, ref,
                       "nodes " + std::to_string(na) + "," + std::to_string(nb) + " fixed " +
                           std::to_string(fixed) + (tangent ? " tangent" : " residual"));
        }
      }
    }
}

// integrate_pairs (per sample point) == integrate_pairs_reference (per pair, dense), with
// the per-sample loads bitwise (they do not go through the scatter).
void check_integration(const potential::SsipLaw& law, bool offset, double cutoff, int na,
                       int nb, bool self) {
  std::mt19937 g(na * 10 + nb);
  const Beam a = make_beam(na, Vec3(0, 0, 0), Vec3(1.2, 0, 0), g);
  const Beam b = make_beam(nb, Vec3(0.6, -0.6, 0.4), Vec3(0.6, 0.6, 0.4), g);
  const Beam& bb = self ? a : b;
  const auto ra = interaction::element_rule(*a.element, 4, 1, 0.0);
  const auto rb = interaction::element_rule(*bb.element, 3, 2, 0.0);
  std::vector<beam::SectionKinematics> ka, kb;
  for (const auto& p : ra) ka.push_back(a.element->section(a.view.x, a.view.R, p.xi));
  for (const auto& p : rb) kb.push_back(bb.element->section(bb.view.x, bb.view.R, p.xi));
  std::vector<PairTerm> terms;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (std::size_t j = 0; j < rb.size(); ++j) {
      PairTerm t{int(i), int(j), ra[i].weight * rb[j].weight};
      if (offset) {
        t.offset = true;
        t.R0 = Vec3(0.1, 0.5, 0.9);
        t.Psi0 = Vec3(0.2, -0.1, 0.3);
      }
      terms.push_back(t);
    }
  for (const bool tangent : {true, false}) {
    LocalSystem fast, ref;
    std::vector<interaction::SampleLoad> la(ka.size()), lb(kb.size()), la0 = la, lb0 = lb;
    const auto i1 = interaction::integrate_pairs(law, a.view, ka, bb.view, kb, terms, cutoff,
                                                 tangent, fast, &la, &lb);
    const auto i0 = interaction::integrate_pairs_reference(law, a.view, ka, bb.view, kb, terms,
                                                           cutoff, tangent, ref, &la0, &lb0);
    const std::string what = law.name() + " nodes " + std::to_string(na) + "," +
                             std::to_string(nb) + (self ? " self" : "") +
                             (tangent ? " tangent" : " residual");
    EXPECT_EQ(i1.evaluated, i0.evaluated) << what;
    EXPECT_EQ(i1.skipped, i0.skipped) << what;
    if (std::isfinite(cutoff)) EXPECT_GT(i1.skipped, 0) << what << ": the cutoff skips none";
    expect_equal(fast, ref, what);
    for (std::size_t i = 0; i < la.size(); ++i) {
      EXPECT_EQ(la[i].energy, la0[i].energy) << what;
      EXPECT_EQ(la[i].force, la0[i].force) << what;
      EXPECT_EQ(la[i].moment, la0[i].moment) << what;
    }
  }
}

TEST(SampleScatter, IntegratePairsEqualsReferencePenaltyWithOffset) {
  const potential::PenaltyLaw law(1e3, 10.0);
  for (int na = 2; na <= 5; ++na)
    for (int nb = 2; nb <= 5; nb += 3) check_integration(law, true, INFINITY, na, nb, false);
}

TEST(SampleScatter, IntegratePairsEqualsReferenceWithCutoffAndSelfPair) {
  const potential::PenaltyLaw law(4.0, 1.0);
  for (int n = 2; n <= 4; ++n) {
    check_integration(law, false, 0.7, n, 3, false);
    check_integration(law, false, INFINITY, n, n, true);
  }
}

TEST(SampleScatter, IntegratePairsEqualsReferenceDiskLaw) {
  const section::CrossSection disk{section::circle(0.1), {}};
  const auto law = potential::DiskLargeSeparationLaw::from_sections(
      disk, disk, potential::MoleculePotential::power(-1.0, 6.0), 2);
  check_integration(law, false, INFINITY, 3, 3, false);
  check_integration(law, false, INFINITY, 2, 5, false);
}

}  // namespace
