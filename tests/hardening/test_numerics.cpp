// Hardening, numerics: non-finite element output is caught at the iteration and element
// where it appears; singular molecular laws at overlapping sections stay finite under the
// documented regularization (x_reg) and are a clean error without it; a beam twisted past
// pi follows the exact uniform-twist solution with every nodal rotation vector |psi| <= pi.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "../model/model_builders.hpp"
#include "app/section_command.hpp"
#include "model/beam_model.hpp"
#include "so3/so3.hpp"
#include "solve/static_solver.hpp"

using namespace sectio;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("sectio_hardening_" + name);
  std::ofstream(p) << text;
  return p.string();
}

model::PrescribedDefinition prescribe(const std::string& beam, int dof, double value) {
  model::PrescribedDefinition p;
  p.at.beam = beam;
  p.at.kind = model::NodeRef::Kind::End;
  p.dof = dof;
  p.value = value;
  return p;
}

}  // namespace

TEST(NonFinite, AssemblyNamesBeamAndFirstElement) {
  const model::ModelDefinition d = bench_models::cantilever(1.0, 4, 1, 1e3, 1e3, 1.0);
  const model::BeamModel m(d);
  model::NodalState s = m.reference_state();
  s.x[2].y() = std::numeric_limits<double>::quiet_NaN();  // node 2: elements 1 and 2
  Eigen::VectorXd f;
  try {
    m.assemble_internal(s, f, nullptr);
    FAIL() << "no error for a NaN position";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite residual in beam 'cantilever' element 1"),
              std::string::npos)
        << e.what();
  }
  // The tangent path names the same element.
  model::MatrixInserter ins = [](const std::vector<int>&, const Eigen::MatrixXd&) {};
  EXPECT_THROW(m.assemble_internal(s, f, &ins), std::domain_error);
  // A finite state assembles without complaint.
  EXPECT_NO_THROW(m.assemble_internal(m.reference_state(), f, &ins));
  EXPECT_TRUE(f.allFinite());
}

TEST(NonFinite, HugePrescribedDisplacementFailsCleanlyNamingTheElement) {
  // ux = 1e160 at the tip: the predictor is finite, but the strain energy EA e^2 / 2
  // overflows to inf in the element at iteration 1 of every trial step; the solver cuts
  // back to the limit, then fails without throwing, keeps the reference state (nothing
  // converged) and names beam, element and iteration.
  model::ModelDefinition d = bench_models::cantilever(1.0, 3, 1, 1e3, 1e3, 1.0);
  d.prescribed.push_back(prescribe("cantilever", 0, 1e160));
  d.solver.load_steps = 1;
  d.solver.max_cutbacks = 3;
  const model::BeamModel m(d);
  std::ostringstream log;
  solve::StaticSolution sol;
  ASSERT_NO_THROW(sol = solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log));
  EXPECT_EQ(sol.result.status, "failed");
  EXPECT_TRUE(sol.result.steps.empty());
  EXPECT_EQ(sol.load_factor, 0.0);
  const std::string& msg = sol.result.message;
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("beam 'cantilever' element"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at iteration 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("after 3 cut-backs"), std::string::npos) << msg;
  for (std::size_t a = 0; a < sol.state.x.size(); ++a) {
    EXPECT_TRUE(sol.state.x[a].allFinite());
    EXPECT_TRUE(sol.state.q[a].coeffs().allFinite());
  }
  // Every trial step was tried and cut back (4 trials: the step and 3 halvings).
  std::size_t trials = 0;
  for (std::size_t p = log.str().find("failed: non-finite"); p != std::string::npos;
       p = log.str().find("failed: non-finite", p + 1))
    ++trials;
  EXPECT_EQ(trials, 4u) << log.str();
}

TEST(NonFinite, OverflowingIncrementNamesTheDofs) {
  // ux = 1e307: already the linear predictor K_fc dx_c overflows; the failure names the
  // node and dof.
  model::ModelDefinition d = bench_models::cantilever(1.0, 3, 1, 1e3, 1e3, 1.0);
  d.prescribed.push_back(prescribe("cantilever", 0, 1e307));
  d.solver.load_steps = 1;
  d.solver.max_cutbacks = 2;
  const model::BeamModel m(d);
  std::ostringstream log;
  solve::StaticSolution sol;
  ASSERT_NO_THROW(sol = solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log));
  EXPECT_EQ(sol.result.status, "failed");
  EXPECT_NE(sol.result.message.find("non-finite increment at iteration 0 (beam 'cantilever' node"),
            std::string::npos)
      << sol.result.message;
}

// Uniform twist of a straight beam by a prescribed end rotation theta about its axis:
// exact solution kappa1 = theta / L, torque GIT theta / L, no force, nodes at s turned by
// theta s / L. Past pi the nodal rotation vectors wrap (|psi| <= pi) but the element, which
// works with relative rotations of neighbouring nodes, keeps the full angle.
class TwistPastPi : public ::testing::TestWithParam<double> {};

