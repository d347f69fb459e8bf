// Issue 5: Newton's stop at the residual's round-off floor (solve/newton.cpp). A network of
// slender fibres joined by stiff penalty cross-links (100 fibres, no vdW, 8k dofs) reaches a
// residual floor of ~5e-10 relative to its reactions, where further increments (1e-12 L)
// change nothing. A tolerance just below that floor (1e-11: within 100x) must converge, at
// the floor, in every step without cut-backs and at the same equilibrium as a tolerance the
// floor satisfies; a tolerance far below it (1e-13) must still fail: a stalled residual is
// accepted only near the tolerance asked for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "model/beam_model.hpp"
#include "model/network_generator.hpp"
#include "solve/static_solver.hpp"

namespace {

using namespace sectio;

model::ModelDefinition network(double tolerance) {
  model::NetworkParameters p;
  p.fibres = 100;
  p.box = Eigen::Vector3d(1.4142, 1.4142, 0.1);
  p.elements = 12;
  p.seed = 1;
  p.strain = 0.02;
  p.load_steps = 2;
  p.vdw_law = model::NetworkParameters::VdwLaw::None;
  p.residual_tolerance = tolerance;
  p.vtu = false;
  return model::generate_network(p);
}

solve::StaticSolution solve(const model::ModelDefinition& d, int max_cutbacks, std::string* log) {
  const model::BeamModel m(d);
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.max_cutbacks = max_cutbacks;
  o.max_iterations = 15;
  std::ostringstream s;
  solve::StaticSolution sol = solve::solve_static(m, o, s);
  *log = s.str();
  return sol;
}

TEST(NewtonFloor, ToleranceJustBelowTheRoundOffFloorConvergesAtTheFloor) {
  std::string loose_log, tight_log;
  const solve::StaticSolution loose = solve(network(1e-8), 0, &loose_log);
  ASSERT_EQ(loose.result.status, "converged") << loose_log;
  const solve::StaticSolution tight = solve(network(1e-11), 0, &tight_log);
  ASSERT_EQ(tight.result.status, "converged") << tight_log;
  ASSERT_EQ(tight.result.steps.size(), 2u) << "no cut-back";
  EXPECT_NE(tight_log.find("round-off floor"), std::string::npos) << tight_log;
  for (const auto& st : tight.result.steps) {
    // Stopped above the tolerance (the floor), but within the 100x the rule allows.
    EXPECT_GT(st.residual_norms.back(), 1e-11);
    EXPECT_LE(st.residual_norms.back(), 1e-9);
  }
  // The same equilibrium: the extra iterations at the floor move nothing.
  double dx = 0, size = 0;
  for (std::size_t n = 0; n < loose.state.x.size(); ++n) {
    dx = std::max(dx, (loose.state.x[n] - tight.state.x[n]).lpNorm<Eigen::Infinity>());
    size = std::max(size, loose.state.x[n].lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(dx, 1e-9 * size);
}

TEST(NewtonFloor, ToleranceFarBelowTheFloorStillFails) {
  std::string log;
  const solve::StaticSolution sol = solve(network(1e-13), 0, &log);
  EXPECT_NE(sol.result.status, "converged") << log;
  EXPECT_EQ(log.find("round-off floor"), std::string::npos) << log;
}

}  // namespace
