// Interactions and couplings in the assembled finite element model: the global tangent
// (elements + SSIP interactions between beams + range-limited self interaction + penalty
// and Lagrange couplings, including the saddle-point rows) is the derivative of the
// assembled residual; penalty couplings approach the Lagrange solution as eps grows, and
// the Lagrange constraint holds to solver precision; a right-angle elbow joined by a
// six-dof coupling matches the same structure meshed as one continuous bent beam.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/couplings.hpp"
#include "model/interactions.hpp"
#include "model_builders.hpp"
#include "solve/static_solver.hpp"

namespace {
using namespace sectio;
using model::CouplingDefinition;
using model::InteractionDefinition;
using model::SectionRef;

model::BeamDefinition line_beam(const std::string& name, Eigen::Vector3d a, Eigen::Vector3d b,
                                int elements, int order) {
  model::BeamDefinition d;
  d.name = name;
  d.geometry.kind = model::GeometryDefinition::Kind::Line;
  d.geometry.start = a;
  d.geometry.end = b;
  d.section.kind = model::SectionDefinition::Kind::Circle;
  d.section.radius = 0.05;
  d.section.youngs_modulus = 1e4;
  d.section.poisson_ratio = 0.3;
  d.elements = elements;
  d.order = order;
  return d;
}

SectionRef at(const std::string& beam, SectionRef::Kind k, double s = 0, int node = 0) {
  SectionRef r;
  r.beam = beam;
  r.kind = k;
  r.s = s;
  r.node = node;
  return r;
}

Eigen::MatrixXd dense_tangent(const model::BeamModel& m, const model::NodalState& s,
                              Eigen::VectorXd& f) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m.num_dofs(), m.num_dofs());
  model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& ke) {
    for (std::size_t a = 0; a < dofs.size(); ++a)
      for (std::size_t b = 0; b < dofs.size(); ++b) k(dofs[a], dofs[b]) += ke(a, b);
  };
  m.assemble_internal(s, f, &insert);
  return k;
}

double fd_error(const model::BeamModel& m, const model::NodalState& s) {
  Eigen::VectorXd f0;
  const Eigen::MatrixXd k = dense_tangent(m, s, f0);
  const double h = 1e-6;
  double worst = 0;
  for (int j = 0; j < m.num_dofs(); ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(m.num_dofs());
    e(j) = h;
    model::NodalState sp = s, sm = s;
    model::BeamModel::update(sp, e);
    model::BeamModel::update(sm, -e);
    Eigen::VectorXd fp, fm;
    m.assemble_internal(sp, fp, nullptr);
    m.assemble_internal(sm, fm, nullptr);
    worst = std::max(worst, ((fp - fm) / (2 * h) - k.col(j)).cwiseAbs().maxCoeff());
  }
  return worst / k.cwiseAbs().maxCoeff();
}

model::ModelDefinition interacting_model() {
  model::ModelDefinition d;
  d.beams.push_back(line_beam("a", {0, 0, 0}, {1, 0, 0}, 3, 2));
  d.beams.push_back(line_beam("b", {0.5, -0.5, 0.2}, {0.5, 0.5, 0.2}, 2, 1));
  model::BeamDefinition rod = line_beam("rod", {0, 1, 0}, {1, 1, 0}, 4, 1);
  rod.internal_elasticity = false;
  d.beams.push_back(rod);
  InteractionDefinition vdw;
  vdw.name = "vdw";
  vdw.pairs = InteractionDefinition::Pairs::Between;
  vdw.beam_a = "a";
  vdw.beam_b = "b";
  vdw.ssip.kind = potential::SsipDefinition::Kind::LargeSeparation;
  vdw.ssip.potential = potential::MoleculePotential::power(-1e-3, 6.0);
  vdw.points = 3;
  vdw.segments = 2;
  d.interactions.push_back(vdw);
  InteractionDefinition inner;
  inner.name = "inner";
  inner.pairs = InteractionDefinition::Pairs::Within;
  inner.beam_a = "rod";
  inner.range = 0.1;
  inner.elastic_limit = true;
  inner.reference_offset = true;
  inner.points = 3;
  d.interactions.push_back(inner);
  InteractionDefinition self;
  self.name = "self";
  self.pairs = InteractionDefinition::Pairs::Within;
  self.beam_a = "a";
  self.exclusion = 0.3;
  self.ssip.kind = potential::SsipDefinition::Kind::LargeSeparation;
  self.ssip.potential = potential::MoleculePotential::power(-1e-3, 6.0);
  self.points = 3;
  d.interactions.push_back(self);
  CouplingDefinition pen;
  pen.name = "pen";
  pen.a = at("a", SectionRef::Kind::Arclength, 0.37);
  pen.b = at("b", SectionRef::Kind::Start);
  pen.method = CouplingDefinition::Method::Penalty;
  pen.eps_r = 10;
  pen.eps_psi = 3;
  pen.components = {true, false, true, true, true, false};
  d.couplings.push_back(pen);
  CouplingDefinition lag;
  lag.name = "lag";
  lag.a = at("b", SectionRef::Kind::End);
  lag.b = at("rod", SectionRef::Kind::Arclength, 0.61);
  lag.method = CouplingDefinition::Method::Lagrange;
  lag.components = {true, true, true, false, true, true};
  d.couplings.push_back(lag);
  CouplingDefinition fix;
  fix.name = "fix";
  fix.a = at("a", SectionRef::Kind::Start);
  fix.method = CouplingDefinition::Method::Lagrange;
  d.couplings.push_back(fix);
  CouplingDefinition given;  // penalty to a given frame with a given offset
  given.name = "given";
  given.a = at("a", SectionRef::Kind::Node, 0, 3);
  given.frame_position = Eigen::Vector3d(0.4, 0.1, -0.1);
  given.frame_rotation = Eigen::Vector3d(0.2, -0.4, 0.9);
  given.R0 = Eigen::Vector3d(0.1, 0.0, 0.05);
  given.Psi0 = Eigen::Vector3d(0.0, 0.3, 0.1);
  given.eps_r = 2;
  given.eps_psi = 1;
  d.couplings.push_back(given);
  return d;
}

