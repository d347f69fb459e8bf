// Interaction and coupling results: a small model with one SSIP interaction and one penalty
// coupling is solved, its result written; result.json read back with nlohmann::json holds
// exactly the solver's records (final state and every step), the per-step reactions are in
// equilibrium with the applied load, a step read back for restart equals the original, and
// the VTU series gains the interaction and coupling parts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "io/model_reader.hpp"
#include "io/result_writer.hpp"
#include "model/beam_model.hpp"
#include "model/couplings.hpp"
#include "model/interactions.hpp"
#include "solve/static_solver.hpp"

namespace fs = std::filesystem;
using Eigen::Vector3d;
using nlohmann::json;
using namespace sectio;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// An empty directory of this test's own below the system's temporary directory.
fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::path(::testing::TempDir()) / ("sectio_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The penalty parameters and the tip load of the model text below.
constexpr double kEpsR = 10, kEpsPsi = 3;
const Vector3d kTipLoad(0, 2e-3, 1e-3);

// Two parallel cantilevers 0.3 apart attracting each other (vdW, large-separation closed
// form), their free ends linked by a six-dof penalty coupling, a dead load at the end of b.
const char* const kTwoFibres = R"(title: two fibres
beams:
  - {name: a, geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}, elements: 3, order: 2,
     section: {shape: circle, radius: 0.05}, material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}}
  - {name: b, geometry: {type: line, start: [0, 0.3, 0], end: [1, 0.3, 0]}, elements: 3, order: 2,
     section: {shape: circle, radius: 0.05}, material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}}
supports:
  - {beam: a, at: start, fix: all}
  - {beam: b, at: start, fix: all}
loads:
  - {type: nodal, beam: b, at: end, force: [0, 2.0e-3, 1.0e-3]}
interactions:
  - name: vdw
    between: [a, b]
    potential: {type: power, k: -1.0e-3, m: 6}
    ssip: large_separation
    points: 3
    segments: 2
couplings:
  - name: link
    a: {beam: a, at: end}
    b: {beam: b, at: end}
    method: penalty
    penalty: {translational: 10, rotational: 3}
solver: {load_steps: 3, residual_tolerance: 1.0e-10}
)";

Vector3d vec_of(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

struct Solved {
  model::ModelDefinition def = io::read_model_string(kTwoFibres, "two_fibres.yaml");
  model::BeamModel model{def};
  solve::StaticSolution sol;
  std::vector<model::NodalState> states;  // converged state of every step
  Solved() {
    std::ostringstream log;
    sol = solve::solve_static(
        model, solve::StaticSolverOptions::from(def.solver), log,
        [&](const model::StepRecord&, const model::NodalState& s, double) { states.push_back(s); });
    sol.result.title = def.title;
    sol.result.final_state = model.snapshot(sol.state, 4);
  }
};

const Solved& solved() {
  static const Solved s;
  return s;
}

TEST(ResultInteractions, SolverFillsRecordsOfTheFinalStateAndEveryStep) {
  const Solved& s = solved();
  const model::RunResult& r = s.sol.result;
  ASSERT_EQ(r.status, "converged") << r.message;
  ASSERT_EQ(r.steps.size(), 3u);
  ASSERT_EQ(r.interactions.size(), 1u);
  ASSERT_EQ(r.couplings.size(), 1u);
  // The records are those of the final state.
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  s.model.interaction_output(s.sol.state, ir, cr);
  EXPECT_EQ(r.interactions[0].energy, ir[0].energy);
  EXPECT_EQ(r.couplings[0].force, cr[0].force);
  EXPECT_LT(ir[0].energy, 0.0);  // attraction
  EXPECT_GT(ir[0].section_pairs, 0);
  // 2 beams x 3 elements x 2 segments x 3 points
  EXPECT_EQ(ir[0].points.size(), 36u);
  // Every step carries the summary of its own converged state.
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    s.model.interaction_output(s.states[k], ir, cr);
    ASSERT_EQ(r.steps[k].interactions.size(), 1u);
    ASSERT_EQ(r.steps[k].couplings.size(), 1u);
    EXPECT_EQ(r.steps[k].interactions[0].energy, ir[0].energy) << "step " << k + 1;
    EXPECT_EQ(r.steps[k].couplings[0].force, cr[0].force) << "step " << k + 1;
    EXPECT_EQ(r.steps[k].couplings[0].gap, cr[0].gap) << "step " << k + 1;
  }
  // The coupling force grows with the load.
  EXPECT_GT(r.steps[2].couplings[0].force.norm(), 2.5 * r.steps[0].couplings[0].force.norm());
  // Penalty (eq. 66): |force on b| = eps_r |R21 - R21^0| (the force is Lambda_a eps_r dR)
  // and the energy is eps_r |dR|^2 / 2 + eps_psi |dPsi|^2 / 2.
  const auto& c = r.couplings[0];
  EXPECT_GT(c.gap.head<3>().norm(), 1e-6);
  EXPECT_NEAR(c.force.norm(), kEpsR * c.gap.head<3>().norm(), 1e-12 * c.force.norm());
  EXPECT_NEAR(
      c.energy,
      0.5 * kEpsR * c.gap.head<3>().squaredNorm() + 0.5 * kEpsPsi * c.gap.tail<3>().squaredNorm(),
      1e-12 * c.energy);
}

