// Static paths from the model file (issue 15, point 3): phases that ramp named loads,
// prescribed motions and interaction strengths; arc-length path following selected in
// `solver:` (spherical and displacement control) with the records, reactions and restart of
// load stepping; the divergence guard; the line search; and the reader's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/run_command.hpp"
#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "solve/static_solver.hpp"

namespace sectio {
namespace {

// A cantilever of length 1 (EI = 1) with a tip force and a tip moment, each named.
std::string cantilever(const std::string& solver, const std::string& phases = "",
                       double force = -2.0) {
  return R"(title: cantilever
beams:
  - name: b
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1, 0]}
    elements: 8
    order: 2
    stiffness: {EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GIT: 1.0, EI2: 1.0, EI3: 1.0}
supports:
  - {beam: b, at: start, fix: all}
loads:
  - {name: tip, type: nodal, beam: b, at: end, force: [0, )" +
         std::to_string(force) + R"(, 0]}
  - {name: twist, type: nodal, beam: b, at: end, moment: [0.3, 0, 0]}
solver: )" + solver + "\n" +
         phases;
}

solve::StaticSolution run_static(const std::string& text, std::string* log_text = nullptr) {
  const model::ModelDefinition d = io::read_model_string(text, "model.yaml");
  const model::BeamModel m(d);
  std::ostringstream log;
  solve::StaticSolution s = solve::solve_static(m, solve::StaticSolverOptions::from(d, m), log);
  if (log_text) *log_text = log.str();
  return s;
}

double max_distance(const model::NodalState& a, const model::NodalState& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) d = std::max(d, (a.x[i] - b.x[i]).norm());
  return d;
}

std::string read_error(const std::string& text) {
  try {
    io::read_model_string(text, "model.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Phases, TwoPhasesReachTheSameEquilibriumAsOneRun) {
  const solve::StaticSolution plain = run_static(cantilever("{load_steps: 6}"));
  ASSERT_EQ(plain.result.status, "converged");
  // First half of the force with the moment, then the rest; 2 + 4 steps.
  const solve::StaticSolution phased = run_static(cantilever(
      "{load_steps: 6}", R"(phases:
  - {name: half, steps: 2, loads: {tip: 0.5, twist: 1}}
  - {name: rest, steps: 4, loads: {tip: 1}}
)"));
  ASSERT_EQ(phased.result.status, "converged") << phased.result.message;
  ASSERT_EQ(phased.result.steps.size(), 6u);
  EXPECT_EQ(phased.result.steps[1].phase, "half");
  EXPECT_EQ(phased.result.steps[5].phase, "rest");
  EXPECT_DOUBLE_EQ(phased.result.steps[1].load_factor, 1.0);
  EXPECT_NEAR(phased.result.steps[3].load_factor, 0.5, 1e-15);
  // Path independence of an elastic equilibrium: same end state.
  EXPECT_LT(max_distance(plain.state, phased.state), 1e-8);
  EXPECT_NEAR(plain.result.steps.back().energy, phased.result.steps.back().energy, 1e-9);
  EXPECT_NE(phased.result.message.find("2 phases"), std::string::npos) << phased.result.message;
  // The reaction at the clamp balances the full tip force at the end.
  ASSERT_FALSE(phased.result.reactions.empty());
  EXPECT_NEAR(phased.result.reactions[0].force.y(), 2.0, 1e-7);
  // After phase 1 the clamp carries half the force.
  EXPECT_NEAR(phased.result.steps[1].reactions[0].force.y(), 1.0, 1e-7);
}

TEST(Phases, FromToJumpsAndHolds) {
  // The tip force is set to 1 at the start of the second phase and taken back to 0.25.
  const solve::StaticSolution s = run_static(cantilever(
      "{}", R"(phases:
  - {name: twist, steps: 2, loads: {twist: 1}}
  - {name: down, steps: 3, loads: {tip: [1, 0.25]}}
)"));
  ASSERT_EQ(s.result.status, "converged") << s.result.message;
  EXPECT_NEAR(s.result.steps[1].reactions[0].force.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.result.steps.back().reactions[0].force.y(), 0.5, 1e-7);
  const solve::StaticSolution direct = run_static(cantilever("{load_steps: 4}", "", -0.5));
  EXPECT_LT(max_distance(direct.state, s.state), 1e-8);
}

// Two parallel beams attracted by a quadratic law whose strength a phase ramps in: at
// strength s the interaction energy in the records is s times that at strength 1.
std::string two_beams(const std::string& phases) {
  return R"(beams:
  - name: a
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1, 0]}
    elements: 4
    order: 1
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 2.0e5, poisson_ratio: 0.3}
  - name: b
    geometry: {type: line, start: [0, 0.2, 0], end: [1, 0.2, 0], e2: [0, 1, 0]}
    elements: 4
    order: 1
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 2.0e5, poisson_ratio: 0.3}
supports:
  - {beam: a, at: start, fix: all}
  - {beam: a, at: end, fix: all}
  - {beam: b, at: start, fix: all}
interactions:
  - name: glue
    between: [a, b]
    potential: {type: power, k: -1.0e-5, m: 6}
    ssip: {type: small_gap, g_reg: 0.01}
    density: 10
    cutoff: 1
solver: {load_steps: 2}
)" + phases;
}