TEST_P(TwistPastPi, UniformTwistExactTorqueAndWrappedRotationVectors) {
  const double theta = GetParam() * std::numbers::pi;
  const double L = 2.0, GIT = 3.0;
  const int ne = 12;
  model::ModelDefinition d = bench_models::cantilever(L, ne, 2, 1e4, 1e4, 5.0);
  d.beams[0].section.GIT = GIT;
  d.prescribed.push_back(prescribe("cantilever", 3, theta));
  d.solver.load_steps = 8;
  d.solver.residual_tolerance = 1e-10;
  const model::BeamModel m(d);
  const solve::StaticSolution sol = bench_models::solve(d);
  const double tol = 1e-9;
  // Reaction torque at the clamp: -GIT theta / L about x (the support holds the beam back),
  // and the prescribed end carries +GIT theta / L.
  ASSERT_EQ(sol.result.reactions.size(), 2u);
  for (const model::Reaction& r : sol.result.reactions) {
    const double expected = (r.node == 0 ? -1.0 : 1.0) * GIT * theta / L;
    EXPECT_NEAR(r.moment.x(), expected, tol * GIT * theta / L) << "node " << r.node;
    EXPECT_LT(r.force.norm(), tol * GIT * theta / L) << "node " << r.node;
  }
  const auto& X = m.reference_positions();
  for (int a = 0; a < m.num_nodes(); ++a) {
    const double s = X[a].x();
    const Eigen::Matrix3d expected = so3::exp<double>(Eigen::Vector3d(theta * s / L, 0, 0));
    const Eigen::Matrix3d R = sol.state.q[a].toRotationMatrix();
    EXPECT_LT((R - expected).norm(), 1e-9) << "node " << a << " s = " << s;
    EXPECT_LT((sol.state.x[a] - X[a]).norm(), 1e-9) << "node " << a;
    const Eigen::Vector3d psi = so3::log(R);
    EXPECT_LE(psi.norm(), std::numbers::pi + 1e-12) << "node " << a;
    EXPECT_TRUE(psi.allFinite());
  }
  // The energy is the twist energy GIT theta^2 / (2 L): the full angle, not the wrapped one.
  EXPECT_NEAR(sol.result.steps.back().energy, 0.5 * GIT * theta * theta / L,
              1e-9 * GIT * theta * theta / L);
}

INSTANTIATE_TEST_SUITE_P(Hardening, TwistPastPi, ::testing::Values(1.5, 3.0));

namespace {
struct SectionRun {
  int code;
  std::string out, err;
};
SectionRun run_section(const std::string& name, const std::string& text) {
  const std::string file = write_temp(name, text);
  std::ostringstream out, err;
  const int c = app::run_section_command(file, true, "", out, err);
  return {c, out.str(), err.str()};
}
bool all_finite(const nlohmann::json& j) {
  if (j.is_number()) return std::isfinite(j.get<double>());
  if (j.is_null()) return false;  // nlohmann writes NaN/inf as null
  if (j.is_array() || j.is_object()) {
    for (const auto& v : j) {
      if (!all_finite(v)) return false;
    }
  }
  return true;
}
}  // namespace

TEST(SingularLaws, OverlappingAndCoincidentSectionsAreFiniteWithRegularization) {
  // Lennard-Jones and van der Waals (x^-6) at full overlap (R21 = 0, same orientation:
  // every molecule of one section coincides with one of the other) and partial overlap.
  const std::vector<std::pair<std::string, std::string>> laws = {
      {"lj", "law: {type: lennard_jones, epsilon: 0.1, sigma: 0.2, x_reg: 0.05}\n"},
      {"vdw", "law: {type: sum, terms: [{type: power, k: -1, m: 6}, {type: steric, k: 1e-3}],"
              " x_reg: 0.1}\n"}};
  const std::vector<std::string> places = {"R21: [0, 0, 0]\n", "R21: [0, 0.3, 0.1]\nPsi21: [0.2, 0, 0]\n",
                                           "R21: [0, 0, 0]\nPsi21: [3.14159, 0, 0]\n"};
  for (const auto& [name, law] : laws) {
    for (std::size_t i = 0; i < places.size(); ++i) {
      const SectionRun r = run_section(name + std::to_string(i) + ".yaml",
                                   "section1: {shape: circle, radius: 0.5}\n"
                                   "section2: {shape: circle, radius: 0.5}\n" +
                                       law + places[i] + "resolution: 4\n");
      ASSERT_EQ(r.code, 0) << name << " " << places[i] << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_TRUE(all_finite(j)) << name << " " << places[i] << r.out;
      // Full overlap with equal orientation: by symmetry no net force, up to the round-off
      // of sums whose terms are of the size of the energy over the radius (pi is 4e6 for
      // lj and 6e8 for vdw here; the molecular kernel of issue 16.1 leaves 1.4e-8 = 1e-17
      // of that where the old loop left less; a broken symmetry gives O(pi / R)).
      if (i == 0) {
        const double scale = std::abs(j["pi"].get<double>()) / 0.5;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["F2"][c].get<double>(), 0.0, 1e-14 * scale);
      }
    }
  }
}

TEST(SingularLaws, UnregularizedCoincidentMoleculesAreACleanErrorNamingThePair) {
  const SectionRun r = run_section("lj_noreg.yaml",
                               "section1: {shape: circle, radius: 0.5}\n"
                               "section2: {shape: circle, radius: 0.5}\n"
                               "law: {type: lennard_jones, epsilon: 0.1, sigma: 0.2}\n"
                               "R21: [0, 0, 0]\nresolution: 3\n");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("section1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("section2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("x_reg"), std::string::npos) << r.err;
}