TEST(ResultInteractions, ResultJsonHoldsTheRecords) {
  const Solved& s = solved();
  const model::RunResult& r = s.sol.result;
  const fs::path dir = fresh_dir("interactions_json");
  io::write_result_json((dir / "result.json").string(), r);
  std::ifstream in(dir / "result.json");
  const json j = json::parse(in);

  // Final state: the interaction, with its loads at the integration points.
  ASSERT_EQ(j.at("interactions").size(), 1u);
  const json& ji = j["interactions"][0];
  const model::InteractionRecord& ir = r.interactions[0];
  EXPECT_EQ(ji.at("name"), "vdw");
  EXPECT_EQ(ji.at("energy").get<double>(), ir.energy);
  EXPECT_EQ(ji.at("element_pairs").get<int>(), ir.element_pairs);
  EXPECT_EQ(ji.at("section_pairs").get<int>(), ir.section_pairs);
  ASSERT_EQ(ji.at("points").size(), ir.points.size());
  double worst = 0, sum_energy = 0;
  for (std::size_t p = 0; p < ir.points.size(); ++p) {
    const json& jp = ji["points"][p];
    EXPECT_EQ(jp.at("beam"), ir.beams[p]);
    worst = std::max({worst, (vec_of(jp.at("position")) - ir.points[p]).norm(),
                      (vec_of(jp.at("force")) - ir.forces[p]).norm(),
                      (vec_of(jp.at("moment")) - ir.moments[p]).norm(),
                      std::abs(jp.at("energy_density").get<double>() - ir.energies[p])});
    sum_energy += ir.energies[p];
  }
  EXPECT_EQ(worst, 0.0);  // JSON numbers round-trip doubles exactly
  EXPECT_LT(sum_energy, 0.0);
  // Attraction: the force on a section of b points towards beam a (-y), and back.
  for (std::size_t p = 0; p < ir.points.size(); ++p)
    EXPECT_LT((ir.beams[p] == "b" ? 1.0 : -1.0) * ir.forces[p].y(), 0.0) << "point " << p;

  // Final state: the coupling.
  ASSERT_EQ(j.at("couplings").size(), 1u);
  const json& jc = j["couplings"][0];
  const model::CouplingRecord& cr = r.couplings[0];
  EXPECT_EQ(jc.at("name"), "link");
  EXPECT_EQ(jc.at("method"), "penalty");
  EXPECT_EQ(vec_of(jc.at("force")), cr.force);
  EXPECT_EQ(vec_of(jc.at("moment")), cr.moment);
  EXPECT_EQ(vec_of(jc.at("position_a")), cr.position_a);
  EXPECT_EQ(vec_of(jc.at("position_b")), cr.position_b);
  EXPECT_EQ(jc.at("energy").get<double>(), cr.energy);
  ASSERT_EQ(jc.at("gap").size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(jc["gap"][i].get<double>(), cr.gap(i));

  // Per step: interaction energy, coupling force, reactions in equilibrium with the load
  // (interaction and coupling are internal: their loads on a and b cancel).
  ASSERT_EQ(j.at("steps").size(), r.steps.size());
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    const json& st = j["steps"][k];
    EXPECT_EQ(st.at("interactions")[0].at("energy").get<double>(),
              r.steps[k].interactions[0].energy);
    EXPECT_EQ(st["interactions"][0].at("section_pairs").get<int>(),
              r.steps[k].interactions[0].section_pairs);
    EXPECT_EQ(vec_of(st.at("couplings")[0].at("force")), r.steps[k].couplings[0].force);
    EXPECT_EQ(vec_of(st["couplings"][0].at("position_b")), r.steps[k].couplings[0].position_b);
    ASSERT_EQ(st.at("reactions").size(), 2u);
    Vector3d total = st["load_factor"].get<double>() * kTipLoad;
    for (const json& re : st["reactions"]) total += vec_of(re.at("force"));
    EXPECT_LT(total.norm(), 1e-9 * kTipLoad.norm()) << "step " << k + 1;
  }
  // The last step is the final state.
  EXPECT_EQ(j["steps"].back()["interactions"][0]["energy"], ji["energy"]);
  EXPECT_EQ(j["steps"].back()["reactions"], j["reactions"]);
  fs::remove_all(dir);
}

