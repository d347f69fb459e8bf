// Element-pair integration of SSIPs (paper eqs. 23, 50, 51): the residual is the derivative
// of the interaction energy and the tangent the derivative of the residual under the left
// multiplicative update, both against central differences, for every law kind, in random
// deformed states of 2- and 3-node elements; the energy is invariant and the residual
// rotates with a superposed rigid rotation (objectivity, eq. 54-55); the spin shape
// functions reproduce a rigid rotation.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "interaction/element_pair.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

namespace {

using namespace sectio;
using interaction::ElementView;
using interaction::LocalSystem;
using interaction::PairTerm;
using Eigen::MatrixXd;
using Eigen::VectorXd;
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

struct PairCase {
  std::vector<beam::SimoReissnerElement> elements;
  std::vector<ElementView> views;
};

// Element a along x at the origin, element b crossing above it at height h (a curved arc
// for b, to exercise reference curvature), both deformed at random.
PairCase make_setup(int nodes, double h, std::mt19937& g, double rot) {
  PairCase s;
  auto la = beam::make_line(Vec3(0, 0, 0), Vec3(1.2, 0, 0), Vec3(0, 0, 1));
  auto lb = beam::make_arc(Vec3(0.6, 0.2, h - 1.5), 1.5, Vec3(1, 0, 0), Vec3(0, 0, 1), 0.8);
  for (auto* c : {la.get(), lb.get()}) {
    beam::BeamMesh m = beam::mesh_curve(*c, 1, nodes - 1);
    s.elements.emplace_back(m.X, m.Lambda, stiffness());
    ElementView v;
    for (std::size_t k = 0; k < m.X.size(); ++k) {
      v.x.push_back(m.X[k] + rnd(g, 0.05));
      v.R.push_back(so3::exp<double>(rnd(g, rot)) * m.Lambda[k]);
    }
    s.views.push_back(v);
  }
  s.views[0].element = &s.elements[0];
  s.views[1].element = &s.elements[1];
  return s;
}

struct Rule {
  std::vector<interaction::SamplePoint> pa, pb;
  std::vector<PairTerm> terms;
};

Rule make_rule(const PairCase& s, int points, bool offset) {
  Rule r;
  r.pa = interaction::element_rule(s.elements[0], points, 1, 0.0);
  r.pb = interaction::element_rule(s.elements[1], points, 2, 0.0);
  for (std::size_t i = 0; i < r.pa.size(); ++i)
    for (std::size_t j = 0; j < r.pb.size(); ++j) {
      PairTerm t{int(i), int(j), r.pa[i].weight * r.pb[j].weight};
      if (offset) {
        t.offset = true;
        t.R0 = Vec3(0.1, 0.5, 0.9);
        t.Psi0 = Vec3(0.2, -0.1, 0.3);
      }
      r.terms.push_back(t);
    }
  return r;
}

LocalSystem evaluate(const potential::SsipLaw& law, const PairCase& s, const Rule& r, bool tangent) {
  std::vector<beam::SectionKinematics> ka, kb;
  for (const auto& p : r.pa) ka.push_back(s.elements[0].section(s.views[0].x, s.views[0].R, p.xi));
  for (const auto& p : r.pb) kb.push_back(s.elements[1].section(s.views[1].x, s.views[1].R, p.xi));
  LocalSystem out;
  interaction::integrate_pairs(law, s.views[0], ka, s.views[1], kb, r.terms, INFINITY, tangent,
                               out);
  return out;
}

// Perturbs dof d of the pair (a's 6n dofs, then b's) by h.
PairCase perturbed(const PairCase& s, int d, double h) {
  PairCase p = s;
  p.views[0].element = &p.elements[0];
  p.views[1].element = &p.elements[1];
  const int na6 = 6 * s.elements[0].num_nodes();
  ElementView& v = d < na6 ? p.views[0] : p.views[1];
  const int l = d < na6 ? d : d - na6;
  const int node = l / 6, c = l % 6;
  if (c < 3) {
    v.x[node](c) += h;
  } else {
    Vec3 w = Vec3::Zero();
    w(c - 3) = h;
    v.R[node] = so3::exp<double>(w) * v.R[node];
  }
  return p;
}

void check_law(const potential::SsipLaw& law, double h_gap, bool offset, double tol) {
  std::mt19937 g(7);
  for (int nodes : {2, 3}) {
    for (int trial = 0; trial < 2; ++trial) {
      const PairCase s = make_setup(nodes, h_gap, g, 0.4);
      const Rule r = make_rule(s, 3, offset);
      const LocalSystem e = evaluate(law, s, r, true);
      const int n = int(e.residual.size());
      const double h = 1e-5;
      VectorXd fd_r(n);
      MatrixXd fd_k(n, n);
      for (int d = 0; d < n; ++d) {
        const LocalSystem ep = evaluate(law, perturbed(s, d, h), r, false);
        const LocalSystem em = evaluate(law, perturbed(s, d, -h), r, false);
        fd_r(d) = (ep.energy - em.energy) / (2 * h);
        fd_k.col(d) = (ep.residual - em.residual) / (2 * h);
      }
      const double rs = std::max(1e-12, e.residual.cwiseAbs().maxCoeff());
      const double ks = std::max(1e-12, e.tangent.cwiseAbs().maxCoeff());
      EXPECT_LE((fd_r - e.residual).cwiseAbs().maxCoeff(), tol * rs)
          << law.name() << " nodes " << nodes << " trial " << trial;
      EXPECT_LE((fd_k - e.tangent).cwiseAbs().maxCoeff(), tol * ks)
          << law.name() << " nodes " << nodes << " trial " << trial;
      EXPECT_GT(rs, 0.0);

      // Objectivity: superposed rigid rotation Q and translation.
      const Mat3 Q = so3::exp<double>(Vec3(0.7, -1.9, 0.4));
      PairCase sq = s;
      sq.views[0].element = &sq.elements[0];
      sq.views[1].element = &sq.elements[1];
      for (auto& v : sq.views)
        for (std::size_t k = 0; k < v.x.size(); ++k) {
          v.x[k] = Q * v.x[k] + Vec3(3, -1, 2);
          v.R[k] = Q * v.R[k];
        }
      const LocalSystem eq = evaluate(law, sq, r, false);
      EXPECT_NEAR(eq.energy, e.energy, 1e-10 * std::max(1.0, std::abs(e.energy)));
      for (int k = 0; k < n / 3; ++k) {
        const Vec3 rq = eq.residual.segment<3>(3 * k);
        const Vec3 r0 = Q * e.residual.segment<3>(3 * k);
        EXPECT_LE((rq - r0).norm(), 1e-9 * rs) << law.name() << " block " << k;
      }
    }
  }
}

TEST(ElementPair, MolecularVdwWithStericTangentAndObjectivity) {
  section::CrossSection c1{section::circle(0.15), {}}, c2{section::ellipse(0.2, 0.1), {}};
  potential::MoleculePotential phi({{potential::PotentialTerm::Kind::Power, -1.0, 6.0},
                                    {potential::PotentialTerm::Kind::Power, 1e-4, 12.0}},
                                   0.05);
  const potential::MolecularLaw law(c1, c2, phi, 2);
  check_law(law, 0.6, false, 2e-6);
}

TEST(ElementPair, DiskLargeSeparationTangentAndObjectivity) {
  section::CrossSection c{section::circle(0.1), {}};
  const auto law = potential::DiskLargeSeparationLaw::from_sections(
      c, c, potential::MoleculePotential::power(-1.0, 6.0), 2);
  check_law(law, 0.8, false, 2e-6);
}

TEST(ElementPair, DiskSmallGapTangentAndObjectivity) {
  const potential::DiskSmallGapVdwLaw law(-1.0, 1.0, 0.1, 1.0, 0.1);
  check_law(law, 0.8, false, 2e-6);
}

TEST(ElementPair, TabulatedTangentAndObjectivity) {
  section::CrossSection c{section::circle(0.1), {}};
  potential::TableOptions o;
  o.d_min = 0.3;
  o.d_max = 5.0;
  o.n_d = 10;
  o.n_a = o.n_b = o.n_w = 5;
  o.order = 4;
  const auto law =
      potential::TabulatedLaw::build(c, c, potential::MoleculePotential::power(-1.0, 6.0), o);
  check_law(law, 0.8, false, 2e-6);
}

TEST(ElementPair, QuadraticWithOffsetTangentAndObjectivity) {
  Mat3 CR, CP;
  CR << 3, 0.5, 0, 0.5, 2, 0.1, 0, 0.1, 1;
  CP << 1, 0.2, 0.1, 0.2, 2, 0, 0.1, 0, 1.5;
  const potential::QuadraticLaw law(CR, CP);
  check_law(law, 0.5, true, 2e-6);
}

TEST(ElementPair, PenaltyTangentAndObjectivity) {
  const potential::PenaltyLaw law(5.0, 2.0, Vec3(0.1, 0.2, 0.3), Vec3(0.1, -0.2, 0.05));
  check_law(law, 0.5, false, 2e-6);
}

// The spin shape functions reproduce a rigid rotation: all nodal spins equal w gives the
// section spin w, at any xi, for any state; and the positions' shape functions sum to 1.
TEST(ElementPair, SpinShapeFunctionsReproduceRigidRotation) {
  std::mt19937 g(3);
  for (int nodes : {2, 3, 4, 5}) {
    const PairCase s = make_setup(nodes, 0.5, g, 1.2);
    for (double xi : {-1.0, -0.3, 0.0, 0.77, 1.0}) {
      const beam::SectionKinematics k = s.elements[0].section(s.views[0].x, s.views[0].R, xi);
      const Vec3 w(0.3, -0.7, 0.2);
      Vec3 sum = Vec3::Zero();
      double nsum = 0;
      for (int j = 0; j < nodes; ++j) {
        sum += k.spin.middleCols<3>(3 * j) * w;
        nsum += k.N[j];
      }
      EXPECT_LE((sum - w).norm(), 1e-12) << nodes << " " << xi;
      EXPECT_NEAR(nsum, 1.0, 1e-14);
      // Against central differences of the interpolated triad.
      const double h = 1e-6;
      for (int j = 0; j < nodes; ++j)
        for (int c = 0; c < 3; ++c) {
          Vec3 e = Vec3::Zero();
          e(c) = h;
          auto Rp = s.views[0].R, Rm = s.views[0].R;
          Rp[j] = so3::exp<double>(e) * Rp[j];
          Rm[j] = so3::exp<double>(Vec3(-e)) * Rm[j];
          Vec3 xp, xm;
          Mat3 Lp, Lm;
          s.elements[0].interpolate(s.views[0].x, Rp, xi, xp, Lp);
          s.elements[0].interpolate(s.views[0].x, Rm, xi, xm, Lm);
          const Vec3 fd = so3::log<double>(Mat3(Lp * Lm.transpose())) / (2 * h);
          EXPECT_LE((fd - k.spin.col(3 * j + c)).norm(), 1e-8) << nodes << " " << xi;
        }
    }
  }
}

// A pair of an element with itself (self interaction beyond an exclusion): the two blocks
// refer to the same nodes; summed, the residual is still the energy's derivative.
TEST(ElementPair, SelfPairResidualIsEnergyDerivative) {
  std::mt19937 g(11);
  const PairCase s = make_setup(3, 0.5, g, 0.3);
  const potential::PenaltyLaw law(4.0, 1.0);
  const auto rule = interaction::element_rule(s.elements[0], 4, 2, 0.0);
  std::vector<PairTerm> terms;
  for (std::size_t i = 0; i < rule.size(); ++i)
    for (std::size_t j = i + 1; j < rule.size(); ++j)
      terms.push_back({int(i), int(j), rule[i].weight * rule[j].weight});
  auto eval = [&](const ElementView& v, bool tangent) {
    std::vector<beam::SectionKinematics> k;
    for (const auto& p : rule) k.push_back(s.elements[0].section(v.x, v.R, p.xi));
    LocalSystem out;
    interaction::integrate_pairs(law, v, k, v, k, terms, INFINITY, tangent, out);
    const int n6 = 18;
    LocalSystem sum;
    sum.resize(n6, tangent);
    sum.energy = out.energy;
    sum.residual = out.residual.head(n6) + out.residual.tail(n6);
    if (tangent)
      sum.tangent = out.tangent.topLeftCorner(n6, n6) + out.tangent.topRightCorner(n6, n6) +
                    out.tangent.bottomLeftCorner(n6, n6) + out.tangent.bottomRightCorner(n6, n6);
    return sum;
  };
  const ElementView& v = s.views[0];
  const LocalSystem e = eval(v, true);
  const double h = 1e-5;
  for (int d = 0; d < 18; ++d) {
    ElementView p = v, m = v;
    const int node = d / 6, c = d % 6;
    if (c < 3) {
      p.x[node](c) += h;
      m.x[node](c) -= h;
    } else {
      Vec3 w = Vec3::Zero();
      w(c - 3) = h;
      p.R[node] = so3::exp<double>(w) * p.R[node];
      m.R[node] = so3::exp<double>(Vec3(-w)) * m.R[node];
    }
    const LocalSystem ep = eval(p, false), em = eval(m, false);
    EXPECT_NEAR((ep.energy - em.energy) / (2 * h), e.residual(d),
                1e-6 * e.residual.cwiseAbs().maxCoeff());
    EXPECT_LE(((ep.residual - em.residual) / (2 * h) - e.tangent.col(d)).cwiseAbs().maxCoeff(),
              1e-6 * e.tangent.cwiseAbs().maxCoeff());
  }
}

}  // namespace
