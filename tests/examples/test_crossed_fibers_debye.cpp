// Issue 4, example 3: two fibres crossing at 90 (or 60) degrees at a small separation, both
// clamped at their ends, repelling by screened electrostatics (Debye-Hueckel molecule law
// Phi = k exp(-x/lambda)/x integrated over both sections, eq. 23: the molecular SSIP with its
// full dependence on the relative rotation Psi21). Static equilibrium by Newton; reported:
// the twist (rotation about the fibre axis) and the deflection at the crossing.
//
// Circular sections: the SSIP does not change when a section turns about its own axis, so
// the interaction exerts no torque about the axis and the fibres do not twist at the
// crossing (to round-off). At 90 degrees the polar cross-section rule keeps the mirror
// symmetries of the crossing and there is no twist anywhere; at 60 degrees the rule's
// anisotropy leaves a torque that falls with the order, and a twist of 1e-3 degrees away
// from the crossing remains that is geometric (bending in two planes, second order in the
// deflection). An ellipse of the same area and charge whose major axis is inclined by 45
// degrees to the plane of the crossing is turned toward that plane (the repelling charges
// move apart): a twist of -0.63 degrees, converged in cross-section resolution, Gauss
// points and mesh. The same ellipse aligned with the plane (0 degrees) does not twist, by
// symmetry.
//
// Geometry: fibre A along x at z = -h/2, fibre B at angle `crossing` in the xy plane at
// z = +h/2, length L = 1 each, centred on the crossing; h = 0.3; ellipse a = 0.1 (along
// e2), b = 0.05, circle of the same area R = sqrt(a b); lambda = 0.1, k = 8000, density 1;
// E = 1e4, nu = 0.3; 8 quadratic elements per fibre. The example files
// examples/crossed_fibers_debye/{circle,ellipse}.yaml are these models.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/couplings.hpp"
#include "model/interactions.hpp"
#include "so3/so3.hpp"
#include "solve/static_solver.hpp"

