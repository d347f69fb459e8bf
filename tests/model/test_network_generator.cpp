// sectio generate network (issue 5): random fibre networks from a seed. Checks: the same
// seed gives the same file bit for bit, another seed another network; the grid's close
// pairs equal the brute-force pairs; every cross-link joins sections closer than d_link and
// every pair of fibres closer than d_link is linked; no two fibres closer than d_min; the
// drawn orientations have the statistics of their distribution; the written file reads back
// to the same definition; small networks solve in tension and shear with the work of the
// grips equal to the stored energy; bad parameters are refused with the option's name.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/network_generator.hpp"
#include "solve/static_solver.hpp"

namespace {

using namespace sectio;
using model::NetworkParameters;
using Vec3 = Eigen::Vector3d;

// The crosslinked example's scale (examples/crosslinked_network): 36 fibres of 0.6 in a
// 1 x 1 x 0.1 slab, radius 0.005, element length 0.1.
NetworkParameters small_network(std::uint64_t seed) {
  NetworkParameters p;
  p.fibres = 36;
  p.seed = seed;
  return p;
}

model::Segment segment_of(const model::BeamDefinition& b) {
  return {b.geometry.start, b.geometry.end};
}

Vec3 point_at(const model::BeamDefinition& b, double s) {
  const Vec3 d = b.geometry.end - b.geometry.start;
  return b.geometry.start + s / d.norm() * d;
}

TEST(NetworkGenerator, SameSeedSameBytesOtherSeedOtherNetwork) {
  for (auto o : {NetworkParameters::Orientation::Planar, NetworkParameters::Orientation::Random}) {
    NetworkParameters p = small_network(3);
    p.orientation = o;
    p.fibres = 120;
    if (o == NetworkParameters::Orientation::Random) p.box = Vec3(0.8, 0.8, 0.8), p.fibres = 300;
    const std::string a = model::network_yaml(p), b = model::network_yaml(p);
    EXPECT_EQ(a, b);
    p.seed = 4;
    const std::string c = model::network_yaml(p);
    EXPECT_NE(a, c);
    // not only the title: the geometry differs
    const auto da = io::read_model_string(a, "a.yaml"), dc = io::read_model_string(c, "c.yaml");
    EXPECT_NE(da.beams[0].geometry.start, dc.beams[0].geometry.start);
  }
}

// The uniform grid against all pairs, for random segments of mixed lengths in a cube, at
// several distances and cell sizes (a cell smaller than the segments, larger, and default).
TEST(NetworkGenerator, GridPairsEqualBruteForcePairs) {
  NetworkParameters p;
  p.fibres = 200;
  p.orientation = NetworkParameters::Orientation::Random;
  p.box = Vec3(1, 1, 1);
  p.fibre_length = 0.5;
  p.min_length = 0.01;
  const std::vector<model::Segment> segs = model::place_fibres(p);
  ASSERT_EQ(segs.size(), 200u);
  for (double dist : {0.02, 0.05, 0.2}) {
    std::set<std::pair<int, int>> brute;
    for (int i = 0; i < 200; ++i)
      for (int j = i + 1; j < 200; ++j)
        if (model::closest_points(segs[i], segs[j]).distance < dist) brute.insert({i, j});
    for (double cell : {0.0, dist, 0.3, 2.0}) {
      const auto pairs = model::close_segment_pairs(segs, dist, cell);
      std::set<std::pair<int, int>> grid;
      for (const auto& q : pairs) {
        EXPECT_LT(q.i, q.j);
        EXPECT_LT(q.distance, dist);
        grid.insert({q.i, q.j});
      }
      EXPECT_EQ(grid.size(), pairs.size()) << "no pair twice";
      EXPECT_EQ(grid, brute) << "distance " << dist << ", cell " << cell;
    }
    std::cout << "  distance " << dist << ": " << brute.size() << " close pairs of 200 segments\n";
  }
}

// Brute force over the generated model: links below d_link, every close pair linked, no
// pair below d_min.
void check_links_and_distances(const NetworkParameters& p, const std::string& what) {
  model::NetworkSummary s;
  const model::ModelDefinition d = model::generate_network(p, &s);
  const NetworkParameters r = model::resolved(p);
  std::map<std::string, int> index;
  for (int k = 0; k < int(d.beams.size()); ++k) index[d.beams[k].name] = k;
  std::set<std::pair<int, int>> linked;
  double worst_link = 0;
  for (const auto& c : d.couplings) {
    const int i = index.at(c.a.beam), j = index.at(c.b->beam);
    const double dist = (point_at(d.beams[i], c.a.s) - point_at(d.beams[j], c.b->s)).norm();
    worst_link = std::max(worst_link, dist);
    EXPECT_LT(dist, r.d_link * (1 + 1e-12)) << what << " " << c.name;
    linked.insert({std::min(i, j), std::max(i, j)});
  }
  double closest = 1e300;
  int close_pairs = 0;
  for (int i = 0; i < int(d.beams.size()); ++i)
    for (int j = i + 1; j < int(d.beams.size()); ++j) {
      const double dist =
          model::closest_points(segment_of(d.beams[i]), segment_of(d.beams[j])).distance;
      closest = std::min(closest, dist);
      EXPECT_GE(dist, r.d_min * (1 - 1e-12)) << what << " " << d.beams[i].name << " "
                                              << d.beams[j].name;
      if (dist < r.d_link * (1 - 1e-9)) {
        ++close_pairs;
        EXPECT_TRUE(linked.count({i, j}))
            << what << ": " << d.beams[i].name << " and " << d.beams[j].name << " at " << dist
            << " < d_link = " << r.d_link << " are not linked";
      }
    }
  std::cout << "  " << what << ": " << s.placed << " placed, " << s.fibres << " kept, "
            << s.cross_links << " links on " << linked.size() << " pairs (" << close_pairs
            << " pairs closer than d_link), closest pair " << closest / r.radius
            << " R, farthest link " << worst_link / r.radius << " R\n";
  EXPECT_GT(s.cross_links, 0);
}

TEST(NetworkGenerator, LinksJoinCloseSectionsAndEveryClosePairIsLinked) {
  NetworkParameters p;
  p.fibres = 200;
  p.seed = 11;
  p.box = Vec3(2, 2, 0.1);
  check_links_and_distances(p, "planar, trimmed");
  p.trim = false;
  check_links_and_distances(p, "planar, untrimmed");
  p.trim = true;
  p.orientation = NetworkParameters::Orientation::Random;
  p.box = Vec3(1.2, 1.2, 1.2);
  p.fibres = 400;
  p.d_link = 0.06;
  check_links_and_distances(p, "random 3D");
  p.orientation = NetworkParameters::Orientation::Aligned;
  p.spread_deg = 20;
  p.box = Vec3(1.2, 0.4, 0.4);
  p.fibres = 200;
  p.d_link = 0;
  check_links_and_distances(p, "aligned 20 deg");
  p.bundle_size = 7;
  p.spread_deg = 45;
  p.fibres = 280;
  p.box = Vec3(1, 0.4, 0.4);
  check_links_and_distances(p, "bundles of 7");
}

// The bundles: parallel fibres at the given spacing, linked along their length.
TEST(NetworkGenerator, BundlesAreParallelAndLinkedAlongTheirLength) {
  NetworkParameters p;
  p.orientation = NetworkParameters::Orientation::Aligned;
  p.bundle_size = 3;
  p.bundle_spacing = 0.02;
  p.fibres = 3;
  p.box = Vec3(0.5, 0.5, 0.5);  // a bundle longer than the box spans it
  p.vdw_law = NetworkParameters::VdwLaw::None;
  model::NetworkSummary s;
  const model::ModelDefinition d = model::generate_network(p, &s);
  ASSERT_EQ(d.beams.size(), 3u);
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const auto c = model::closest_points(segment_of(d.beams[i]), segment_of(d.beams[j]));
      EXPECT_NEAR(c.distance, p.bundle_spacing, 1e-12);  // a triangle of side `spacing`
    }
  // each of the three pairs is linked once per element length along the 0.5 overlap
  const double h_e = p.fibre_length / p.elements;
  EXPECT_EQ(int(d.couplings.size()), 3 * int(std::ceil(0.5 / h_e)));
  EXPECT_EQ(s.clamped, 3);
  EXPECT_EQ(s.gripped, 3);
}