TEST(ResultInteractions, StepReadBackForRestartEqualsTheOriginal) {
  const model::RunResult& r = solved().sol.result;
  const json j = io::result_to_json(r);
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    const model::StepRecord back = io::step_from_json(j["steps"][k]);
    const model::StepRecord& s = r.steps[k];
    EXPECT_EQ(back.load_factor, s.load_factor);
    EXPECT_EQ(back.residual_norms, s.residual_norms);
    ASSERT_TRUE(s.elastic_energy && back.elastic_energy);
    EXPECT_EQ(*back.elastic_energy, *s.elastic_energy);
    ASSERT_EQ(back.reactions.size(), s.reactions.size());
    for (std::size_t i = 0; i < s.reactions.size(); ++i) {
      EXPECT_EQ(back.reactions[i].beam, s.reactions[i].beam);
      EXPECT_EQ(back.reactions[i].node, s.reactions[i].node);
      EXPECT_EQ(back.reactions[i].force, s.reactions[i].force);
      EXPECT_EQ(back.reactions[i].moment, s.reactions[i].moment);
    }
    ASSERT_EQ(back.interactions.size(), 1u);
    EXPECT_EQ(back.interactions[0].name, s.interactions[0].name);
    EXPECT_EQ(back.interactions[0].energy, s.interactions[0].energy);
    EXPECT_EQ(back.interactions[0].element_pairs, s.interactions[0].element_pairs);
    ASSERT_EQ(back.couplings.size(), 1u);
    EXPECT_EQ(back.couplings[0].moment, s.couplings[0].moment);
    EXPECT_EQ(back.couplings[0].gap, s.couplings[0].gap);
    EXPECT_EQ(back.couplings[0].position_a, s.couplings[0].position_a);
    EXPECT_EQ(back.couplings[0].energy, s.couplings[0].energy);
    // and written again, the same JSON
    model::RunResult again;
    again.steps = {back};
    EXPECT_EQ(io::result_to_json(again)["steps"][0], j["steps"][k]);
  }
  // A step of an earlier result.json (no reactions, interactions, couplings) still reads.
  json old = j["steps"][0];
  old.erase("reactions");
  old.erase("interactions");
  old.erase("couplings");
  const model::StepRecord s = io::step_from_json(old);
  EXPECT_TRUE(s.reactions.empty() && s.interactions.empty() && s.couplings.empty());
}

TEST(ResultInteractions, VtuSeriesHasInteractionAndCouplingParts) {
  const Solved& s = solved();
  const model::RunResult& r = s.sol.result;
  const fs::path dir = fresh_dir("interactions_vtu");
  io::VtuSeriesWriter w(dir.string());
  w.set_format(model::OutputDefinition::VtuFormat::Ascii);  // the checks read the text
  w.write_step(3, 1.0, r.final_state, r.interactions, r.couplings);
  ASSERT_EQ(w.last_files().size(), 5u);
  const std::string pvd = slurp(w.pvd_path());
  EXPECT_NE(pvd.find("part=\"3\" name=\"interaction\" file=\"sectio_interaction_00003.vtu\""),
            std::string::npos)
      << pvd;
  EXPECT_NE(pvd.find("part=\"4\" name=\"couplings\" file=\"sectio_couplings_00003.vtu\""),
            std::string::npos)
      << pvd;
  const std::string iv = slurp(dir / "sectio_interaction_00003.vtu");
  EXPECT_NE(iv.find("NumberOfPoints=\"36\" NumberOfCells=\"36\""), std::string::npos);
  for (const char* a :
       {"Name=\"force\" NumberOfComponents=\"3\"", "Name=\"moment\" NumberOfComponents=\"3\"",
        "Name=\"energy_density\"", "Name=\"beam\"", "Name=\"interaction\""})
    EXPECT_NE(iv.find(a), std::string::npos) << a;
  const std::string cv = slurp(dir / "sectio_couplings_00003.vtu");
  EXPECT_NE(cv.find("NumberOfPoints=\"2\" NumberOfCells=\"1\""), std::string::npos);
  // the cell is a line (VTK type 3) from a to b, force on b as cell data
  EXPECT_TRUE(std::regex_search(cv, std::regex("Name=\"types\" format=\"ascii\">\\s*3\\s*<")));
  const std::size_t cell_data = cv.find("<CellData>");
  ASSERT_NE(cell_data, std::string::npos);
  EXPECT_NE(cv.find("Name=\"force\" NumberOfComponents=\"3\"", cell_data), std::string::npos);
  // No interactions, no extra parts: the series of a plain model is unchanged.
  io::VtuSeriesWriter plain((dir / "plain").string());
  plain.write_step(1, 1.0, r.final_state);
  EXPECT_EQ(plain.last_files().size(), 3u);
  EXPECT_EQ(slurp(plain.pvd_path()).find("interaction"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  fs::remove_all(dir);
}

}  // namespace