namespace {

using namespace sectio;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
constexpr double deg = std::numbers::pi / 180.0;

struct Crossing {
  bool ellipse = true;
  double inclination_deg = 45;  // major axis e2 from the crossing plane, about the fibre axis
  double crossing_deg = 90;
  int elements = 8;
  int resolution = 3;
  int points = 3;
  double k = 8000;  // Debye prefactor
};

model::ModelDefinition crossed_fibres(const Crossing& c) {
  const double L = 1, h = 0.3, a = 0.1, b = 0.05, lambda = 0.1, k = c.k;
  model::ModelDefinition d;
  d.title = "crossed fibres";
  auto add = [&](const std::string& name, const Vec3& dir, double z) {
    model::BeamDefinition bd;
    bd.name = name;
    bd.geometry.kind = model::GeometryDefinition::Kind::Line;
    bd.geometry.start = -0.5 * L * dir + Vec3(0, 0, z);
    bd.geometry.end = 0.5 * L * dir + Vec3(0, 0, z);
    const Vec3 n = Vec3::UnitZ().cross(dir).normalized();  // in the crossing plane
    bd.geometry.e2 =
        std::cos(c.inclination_deg * deg) * n + std::sin(c.inclination_deg * deg) * Vec3::UnitZ();
    if (c.ellipse) {
      bd.section.kind = model::SectionDefinition::Kind::Ellipse;
      bd.section.a = a;
      bd.section.b = b;
    } else {
      bd.section.kind = model::SectionDefinition::Kind::Circle;
      bd.section.radius = std::sqrt(a * b);
    }
    bd.section.youngs_modulus = 1e4;
    bd.section.poisson_ratio = 0.3;
    bd.elements = c.elements;
    bd.order = 2;
    d.beams.push_back(bd);
    for (auto at : {model::NodeRef::Kind::Start, model::NodeRef::Kind::End})  // clamped
      d.supports.push_back(
          {.at = {.beam = name, .kind = at, .where = {}}, .fixed = {1, 1, 1, 1, 1, 1}});
  };
  add("A", Vec3::UnitX(), -0.5 * h);
  add("B", Vec3(std::cos(c.crossing_deg * deg), std::sin(c.crossing_deg * deg), 0), 0.5 * h);
  model::InteractionDefinition id;
  id.name = "debye";
  id.beam_a = "A";
  id.beam_b = "B";
  id.ssip.kind = potential::SsipDefinition::Kind::Quadrature;
  id.ssip.potential = potential::MoleculePotential::debye(k, lambda);
  id.ssip.resolution = c.resolution;
  id.points = c.points;
  id.segments = 1;
  d.interactions.push_back(id);
  d.solver.load_steps = 1;
  d.solver.residual_tolerance = 1e-10;
  return d;
}

struct Response {
  double twist_deg[2] = {0, 0};  // rotation about the fibre axis at the crossing, A and B
  double max_twist_deg = 0;      // largest |twist| over all nodes of both fibres
  Vec3 u[2];                     // displacement at the crossing
  double energy = 0;             // interaction energy at equilibrium
  // largest |m . g1| and |m| per unit length over A's sample points, reference state
  double axial_torque = 0, moment = 0;
  int iterations = 0;
  double seconds = 0;
};

Response solve(const model::ModelDefinition& d) {
  const auto t0 = std::chrono::steady_clock::now();
  const model::BeamModel m(d);
  std::ostringstream log;
  const auto sol = solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log);
  if (sol.result.status != "converged") throw std::runtime_error(log.str());
  Response r;
  for (int b = 0; b < 2; ++b) {
    const auto& part = m.beams()[b];
    const int mid = part.first_node + part.num_nodes / 2;  // the crossing (even element count)
    const Mat3 L0 = m.reference_rotations()[mid].toRotationMatrix();
    const Mat3 L1 = sol.state.q[mid].toRotationMatrix();
    r.twist_deg[b] = so3::log<double>(Mat3(L0.transpose() * L1))(0) / deg;  // material e1
    r.u[b] = sol.state.x[mid] - m.reference_positions()[mid];
    for (int n = part.first_node; n < part.first_node + part.num_nodes; ++n) {
      const Mat3 Q = m.reference_rotations()[n].toRotationMatrix().transpose() *
                     sol.state.q[n].toRotationMatrix();
      r.max_twist_deg = std::max(r.max_twist_deg, std::abs(so3::log<double>(Q)(0)) / deg);
    }
  }
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  m.interaction_output(sol.state, ir, cr);
  r.energy = ir.at(0).energy;
  // Torque per unit length about the axis of fibre A (g1 = x) in the reference state.
  m.interaction_output(m.reference_state(), ir, cr);
  for (std::size_t i = 0; i < ir[0].points.size(); ++i) {
    if (ir[0].beams[i] != "A") continue;
    r.axial_torque = std::max(r.axial_torque, std::abs(ir[0].moments[i].x()));
    r.moment = std::max(r.moment, ir[0].moments[i].norm());
  }
  r.iterations = sol.result.steps.back().iterations;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void print(const char* what, const Response& r) {
  std::printf(
      "  %-34s twist A %+.6e deg, B %+.6e deg (max %.1e); u_A (%+.4e %+.4e %+.4e); "
      "energy %.6e; axial torque/|m| %.1e; %d iterations, %.1f s\n",
      what, r.twist_deg[0], r.twist_deg[1], r.max_twist_deg, r.u[0].x(), r.u[0].y(), r.u[0].z(),
      r.energy, r.axial_torque / r.moment, r.iterations, r.seconds);
}

// Largest |m . e1| / |m| of the interaction moment per unit length on fibre A in the
// reference state (no solve).
double reference_torque_ratio(const Crossing& c) {
  const model::BeamModel m(crossed_fibres(c));
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  m.interaction_output(m.reference_state(), ir, cr);
  double t = 0, mm = 0;
  for (std::size_t i = 0; i < ir[0].points.size(); ++i)
    if (ir[0].beams[i] == "A") {
      t = std::max(t, std::abs(ir[0].moments[i].x()));
      mm = std::max(mm, ir[0].moments[i].norm());
    }
  return t / mm;
}

TEST(CrossedFibersDebye, CircularSectionsDoNotTwist) {
  for (double crossing : {90.0, 60.0}) {
    Crossing c;
    c.ellipse = false;
    c.inclination_deg = 0;
    c.crossing_deg = crossing;
    const Response r = solve(crossed_fibres(c));
    print(crossing == 90 ? "circle, 90 deg crossing:" : "circle, 60 deg crossing:", r);
    EXPECT_LT(std::abs(r.twist_deg[0]), 1e-10);
    EXPECT_LT(std::abs(r.twist_deg[1]), 1e-10);
    // repelled: A pushed down, B up, by the same amount (symmetry of the crossing)
    EXPECT_LT(r.u[0].z(), -0.01);
    EXPECT_NEAR(r.u[1].z(), -r.u[0].z(), 1e-10);
    if (crossing == 90) {
      // the polar rule shares the mirror symmetries of this crossing: no torque at all
      EXPECT_LT(r.axial_torque, 1e-12 * r.moment);
      EXPECT_LT(r.max_twist_deg, 1e-10);
    } else {
      // at 60 degrees only the quadrature's own anisotropy (2n + 2 angles) gives a torque,
      // falling with the resolution, and with it the (tiny) twist away from the crossing
      EXPECT_LT(r.axial_torque, 1e-3 * r.moment);
      EXPECT_LT(r.max_twist_deg, 2e-3);
      double previous = r.axial_torque / r.moment;
      for (int n : {4, 6}) {
        c.resolution = n;
        const double t = reference_torque_ratio(c);
        std::printf("  circle, 60 deg, resolution %d: axial torque/|m| %.1e\n", n, t);
        EXPECT_LT(t, 0.1 * previous) << n;
        previous = t;
      }
      c.resolution = 4;
      const Response r4 = solve(crossed_fibres(c));
      print("circle, 60 deg crossing, n = 4:", r4);
      EXPECT_NEAR(r4.max_twist_deg / r.max_twist_deg, 1.0, 1e-3);
      // ... so the remaining twist is geometric (biaxial bending of the 60 degree crossing),
      // second order in the deflection: halving k scales it by the square of the deflection
      c.k *= 0.5;
      const Response rh = solve(crossed_fibres(c));
      print("circle, 60 deg crossing, k/2:", rh);
      const double deflection_ratio = rh.u[0].z() / r4.u[0].z();
      EXPECT_NEAR(rh.max_twist_deg / r4.max_twist_deg / (deflection_ratio * deflection_ratio), 1.0,
                  0.03);
    }
  }
}

TEST(CrossedFibersDebye, InclinedEllipseTwistsConverged) {
  const Crossing base;  // ellipse at 45 degrees, 90 degree crossing, 8 elements, n = 3, 3 points
  const Response r = solve(crossed_fibres(base));
  print("ellipse 45 deg, n = 3, 3 points:", r);
  // turned toward the crossing plane (negative about +x for A), clearly non-zero
  EXPECT_LT(r.twist_deg[0], -0.6);
  EXPECT_GT(r.twist_deg[0], -0.66);
  EXPECT_NEAR(r.twist_deg[1], r.twist_deg[0], 1e-8);  // A and B are images of each other
  EXPECT_GT(r.axial_torque, 0.1 * r.moment);
  EXPECT_LT(r.u[0].z(), -0.01);
  // the inclined principal axes bend A sideways as well
  EXPECT_GT(std::abs(r.u[0].y()), 0.005);
  Crossing finer = base;
  finer.resolution = 4;
  const Response rn = solve(crossed_fibres(finer));
  print("ellipse 45 deg, n = 4:", rn);
  EXPECT_NEAR(rn.twist_deg[0] / r.twist_deg[0], 1.0, 1e-4);
  finer = base;
  finer.points = 4;
  const Response rp = solve(crossed_fibres(finer));
  print("ellipse 45 deg, 4 points:", rp);
  EXPECT_NEAR(rp.twist_deg[0] / r.twist_deg[0], 1.0, 1e-5);
  Crossing coarser = base;
  coarser.elements = 4;
  const Response re = solve(crossed_fibres(coarser));
  print("ellipse 45 deg, 4 elements:", re);
  EXPECT_NEAR(re.twist_deg[0] / r.twist_deg[0], 1.0, 2e-3);  // 8 -> 16: 3e-5 (README)
  EXPECT_NEAR(re.u[0].z() / r.u[0].z(), 1.0, 2e-3);
}

TEST(CrossedFibersDebye, AlignedEllipseAndSixtyDegreeCrossing) {
  Crossing c;
  c.inclination_deg = 0;  // major axis in the crossing plane: no torque by symmetry
  const Response r0 = solve(crossed_fibres(c));
  print("ellipse 0 deg:", r0);
  EXPECT_LT(std::abs(r0.twist_deg[0]), 1e-10);
  EXPECT_LT(std::abs(r0.u[0].y()), 1e-10);
  c.inclination_deg = 45;
  c.crossing_deg = 60;
  const Response r60 = solve(crossed_fibres(c));
  print("ellipse 45 deg, 60 deg crossing:", r60);
  EXPECT_LT(r60.twist_deg[0], -0.6);
  EXPECT_NEAR(r60.twist_deg[1], r60.twist_deg[0], 1e-8);
}

TEST(CrossedFibersDebye, ExampleFilesAreTheseModels) {
  for (bool ellipse : {false, true}) {
    Crossing c;
    c.ellipse = ellipse;
    c.inclination_deg = ellipse ? 45 : 0;
    const model::BeamModel m(crossed_fibres(c));
    const model::BeamModel f(io::read_model_file(std::string(SECTIO_SOURCE_DIR) +
                                                 "/examples/crossed_fibers_debye/" +
                                                 (ellipse ? "ellipse.yaml" : "circle.yaml")));
    ASSERT_EQ(f.num_dofs(), m.num_dofs());
    std::vector<model::InteractionRecord> a, b;
    std::vector<model::CouplingRecord> cr;
    m.interaction_output(m.reference_state(), a, cr);
    f.interaction_output(f.reference_state(), b, cr);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_NEAR(b[0].energy, a[0].energy, 1e-12 * a[0].energy);
    for (int n = 0; n < m.num_nodes(); ++n)
      EXPECT_LT((f.reference_rotations()[n].toRotationMatrix() -
                 m.reference_rotations()[n].toRotationMatrix())
                    .norm(),
                1e-12);
  }
}

}  // namespace