// Mean |t . e_x| of the placed fibres against the exact value of each distribution (a dilute
// box and a tiny min_length, so that no draw is rejected for its direction): isotropic 1/2,
// planar 2/pi, aligned within alpha: (1 + cos alpha) / 2; four standard errors.
TEST(NetworkGenerator, OrientationStatistics) {
  using O = NetworkParameters::Orientation;
  struct Case {
    O o;
    double spread, expected;
  };
  const double a = 30 * std::numbers::pi / 180;
  for (const Case& c : {Case{O::Random, 0, 0.5}, Case{O::Planar, 0, 2 / std::numbers::pi},
                        Case{O::Aligned, 30, 0.5 * (1 + std::cos(a))},
                        Case{O::Aligned, 0, 1.0}}) {
    NetworkParameters p;
    p.orientation = c.o;
    p.spread_deg = c.spread;
    p.fibres = 4000;
    p.box = c.o == O::Planar ? Vec3(30, 30, 1) : Vec3(10, 10, 10);
    p.min_length = 1e-6;
    p.d_min = p.d_link = 0;
    p.seed = 5;
    int draws = 0;
    const auto segs = model::place_fibres(p, &draws);
    double m = 0, m2 = 0;
    for (const auto& s : segs) {
      const double x = std::abs((s.b - s.a).normalized().x());
      m += x;
      m2 += x * x;
    }
    m /= segs.size();
    const double se = std::sqrt(std::max(m2 / segs.size() - m * m, 0.0) / segs.size());
    std::cout << "  orientation " << int(c.o) << " spread " << c.spread << ": mean |t.ex| = " << m
              << " (exact " << c.expected << ", standard error " << se << ", " << draws
              << " draws)\n";
    EXPECT_NEAR(m, c.expected, std::max(4 * se, 1e-12));
    if (c.o == O::Planar)
      for (const auto& s : segs) EXPECT_EQ(s.a.z(), s.b.z());
  }
}