TEST(Phases, InteractionStrengthIsRamped) {
  const solve::StaticSolution full = run_static(two_beams(""));
  ASSERT_EQ(full.result.status, "converged") << full.result.message;
  const solve::StaticSolution ramped =
      run_static(two_beams("phases:\n  - {name: in, steps: 4, interactions: {glue: 1}}\n"));
  ASSERT_EQ(ramped.result.status, "converged") << ramped.result.message;
  ASSERT_EQ(ramped.result.steps.size(), 4u);
  ASSERT_EQ(ramped.result.steps[0].interactions.size(), 1u);
  EXPECT_LT(max_distance(full.state, ramped.state), 1e-9);
  const double e_full = full.result.steps.back().interactions[0].energy;
  EXPECT_NEAR(ramped.result.steps.back().interactions[0].energy, e_full, 1e-12 * std::abs(e_full));
  EXPECT_LT(e_full, 0);
  // At strength 1/4: a smaller attraction and deflection than at full strength.
  const double e1 = ramped.result.steps[0].interactions[0].energy;
  EXPECT_LT(e1, 0);
  EXPECT_GT(e1, e_full);  // a quarter of the strength, a smaller deflection
  // Strength 0 at the start: the reference state is in equilibrium then, so phase 1
  // starting at 0 gives a first step at strength 1/4, not the full law.
  EXPECT_NEAR(ramped.result.steps[0].load_factor, 0.25, 1e-15);
}

