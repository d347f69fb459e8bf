// Example 6 of issue 4, the short-range limit (paper section 5.2, eqs. 58-61): a cantilever
// whose elastic energy comes only from a short-range quadratic SSIP between its own sections
// (elements without elastic energy; SSIP over section pairs with 0 < s2 - s1 <= Delta, with
// the reference relative coordinates as offset, stiffness matched to EA, GA, GIT, EI)
// converges to the Simo–Reissner solution of the same problem as Delta -> 0.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "model/beam_model.hpp"
#include "model_builders.hpp"

namespace {
using namespace sectio;

// Cantilever of length 1 along x, clamped at the start, tip force in -y and +z and a tip
// moment about x: bending in two planes, shear, torsion and stretch all take part.
model::ModelDefinition cantilever(bool ssip, double delta, int elements) {
  model::ModelDefinition d = bench_models::cantilever(1.0, elements, 2, 50.0, 20.0, 1.0);
  d.beams[0].section.GIT = 0.8;
  d.beams[0].section.EI3 = 1.3;
  // Integration in s1 with the same Gauss rule as the SSIP (3 points per element).
  d.beams[0].gauss_points = 3;
  model::NodalLoadDefinition l;
  l.at.beam = "cantilever";
  l.at.kind = model::NodeRef::Kind::End;
  l.force = {0, -1.0, 0.5};
  l.moment = {0.3, 0, 0};
  d.nodal_loads.push_back(l);
  d.solver.load_steps = 4;
  d.solver.residual_tolerance = 1e-10;
  if (ssip) {
    d.beams[0].internal_elasticity = false;
    model::InteractionDefinition in;
    in.name = "internal";
    in.pairs = model::InteractionDefinition::Pairs::Within;
    in.beam_a = "cantilever";
    in.range = delta;
    in.elastic_limit = true;
    in.reference_offset = true;
    in.points = 3;
    d.interactions.push_back(in);
  }
  return d;
}

TEST(ShortRangeLimit, SsipBeamConvergesToSimoReissnerAsRangeShrinks) {
  const int elements = 16;
  const auto ref = bench_models::solve(cantilever(false, 0, elements));
  const Eigen::Vector3d tip = ref.state.x.back();
  const Eigen::Quaterniond qtip = ref.state.q.back();
  EXPECT_GT(tip.y() * -1, 0.2);  // geometrically nonlinear regime
  std::cout << "short-range limit: Delta, |tip - tip_SR|/|u_SR|, tip rotation difference (rad)\n";
  std::vector<double> errors;
  const Eigen::Vector3d u_sr = tip - Eigen::Vector3d(1, 0, 0);
  for (double delta : {0.2, 0.1, 0.05, 0.025, 0.0125}) {
    const auto s = bench_models::solve(cantilever(true, delta, elements));
    const double e = (s.state.x.back() - tip).norm() / u_sr.norm();
    const double r = s.state.q.back().angularDistance(qtip);
    std::cout << "  " << delta << "  " << e << "  " << r << "\n";
    errors.push_back(e);
  }
  // First order in Delta (the boundary layers of width Delta at both ends carry fewer
  // section pairs): each halving at least ~halves the error.
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], 0.6 * errors[k - 1]);
  EXPECT_LT(errors.back(), 0.01);
}

}  // namespace