// Field-wise equality of what the generator writes (the reader's source locations aside).
void expect_same(const model::ModelDefinition& f, const model::ModelDefinition& d) {
  EXPECT_EQ(f.title, d.title);
  ASSERT_EQ(f.beams.size(), d.beams.size());
  for (std::size_t k = 0; k < d.beams.size(); ++k) {
    const auto &a = f.beams[k], &b = d.beams[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.geometry.kind, b.geometry.kind);
    EXPECT_EQ(a.geometry.start, b.geometry.start) << b.name;
    EXPECT_EQ(a.geometry.end, b.geometry.end) << b.name;
    EXPECT_EQ(a.geometry.e2, b.geometry.e2);
    EXPECT_EQ(a.elements, b.elements);
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.section.kind, b.section.kind);
    EXPECT_EQ(a.section.radius, b.section.radius);
    EXPECT_EQ(a.section.youngs_modulus, b.section.youngs_modulus);
    EXPECT_EQ(a.section.poisson_ratio, b.section.poisson_ratio);
    EXPECT_EQ(a.section.shear_factor, b.section.shear_factor);
  }
  ASSERT_EQ(f.supports.size(), d.supports.size());
  for (std::size_t k = 0; k < d.supports.size(); ++k) {
    EXPECT_EQ(f.supports[k].at.beam, d.supports[k].at.beam);
    EXPECT_EQ(f.supports[k].at.kind, d.supports[k].at.kind);
    EXPECT_EQ(f.supports[k].fixed, d.supports[k].fixed);
  }
  ASSERT_EQ(f.prescribed.size(), d.prescribed.size());
  for (std::size_t k = 0; k < d.prescribed.size(); ++k) {
    EXPECT_EQ(f.prescribed[k].at.beam, d.prescribed[k].at.beam);
    EXPECT_EQ(f.prescribed[k].at.kind, d.prescribed[k].at.kind);
    EXPECT_EQ(f.prescribed[k].dof, d.prescribed[k].dof);
    EXPECT_EQ(f.prescribed[k].value, d.prescribed[k].value);
  }
  ASSERT_EQ(f.couplings.size(), d.couplings.size());
  for (std::size_t k = 0; k < d.couplings.size(); ++k) {
    const auto &a = f.couplings[k], &b = d.couplings[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.a.beam, b.a.beam);
    EXPECT_EQ(a.a.kind, b.a.kind);
    EXPECT_EQ(a.a.s, b.a.s) << b.name;  // bit for bit: written with all its digits
    ASSERT_TRUE(a.b.has_value());
    EXPECT_EQ(a.b->beam, b.b->beam);
    EXPECT_EQ(a.b->s, b.b->s) << b.name;
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.eps_r, b.eps_r);
    EXPECT_EQ(a.eps_psi, b.eps_psi);
    EXPECT_EQ(a.components, b.components);
    EXPECT_FALSE(a.R0.has_value());
    EXPECT_FALSE(a.Psi0.has_value());
  }
  ASSERT_EQ(f.interactions.size(), d.interactions.size());
  for (std::size_t k = 0; k < d.interactions.size(); ++k) {
    const auto &a = f.interactions[k], &b = d.interactions[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.pairs, b.pairs);
    EXPECT_EQ(a.ssip.kind, b.ssip.kind);
    if (b.ssip.kind == potential::SsipDefinition::Kind::Quadrature) {
      EXPECT_EQ(a.ssip.resolution, b.ssip.resolution);
    }
    EXPECT_EQ(a.ssip.regularization.kind, b.ssip.regularization.kind);
    EXPECT_EQ(a.ssip.regularization.g_reg, b.ssip.regularization.g_reg);
    EXPECT_EQ(a.ssip.potential.regularization(), b.ssip.potential.regularization());
    ASSERT_EQ(a.ssip.potential.terms().size(), b.ssip.potential.terms().size());
    for (std::size_t t = 0; t < b.ssip.potential.terms().size(); ++t) {
      EXPECT_EQ(a.ssip.potential.terms()[t].kind, b.ssip.potential.terms()[t].kind);
      EXPECT_EQ(a.ssip.potential.terms()[t].k, b.ssip.potential.terms()[t].k);
      EXPECT_EQ(a.ssip.potential.terms()[t].m, b.ssip.potential.terms()[t].m);
    }
    EXPECT_EQ(a.density_a, b.density_a);
    EXPECT_EQ(a.density_b, b.density_b);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.segments, b.segments);
    EXPECT_EQ(a.cutoff, b.cutoff);
    EXPECT_EQ(a.reference_offset, b.reference_offset);
  }
  EXPECT_EQ(f.solver.load_steps, d.solver.load_steps);
  EXPECT_EQ(f.solver.max_iterations, d.solver.max_iterations);
  EXPECT_EQ(f.solver.residual_tolerance, d.solver.residual_tolerance);
  EXPECT_EQ(f.solver.linear_solver, d.solver.linear_solver);
  EXPECT_EQ(f.output.vtu, d.output.vtu);
  EXPECT_FALSE(f.dynamics.has_value());
}

