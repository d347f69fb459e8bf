// Work done once (issue 16.3) on the cross-linked network of example 5 (vdW with cutoff
// 0.06 between all fibres, penalty cross-links), 3 load steps of the static solve:
//  - the Verlet list of the pair search changes no bit: the run with the default skin and
//    the run with skin 0 (a fresh search at every assembly, as before) reach the same
//    state, residual norms, energies and interaction summaries bit for bit, with fewer
//    candidate searches than assemblies;
//  - a converged step's interaction record is that of Newton's last assembly (no assembly
//    of its own): the run integrates the pairs once per Newton assembly only, and the
//    final records equal a fresh record of a new model at the final state to 1e-12.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/interactions.hpp"
#include "solve/static_solver.hpp"

namespace {
using namespace sectio;

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

struct SolveRun {
  solve::StaticSolution sol;
  model::Interaction::Counters counters;
  std::size_t assemblies = 0;  // Newton iterations + 1 per step
};

SolveRun run(const model::ModelDefinition& d, double skin) {
  const model::BeamModel m(d);
  if (skin >= 0) m.interaction(0).set_pair_search_skin(skin);
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.stop_after_steps = 3;
  std::ostringstream log;
  SolveRun r;
  r.sol = solve::solve_static(m, o, log);
  r.counters = m.interaction(0).counters();
  for (const auto& s : r.sol.result.steps) r.assemblies += s.residual_norms.size();
  return r;
}

TEST(WorkOnce, VerletSkinChangesNoBitAndRecordsComeFromNewtonsLastAssembly) {
  const model::ModelDefinition d =
      io::read_model_file(SECTIO_SOURCE_DIR "/examples/crosslinked_network/network.yaml");
  const SolveRun a = run(d, -1), b = run(d, 0.0);
  ASSERT_EQ(a.sol.result.steps.size(), 3u);
  ASSERT_EQ(b.sol.result.steps.size(), 3u);
  EXPECT_GT(a.counters.skin, 0.0);
  EXPECT_EQ(b.counters.skin, 0.0);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto &p = a.sol.result.steps[k], &q = b.sol.result.steps[k];
    ASSERT_EQ(p.residual_norms.size(), q.residual_norms.size()) << "step " << k;
    for (std::size_t i = 0; i < p.residual_norms.size(); ++i)
      EXPECT_TRUE(same_bits(p.residual_norms[i], q.residual_norms[i])) << "step " << k;
    EXPECT_TRUE(same_bits(p.energy, q.energy));
    ASSERT_EQ(p.interactions.size(), 1u);
    EXPECT_TRUE(same_bits(p.interactions[0].energy, q.interactions[0].energy));
    EXPECT_EQ(p.interactions[0].element_pairs, q.interactions[0].element_pairs);
    EXPECT_EQ(p.interactions[0].section_pairs, q.interactions[0].section_pairs);
    EXPECT_GT(p.interactions[0].section_pairs, 0);
  }
  int diff = 0;
  for (std::size_t n = 0; n < a.sol.state.x.size(); ++n) {
    for (int c = 0; c < 3; ++c) diff += !same_bits(a.sol.state.x[n](c), b.sol.state.x[n](c));
    for (int c = 0; c < 4; ++c)
      diff += !same_bits(a.sol.state.q[n].coeffs()(c), b.sol.state.q[n].coeffs()(c));
  }
  EXPECT_EQ(diff, 0) << "state components that differ with and without the skin";

  // Work counters: one pair search per assembly, fewer candidate searches with the skin.
  std::cout << "3 steps, " << a.assemblies << " Newton assemblies; passes " << a.counters.passes
            << ", records reused " << a.counters.records_reused << "; pair search calls "
            << a.counters.pair_search_calls << ", searches " << a.counters.pair_searches
            << " (skin " << a.counters.skin << ", " << a.counters.candidates
            << " candidates); skin 0: " << b.counters.pair_searches << " searches\n";
  EXPECT_EQ(b.counters.pair_searches, b.counters.pair_search_calls);
  EXPECT_EQ(a.counters.pair_search_calls, b.counters.pair_search_calls);
  EXPECT_LT(a.counters.pair_searches, a.counters.pair_search_calls / 2);
  // Every step's record came from the last assembly: no pass of its own. The passes are
  // the Newton assemblies (and line-search trials, if any: none beyond the assemblies here
  // would be fine too, so only bound them from below).
  EXPECT_EQ(a.counters.records_reused, 3);
  EXPECT_GE(a.counters.passes, int(a.assemblies));
  EXPECT_EQ(a.counters.passes, a.counters.pair_search_calls);

  // The kept final records equal a fresh record (a new model, nothing cached) at the final
  // state (they come from an assembly with the tangent, the fresh one from one without:
  // the law paths may round differently).
  const model::BeamModel fresh_model(d);
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  fresh_model.interaction_output(a.sol.state, ir, cr);
  EXPECT_EQ(fresh_model.interaction(0).counters().records_reused, 0);
  ASSERT_EQ(ir.size(), 1u);
  ASSERT_EQ(a.sol.result.interactions.size(), 1u);
  const model::InteractionRecord& kept = a.sol.result.interactions[0];
  ASSERT_EQ(kept.forces.size(), ir[0].forces.size());
  ASSERT_GT(kept.forces.size(), 0u);
  double fmax = 0, err = 0;
  for (std::size_t p = 0; p < kept.forces.size(); ++p) {
    EXPECT_EQ(kept.points[p], ir[0].points[p]);
    fmax = std::max(fmax, ir[0].forces[p].cwiseAbs().maxCoeff());
    err = std::max(err, (kept.forces[p] - ir[0].forces[p]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(fmax, 0.0);
  EXPECT_LE(err, 1e-12 * fmax);
  EXPECT_NEAR(kept.energy, ir[0].energy, 1e-12 * std::abs(ir[0].energy));
}

}  // namespace