TEST(InteractionModel, GlobalTangentWithInteractionsAndCouplingsMatchesFiniteDifferences) {
  const model::ModelDefinition d = interacting_model();
  model::BeamModel m(d);
  EXPECT_EQ(m.num_multipliers(), 5 + 6);
  model::NodalState s = m.reference_state();
  std::srand(5);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  Eigen::VectorXd dx(m.num_dofs());
  for (int i = 0; i < dx.size(); ++i) dx(i) = (i < m.num_nodal_dofs() ? 0.05 : 0.3) * rnd();
  model::BeamModel::update(s, dx);
  EXPECT_LT(fd_error(m, s), 2e-7);
  // All parts contribute: energies and outputs are non-trivial.
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  m.interaction_output(s, ir, cr);
  ASSERT_EQ(ir.size(), 3u);
  EXPECT_LT(ir[0].energy, 0.0);  // attraction
  EXPECT_GT(ir[1].energy, 0.0);  // deformed rod
  EXPECT_LT(ir[2].energy, 0.0);  // self attraction beyond the exclusion
  EXPECT_GT(ir[0].section_pairs, 0);
  ASSERT_EQ(cr.size(), 4u);
  EXPECT_GT(cr[0].energy, 0.0);
  EXPECT_GT(cr[1].gap.norm(), 0.0);
}

TEST(InteractionModel, InteractionEnergyIsObjective) {
  const model::ModelDefinition d = interacting_model();
  model::BeamModel m(d);
  model::NodalState s = m.reference_state();
  std::srand(9);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  Eigen::VectorXd dx(m.num_dofs());
  for (int i = 0; i < dx.size(); ++i) dx(i) = 0.05 * rnd();
  model::BeamModel::update(s, dx);
  const Eigen::Quaterniond Q(Eigen::AngleAxisd(1.3, Eigen::Vector3d(0.2, -0.5, 1).normalized()));
  model::NodalState r = s;
  for (std::size_t n = 0; n < s.x.size(); ++n) {
    r.x[n] = Q * s.x[n] + Eigen::Vector3d(1, 2, -3);
    r.q[n] = Q * s.q[n];
  }
  std::vector<model::InteractionRecord> i0, i1;
  std::vector<model::CouplingRecord> c0, c1;
  m.interaction_output(s, i0, c0);
  m.interaction_output(r, i1, c1);
  for (std::size_t k = 0; k < i0.size(); ++k)
    EXPECT_NEAR(i1[k].energy, i0[k].energy, 1e-11 * std::abs(i0[k].energy)) << i0[k].name;
  // Coupling "pen" connects two beams: its energy and gap are objective.
  EXPECT_NEAR(c1[0].energy, c0[0].energy, 1e-11 * c0[0].energy);
  ASSERT_EQ(i0.size(), 3u);
  EXPECT_LE((c1[0].gap - c0[0].gap).norm(), 1e-12);
}

// Example 4 of the issue: two beams at a right angle joined by a six-dof coupling, loaded
// out of plane at the tip, against one continuous polyline beam with the corner node.
model::ModelDefinition elbow(CouplingDefinition::Method method, double eps, int elements = 8) {
  model::ModelDefinition d;
  d.beams.push_back(line_beam("arm1", {0, 0, 0}, {1, 0, 0}, elements, 2));
  d.beams.push_back(line_beam("arm2", {1, 0, 0}, {1, 1, 0}, elements, 2));
  model::SupportDefinition s;
  s.at.beam = "arm1";
  s.at.kind = model::NodeRef::Kind::Start;
  s.fixed.fill(true);
  d.supports.push_back(s);
  CouplingDefinition c;
  c.name = "joint";
  c.a = at("arm1", SectionRef::Kind::End);
  c.b = at("arm2", SectionRef::Kind::Start);
  c.method = method;
  c.eps_r = eps;
  c.eps_psi = eps;
  d.couplings.push_back(c);
  model::NodalLoadDefinition l;
  l.at.beam = "arm2";
  l.at.kind = model::NodeRef::Kind::End;
  l.force = {0, 0, 0.02};
  d.nodal_loads.push_back(l);
  d.solver.load_steps = 4;
  d.solver.residual_tolerance = 1e-10;
  return d;
}