TEST(NetworkGenerator, WrittenFileReadsBackToTheDefinition) {
  using L = NetworkParameters::VdwLaw;
  int variant = 0;
  for (L law : {L::Quadrature, L::LargeSeparation, L::SmallGap, L::None}) {
    NetworkParameters p = small_network(7);
    p.fibres = 80;
    p.vdw_law = law;
    if (law != L::LargeSeparation) p.steric_k = variant * 1e-20;
    if (variant == 1) {
      p.test = NetworkParameters::Test::Shear;
      p.linear_solver = "dense_lu";
      p.vtu = false;
    }
    if (variant == 2) {
      p.test = NetworkParameters::Test::Shear;
      p.shear_direction = 2;
      p.bundle_size = 2;
      p.orientation = NetworkParameters::Orientation::Aligned;
      p.spread_deg = 40;
      p.fibres = 120;
      p.box = Vec3(1, 0.5, 0.5);
    }
    const model::ModelDefinition d = model::generate_network(p);
    const std::string text = model::network_yaml(d, {"a comment"});
    const model::ModelDefinition f = io::read_model_string(text, "network.yaml");
    SCOPED_TRACE("variant " + std::to_string(variant));
    expect_same(f, d);
    EXPECT_EQ(model::network_yaml(f, {"a comment"}), text) << "write(read(text)) == text";
    ++variant;
  }
}

// Reaction of the grips (x = Lx) in direction `dof` and the work they did, by the
// trapezoidal rule over the load steps.
struct GripRecord {
  std::vector<double> u, force, energy;
};

GripRecord solve_and_record(const model::ModelDefinition& d, int dof, std::string* status) {
  const model::BeamModel m(d);
  std::set<std::string> grips;
  for (const auto& u : d.prescribed) grips.insert(u.at.beam);
  const double value = d.prescribed.at(0).value;
  GripRecord g;
  g.u.push_back(0);
  g.force.push_back(0);
  g.energy.push_back(0);
  auto observe = [&](const model::StepRecord& st, const model::NodalState&, double lf) {
    double f = 0;
    for (const auto& r : st.reactions)
      if (grips.count(r.beam) && r.node > 0) f += r.force[dof];
    g.u.push_back(lf * value);
    g.force.push_back(f);
    g.energy.push_back(st.energy);
  };
  std::ostringstream log;
  const auto sol = solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log, observe);
  *status = sol.result.status;
  if (sol.result.status != "converged") std::cout << log.str();
  // clamps balance the grips
  double clamps = 0;
  std::set<std::string> clamped;
  for (const auto& s : d.supports)
    if (s.at.kind == model::NodeRef::Kind::Start) clamped.insert(s.at.beam);
  for (const auto& r : sol.result.reactions)
    if (clamped.count(r.beam) && r.node == 0) clamps += r.force[dof];
  EXPECT_NEAR(clamps, -g.force.back(), 1e-6 * std::abs(g.force.back()));
  return g;
}