TEST(Phases, ReaderChecks) {
  const std::string base = cantilever("{}");
  // a load left out of every phase
  std::string e = read_error(base + "phases:\n  - {steps: 2, loads: {tip: 1}}\n");
  EXPECT_NE(e.find("model.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("'twist' is ramped by no phase"), std::string::npos) << e;
  // an unknown name, with a suggestion and the key path
  e = read_error(base + "phases:\n  - {steps: 2, loads: {tipp: 1, twist: 1}}\n");
  EXPECT_NE(e.find("phases[0].loads.tipp"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'tip'"), std::string::npos) << e;
  // steps missing, a bad [from, to]
  e = read_error(base + "phases:\n  - {loads: {tip: 1, twist: 1}}\n");
  EXPECT_NE(e.find("phases[0].steps"), std::string::npos) << e;
  e = read_error(base + "phases:\n  - {steps: 1, loads: {tip: [1, 2, 3], twist: 1}}\n");
  EXPECT_NE(e.find("phases[0].loads.tip"), std::string::npos) << e;
  EXPECT_NE(e.find("[from, to]"), std::string::npos) << e;
  // arc length may not ramp interaction strengths
  e = read_error(two_beams("phases:\n  - {steps: 2, method: arc_length, interactions: {glue: 1}}\n"));
  EXPECT_NE(e.find("phases[0].interactions"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot ramp interaction strengths"), std::string::npos) << e;
  // the arc_length block without the method; an unknown method; a bad growth factor
  e = read_error(cantilever("{arc_length: {max_steps: 3}}"));
  EXPECT_NE(e.find("solver.arc_length"), std::string::npos) << e;
  EXPECT_NE(e.find("method: arc_length"), std::string::npos) << e;
  e = read_error(cantilever("{method: riks}"));
  EXPECT_NE(e.find("solver.method"), std::string::npos) << e;
  EXPECT_NE(e.find("arc_length"), std::string::npos) << e;
  e = read_error(cantilever("{divergence_growth: 1}"));
  EXPECT_NE(e.find("solver.divergence_growth"), std::string::npos) << e;
  e = read_error(cantilever("{method: arc_length, arc_length: {control: {beam: b, at: end}}}"));
  EXPECT_NE(e.find("solver.arc_length.control.dof"), std::string::npos) << e;
  e = read_error(cantilever("{method: arc_length, arc_length: {min_arc_ratio: 2}}"));
  EXPECT_NE(e.find("solver.arc_length.min_arc_ratio"), std::string::npos) << e;
  // duplicated load names
  std::string dup = base;
  dup.replace(dup.find("name: twist"), 11, "name: tip");
  e = read_error(dup + "phases:\n  - {steps: 2, loads: {tip: 1}}\n");
  EXPECT_NE(e.find("two loads are named 'tip'"), std::string::npos) << e;
}

// The shallow arch of examples/failure (a limit point under load control, where load
// stepping fails) with the arc length from the model file: the path passes the limit
// point (the load factor falls, then rises again) and reaches the load on the far branch.
std::string arch(const std::string& solver) {
  std::ifstream in(std::string(SECTIO_SOURCE_DIR) + "/examples/failure/shallow_arch_limit.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find("\nsolver:");
  return text.substr(0, at) + "\nsolver: " + solver + "\n";
}

TEST(ArcLength, PassesTheLimitPointOfTheArchFromTheModelFile) {
  const solve::StaticSolution fails = run_static(arch("{load_steps: 10, max_iterations: 15, max_cutbacks: 3, min_step: 1.0e-3}"));
  ASSERT_EQ(fails.result.status, "failed");
  const std::string text =
      arch("{method: arc_length, max_iterations: 15, arc_length: {initial_step: 0.1, max_steps: 300}}");
  const model::ModelDefinition d = io::read_model_string(text, "a.yaml");
  const model::BeamModel m(d);
  std::vector<double> lambda, drop;  // load factor and crown deflection per step
  std::ostringstream log;
  const solve::StaticSolution s = solve::solve_static(
      m, solve::StaticSolverOptions::from(d, m), log,
      [&](const model::StepRecord& rec, const model::NodalState& st, double lf) {
        EXPECT_EQ(rec.method, "arc_length");
        EXPECT_FALSE(rec.reactions.empty());  // per-step reactions, as in load stepping
        lambda.push_back(lf);
        drop.push_back(m.reference_positions().back().y() - st.x.back().y());
      });
  ASSERT_EQ(s.result.status, "converged") << s.result.message;
  EXPECT_DOUBLE_EQ(s.result.steps.back().load_factor, 1.0);
  // The first limit point: the load factor rises, then falls, below the applied load.
  std::size_t limit = 0;
  while (limit + 1 < lambda.size() && lambda[limit + 1] > lambda[limit]) ++limit;
  ASSERT_LT(limit + 1, lambda.size()) << "the path never passed a limit point";
  EXPECT_LT(lambda[limit], 0.95);
  EXPECT_GT(lambda[limit], 0.2);
  // The end lies beyond the limit point: the crown has moved further down.
  EXPECT_GT(drop.back(), drop[limit]);
  // The end state is an equilibrium at the full load.
  Eigen::VectorXd f;
  m.assemble_internal(s.state, f, nullptr);
  const Eigen::VectorXd r = f - m.external_load();
  double free2 = 0;
  for (int g = 0; g < m.num_dofs(); ++g)
    if (!m.constrained()[g]) free2 += r(g) * r(g);
  EXPECT_LT(std::sqrt(free2), 1e-7 * m.external_load().norm());
}

TEST(ArcLength, DisplacementControlLandsOnItsTarget) {
  // The tip deflection is controlled to -0.3; the load factor that holds it there is
  // the one of a load-stepping run whose tip lands there.
  const solve::StaticSolution s = run_static(cantilever(
      "{method: arc_length, arc_length: {initial_step: 0.05, control: {beam: b, at: end, dof: uy, until: -0.3}}}"));
  ASSERT_EQ(s.result.status, "converged") << s.result.message;
  ASSERT_TRUE(s.result.steps.back().control.has_value());
  EXPECT_NEAR(*s.result.steps.back().control, -0.3, 1e-12);
  EXPECT_NEAR(s.state.x.back().y(), -0.3, 1e-12);
  const double lambda = s.result.steps.back().load_factor;
  EXPECT_GT(lambda, 0);
  EXPECT_LT(lambda, 1);
  // Load stepping to that load factor gives the same tip.
  const std::string plain = cantilever("{load_steps: 4}", "", -2.0 * lambda);
  std::string text = plain;
  text.replace(text.find("moment: [0.3, 0, 0]"), 19, "moment: [" + std::to_string(0.3 * lambda) + ", 0, 0]");
  const solve::StaticSolution ls = run_static(text);
  ASSERT_EQ(ls.result.status, "converged");
  EXPECT_NEAR(ls.state.x.back().y(), -0.3, 1e-5);  // to_string keeps 6 digits of lambda
}

TEST(ArcLength, RestartRepeatsTheUninterruptedRunBitForBit) {
  const std::string text = arch(
      "{method: arc_length, max_iterations: 15, arc_length: {initial_step: 0.1, max_steps: 300}}");
  const model::ModelDefinition d = io::read_model_string(text, "a.yaml");
  const auto dir = std::filesystem::temp_directory_path() / ("sectio_arc_restart_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::ostringstream log;
  app::RunControl whole;
  whole.model_hash = "arch";  // (sectio run: the model file's fingerprint; a restart needs it)
  const app::RunOutcome a = app::run_model_definition(d, (dir / "a").string(), log, nullptr, whole);
  ASSERT_EQ(a.status, app::kConverged) << a.error;
  app::RunControl first = whole;
  first.stop_after_steps = 5;
  const app::RunOutcome b1 = app::run_model_definition(d, (dir / "b").string(), log, nullptr, first);
  ASSERT_EQ(b1.status, app::kInterrupted) << b1.error;
  app::RunControl again = whole;
  again.restart = true;
  const app::RunOutcome b = app::run_model_definition(d, (dir / "b").string(), log, nullptr, again);
  ASSERT_EQ(b.status, app::kConverged) << b.error;
  ASSERT_EQ(a.result.steps.size(), b.result.steps.size());
  for (std::size_t i = 0; i < a.state.x.size(); ++i) EXPECT_EQ(a.state.x[i], b.state.x[i]);
  for (std::size_t k = 0; k < a.result.steps.size(); ++k)
    EXPECT_EQ(a.result.steps[k].load_factor, b.result.steps[k].load_factor);
  // result.json has the per-step records, and the .pvd the step numbers as its times.
  std::ifstream in(dir / "b" / "result.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["steps"][0]["method"], "arc_length");
  EXPECT_TRUE(j["steps"][0].contains("reactions"));
  EXPECT_TRUE(j["restart"].contains("arc0"));
  std::filesystem::remove_all(dir);
}

TEST(Phases, RestartContinuesInThePhaseItStopped) {
  const std::string text = two_beams(
      "phases:\n  - {name: in, steps: 3, interactions: {glue: 1}}\n"
      "  - {name: out, steps: 3, interactions: {glue: 0.5}}\n");
  const model::ModelDefinition d = io::read_model_string(text, "t.yaml");
  const auto dir = std::filesystem::temp_directory_path() / ("sectio_phase_restart_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::ostringstream log;
  const app::RunOutcome a = app::run_model_definition(d, (dir / "a").string(), log, nullptr, {});
  ASSERT_EQ(a.status, app::kConverged) << a.error;
  app::RunControl first;
  first.model_hash = "two beams";  // (sectio run: the model file's fingerprint)
  first.stop_after_steps = 4;
  ASSERT_EQ(app::run_model_definition(d, (dir / "b").string(), log, nullptr, first).status,
            app::kInterrupted);
  app::RunControl again = first;
  again.stop_after_steps = 0;
  again.restart = true;
  const app::RunOutcome b = app::run_model_definition(d, (dir / "b").string(), log, nullptr, again);
  ASSERT_EQ(b.status, app::kConverged) << b.error;
  ASSERT_EQ(b.result.steps.size(), 6u);
  EXPECT_EQ(b.result.steps[4].phase, "out");
  for (std::size_t i = 0; i < a.state.x.size(); ++i) EXPECT_EQ(a.state.x[i], b.state.x[i]);
  std::filesystem::remove_all(dir);
}

TEST(DivergenceGuard, GivesUpEarlyInsteadOfAfterAllIterations) {
  // A tip force 1000 EI/L^2 in one step with 25 iterations allowed: the step is given up
  // within a few iterations by the guard, then cut back until it converges.
  std::string log;
  const solve::StaticSolution s =
      run_static(cantilever("{load_steps: 1, max_iterations: 25, max_cutbacks: 12}", "", -1000.0), &log);
  ASSERT_EQ(s.result.status, "converged") << s.result.message;
  // No failed attempt ran out of iterations: each was stopped by the guard.
  EXPECT_EQ(log.find("no convergence in 25 iterations"), std::string::npos);
  const bool guarded = log.find("residual diverging") != std::string::npos ||
                       log.find("increment too large") != std::string::npos;
  EXPECT_TRUE(guarded) << log.substr(0, 2000);
  // Without the guard (huge bounds) the same attempts run their iterations out.
  std::string unguarded;
  run_static(cantilever("{load_steps: 1, max_iterations: 25, max_cutbacks: 12, "
                        "divergence_growth: 1.0e300, max_increment: 0}",
                        "", -1000.0),
             &unguarded);
  int it_guard = 0, it_free = 0;
  for (std::size_t p = 0; (p = log.find("    iter ", p)) != std::string::npos; ++p) ++it_guard;
  for (std::size_t p = 0; (p = unguarded.find("    iter ", p)) != std::string::npos; ++p) ++it_free;
  EXPECT_LT(it_guard, it_free);
}

// Beam b pushed by a tip force against beam a, which repels it by a steep r^-12 law:
// a full Newton step of the whole force runs into the wall, where the residual explodes.
std::string wall(bool line_search) {
  std::string t = two_beams("loads:\n  - {type: nodal, beam: b, at: end, force: [0, -3, 0]}\n");
  t.replace(t.find("k: -1.0e-5, m: 6"), 16, "k: 1.0e-9, m: 12");
  t.replace(t.find("g_reg: 0.01"), 11, "g_reg: 0.002");
  t.replace(t.find("solver: {load_steps: 2}"), 23,
            std::string("solver: {load_steps: 1, max_cutbacks: 20, line_search: ") +
                (line_search ? "true" : "false") + "}");
  return t;
}

TEST(LineSearch, KeepsAStepOutOfARepulsiveWall) {
  std::string plain_log, ls_log;
  const solve::StaticSolution plain = run_static(wall(false), &plain_log);
  const solve::StaticSolution ls = run_static(wall(true), &ls_log);
  ASSERT_EQ(plain.result.status, "converged") << plain.result.message;
  ASSERT_EQ(ls.result.status, "converged") << ls.result.message;
  EXPECT_LT(max_distance(plain.state, ls.state), 1e-8);  // the same equilibrium
  auto count = [](const std::string& t, const std::string& w) {
    int n = 0;
    for (std::size_t p = 0; (p = t.find(w, p)) != std::string::npos; ++p) ++n;
    return n;
  };
  EXPECT_GT(count(ls_log, "line search: step"), 0);
  // Without it the step is cut back; with it the one step converges, in fewer iterations.
  EXPECT_GT(count(plain_log, "cutting the step back"), 0);
  EXPECT_EQ(count(ls_log, "cutting the step back"), 0) << ls_log;
  EXPECT_LT(count(ls_log, "    iter "), count(plain_log, "    iter "));
}

}  // namespace
}  // namespace sectio