// The corner node carries one triad (that of the first arm), so the first element of the
// second arm holds a quarter turn of its reference triad: stress free, but a different
// discretization near the corner, which converges to the same solution under refinement.
model::ModelDefinition elbow_continuous(int elements_per_arm = 8) {
  model::ModelDefinition d;
  model::BeamDefinition b = line_beam("bent", {0, 0, 0}, {0, 0, 0}, 2 * elements_per_arm, 2);
  b.geometry.kind = model::GeometryDefinition::Kind::Polyline;
  b.geometry.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  d.beams.push_back(b);
  model::SupportDefinition s;
  s.at.beam = "bent";
  s.at.kind = model::NodeRef::Kind::Start;
  s.fixed.fill(true);
  d.supports.push_back(s);
  model::NodalLoadDefinition l;
  l.at.beam = "bent";
  l.at.kind = model::NodeRef::Kind::End;
  l.force = {0, 0, 0.02};
  d.nodal_loads.push_back(l);
  d.solver.load_steps = 4;
  d.solver.residual_tolerance = 1e-10;
  return d;
}

// The loaded tip is the last node of the model in both meshes.
Eigen::Vector3d tip(const solve::StaticSolution& s, const std::string&) { return s.state.x.back(); }

TEST(InteractionModel, ElbowCouplingMatchesContinuousBentBeam) {
  // Difference between the joined and the continuous model under mesh refinement.
  std::vector<double> diff;
  Eigen::Vector3d ref, xl;
  solve::StaticSolution lag;
  for (int n : {4, 8, 16}) {
    ref = tip(bench_models::solve(elbow_continuous(n)), "bent");
    lag = bench_models::solve(elbow(CouplingDefinition::Method::Lagrange, 0, n));
    xl = tip(lag, "arm2");
    diff.push_back((xl - ref).norm() / ref.norm());
  }
  std::cout << "elbow: |x_joined - x_continuous| / |x| for 4, 8, 16 elements per arm: " << diff[0]
            << " " << diff[1] << " " << diff[2] << "\n";
  EXPECT_GT(ref.z(), 0.2);  // large out-of-plane deflection (bending and torsion of arm1)
  EXPECT_LT(diff[1], 0.6 * diff[0]);
  EXPECT_LT(diff[2], 0.6 * diff[1]);
  EXPECT_LT(diff[2], 2e-3) << xl.transpose() << " vs " << ref.transpose();
  // The constraint holds to solver precision.
  model::BeamModel m(elbow(CouplingDefinition::Method::Lagrange, 0, 16));
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  m.interaction_output(lag.state, ir, cr);
  EXPECT_LE(cr[0].gap.norm(), 1e-12);
  // The joint transmits the tip load.
  EXPECT_NEAR(std::abs(cr[0].force.z()), 0.02, 1e-9);
  // Penalty approaches the Lagrange result as eps grows, error ~ 1/eps.
  double last = INFINITY;
  for (double eps : {1e2, 1e4, 1e6}) {
    const auto pen = bench_models::solve(elbow(CouplingDefinition::Method::Penalty, eps, 16));
    const double err = (tip(pen, "arm2") - xl).norm() / xl.norm();
    std::cout << "elbow: penalty eps " << eps << " relative tip difference to Lagrange " << err << "\n";
    EXPECT_LT(err, 0.5 * last) << "eps " << eps;
    last = err;
  }
  EXPECT_LT(last, 1e-4);
}

// The runnable files in examples/elbow/ are the models checked above.
TEST(InteractionModel, ElbowExampleFilesAreTheCheckedModels) {
  const std::string dir = std::string(SECTIO_SOURCE_DIR) + "/examples/elbow/";
  const auto lag_file = bench_models::solve(io::read_model_file(dir + "elbow_lagrange.yaml"));
  const auto lag_code = bench_models::solve(elbow(CouplingDefinition::Method::Lagrange, 0, 16));
  EXPECT_LE((tip(lag_file, "") - tip(lag_code, "")).norm(), 1e-12);
  const auto pen_file = bench_models::solve(io::read_model_file(dir + "elbow_penalty.yaml"));
  const auto pen_code = bench_models::solve(elbow(CouplingDefinition::Method::Penalty, 1e6, 16));
  EXPECT_LE((tip(pen_file, "") - tip(pen_code, "")).norm(), 1e-12);
  const auto cont_file = bench_models::solve(io::read_model_file(dir + "elbow_continuous.yaml"));
  const auto cont_code = bench_models::solve(elbow_continuous(16));
  EXPECT_LE((tip(cont_file, "") - tip(cont_code, "")).norm(), 1e-12);
}

}  // namespace