// Tension and shear of a 36-fibre network without vdW: converges in every step, the grips
// pull in the direction they move, and the work of the grips (trapezoidal rule over 20
// steps) equals the stored energy (the only energy: no loads, no vdW) to the rule's error:
// 0.4 % after the first step (the response is not yet linear there: bending slack), 2.5e-4 at
// the end.
// Then with the default vdW law, tension: converges.
TEST(NetworkGenerator, SmallNetworkSolvesInTensionAndShear) {
  for (int test = 0; test < 2; ++test) {
    NetworkParameters p = small_network(2);
    p.vdw_law = NetworkParameters::VdwLaw::None;
    p.test = test == 0 ? NetworkParameters::Test::Tension : NetworkParameters::Test::Shear;
    p.strain = test == 0 ? 0.05 : 0.1;
    p.load_steps = 20;
    model::NetworkSummary s;
    const model::ModelDefinition d = model::generate_network(p, &s);
    std::cout << "  " << (test == 0 ? "tension" : "shear") << ": " << s.fibres << " fibres, "
              << s.cross_links << " links, " << s.dofs << " dofs\n";
    ASSERT_GE(s.fibres, 10);
    std::string status;
    const int dof = test == 0 ? 0 : 1;
    const GripRecord g = solve_and_record(d, dof, &status);
    ASSERT_EQ(status, "converged");
    ASSERT_EQ(int(g.u.size()), p.load_steps + 1);
    double work = 0;
    for (std::size_t k = 1; k < g.u.size(); ++k) {
      work += 0.5 * (g.force[k] + g.force[k - 1]) * (g.u[k] - g.u[k - 1]);
      EXPECT_GT(g.force[k], 0.0) << "step " << k;
      EXPECT_NEAR(g.energy[k], work, 1e-2 * work) << "step " << k;
    }
    EXPECT_NEAR(g.energy.back(), work, 1e-3 * work);
    std::cout << "    grip force " << g.force.back() << " at u = " << g.u.back()
              << ", work " << work << ", energy " << g.energy.back() << "\n";
  }
  NetworkParameters p = small_network(2);
  std::string status;
  solve_and_record(model::generate_network(p), 0, &status);
  EXPECT_EQ(status, "converged");
}

TEST(NetworkGenerator, BadParametersAreRefusedWithTheOptionName) {
  struct Case {
    std::string key;
    std::function<void(NetworkParameters&)> set;
  };
  const std::vector<Case> cases = {
      {"fibres", [](auto& p) { p.fibres = -3; }},
      {"fibres", [](auto& p) { p.fibres = 0; }},
      {"radius", [](auto& p) { p.radius = -0.1; }},
      {"length", [](auto& p) { p.fibre_length = 0; }},
      {"box", [](auto& p) { p.box = Vec3(1, -1, 1); }},
      {"elements", [](auto& p) { p.elements = 0; }},
      {"order", [](auto& p) { p.order = 5; }},
      {"poisson-ratio", [](auto& p) { p.poisson_ratio = 0.7; }},
      {"d-link", [](auto& p) { p.d_link = 1.5 * p.radius; }},
      {"d-link", [](auto& p) { p.d_min = 0.02, p.d_link = 0.02; }},
      {"d-min", [](auto& p) { p.d_min = p.radius; }},
      {"spread", [](auto& p) { p.spread_deg = 10; }},  // planar
      {"spread", [](auto& p) {
         p.orientation = NetworkParameters::Orientation::Aligned;
         p.spread_deg = 100;
       }},
      {"bundle-size", [](auto& p) { p.bundle_size = 0; }},
      {"bundle-spacing", [](auto& p) { p.bundle_spacing = 2 * p.radius; }},
      {"eps-r", [](auto& p) { p.eps_r = -1; }},
      {"cutoff", [](auto& p) { p.cutoff = p.radius; }},
      {"x-reg", [](auto& p) {
         p.vdw_law = NetworkParameters::VdwLaw::SmallGap;
         p.x_reg = 0.001;
       }},
      {"steric-k", [](auto& p) {
         p.vdw_law = NetworkParameters::VdwLaw::LargeSeparation;
         p.steric_k = 1;
       }},
      {"resolution", [](auto& p) { p.resolution = 0; }},
      {"strain", [](auto& p) { p.strain = std::nan(""); }},
      {"load-steps", [](auto& p) { p.load_steps = 0; }},
      {"shear-direction", [](auto& p) { p.shear_direction = 0; }},
      {"min-length", [](auto& p) { p.min_length = 2 * p.fibre_length; }},
  };
  for (const Case& c : cases) {
    NetworkParameters p;
    c.set(p);
    try {
      model::generate_network(p);
      ADD_FAILURE() << c.key << ": accepted";
    } catch (const model::NetworkParameterError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.key + ": ", 0), 0u) << e.what();
      std::cout << "  " << e.what() << "\n";
    }
  }
  // too dense to place, and no path between the grips: clear runtime errors
  NetworkParameters p;
  p.fibres = 5000;
  p.max_draws = 20000;
  EXPECT_THROW(model::generate_network(p), std::runtime_error);
  p = NetworkParameters();
  p.fibres = 2;
  p.box = Vec3(5, 5, 0.1);
  try {
    model::generate_network(p);
    ADD_FAILURE() << "two fibres in a 5 x 5 box joined the grips";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no connected path"), std::string::npos) << e.what();
  }
}

// examples/network_scale/network_100.yaml is the output of the README's first command.
TEST(NetworkGenerator, ExampleFileIsTheCommandOutput) {
  NetworkParameters p;
  p.fibres = 100;
  p.box = Vec3(1.4142, 1.4142, 0.1);
  p.elements = 12;
  p.seed = 1;
  p.strain = 0.02;
  p.load_steps = 4;
  std::ifstream f(SECTIO_SOURCE_DIR "/examples/network_scale/network_100.yaml");
  ASSERT_TRUE(f.good());
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(model::network_yaml(p), text.str());
}

// The command line: --out writes exactly network_yaml() of the same parameters (no temporary
// file left), a bad option exits with 2 and names it, and nothing is written then.
TEST(NetworkGenerator, CommandWritesTheFileAndRefusesBadOptions) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sectio_gen_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "net.yaml").string();
  const std::string cmd = std::string(SECTIO_BINARY) +
                          " generate network --fibres 50 --seed 9 --orientation planar "
                          "--test shear --strain 0.05 --elements 4 --out " + out;
  ASSERT_EQ(std::system((cmd + " > " + (dir / "log").string()).c_str()), 0);
  NetworkParameters p = small_network(9);
  p.fibres = 50;
  p.test = NetworkParameters::Test::Shear;
  p.strain = 0.05;
  p.elements = 4;
  std::ifstream f(out);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str(), model::network_yaml(p));
  std::ifstream log(dir / "log");
  std::stringstream l;
  l << log.rdbuf();
  EXPECT_NE(l.str().find("fibres kept"), std::string::npos) << l.str();
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2) << "net.yaml and log only";

  const std::string bad_out = (dir / "bad.yaml").string();
  const std::string bad = std::string(SECTIO_BINARY) + " generate network --radius -1 --out " +
                          bad_out + " 2> " + (dir / "err").string();
  const int status = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(dir / "err");
  std::stringstream e;
  e << err.rdbuf();
  EXPECT_NE(e.str().find("--radius: expected a positive number, got -1"), std::string::npos)
      << e.str();
  EXPECT_FALSE(fs::exists(bad_out));
  fs::remove_all(dir);
}

// The benchmark networks of examples/network_scale at 10,000 fibres: generation time is
// printed, not asserted.
TEST(NetworkGenerator, TimingOfTenThousandFibres) {
  NetworkParameters p;
  p.fibres = 10000;
  // examples/network_scale/README.md: 50 fibres per unit area of the 0.1 slab, 12 elements
  p.box = Vec3(std::sqrt(10000.0 / 50.0), std::sqrt(10000.0 / 50.0), 0.1);
  p.elements = 12;
  model::NetworkSummary s;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string text = model::network_yaml(p, &s);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "  10,000 fibres: generated in " << s.seconds << " s (with the text: " << total
            << " s, " << text.size() / 1e6 << " MB): " << s.fibres << " kept, " << s.cross_links
            << " cross-links, " << s.elements << " elements, " << s.dofs << " dofs\n";
  EXPECT_GT(s.fibres, 1000);
}

}  // namespace
