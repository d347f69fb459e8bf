// Issue 4, example 5: a random cross-linked fibre network (2.5-D Mikado network, about 30
// fibres of Simo-Reissner beams, dangling ends trimmed) with six-dof penalty cross-links at
// close crossings (translational and rotational stiffness, eq. 66) and van der Waals
// attraction between all fibres (molecular SSIP, eq. 23, at cross-section order 2 with a
// regularized molecule law, integrated by eq. 50 with a cutoff), clamped at x = 0 and
// stretched along x by a prescribed displacement at x = W. Checks: Newton converges in every
// load step with quadratic rate (log r_k+1 / log r_k >= 1.8 in the last iterations above
// round-off), the network carries a tensile reaction that grows with the stretch, and the
// example file examples/crosslinked_network/network.yaml (gen_network.py) is this network.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/couplings.hpp"
#include "model/interactions.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "solve/static_solver.hpp"

namespace {

using namespace sectio;
using Vec3 = Eigen::Vector3d;

// The parameters of examples/crosslinked_network/gen_network.py (P), same values; the
// reasons for them are given there.
struct NetworkParams {
  int fibres = 36;
  double W = 1.0, H = 1.0;
  double ell = 0.6, ell_min = 0.2, seg_min = 0.05;
  double h = 0.05;
  double radius = 0.005;
  double d_min = 0.015;
  double d_link = 0.03;
  int z_tries = 40;
  double element_length = 0.1;
  double E = 1.0e4, nu = 0.3;
  double eps_r = 50.0, eps_psi = 1.0e-3;
  double vdw_k = -5.0e-8;
  double x_reg = 0.0025;  // R / 2
  int resolution = 2;
  double cutoff = 0.06;
  double stretch = 0.1;
  int load_steps = 10;
};

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) {
    return a + (b - a) * (double(next() >> 11) * (1.0 / 9007199254740992.0));
  }

 private:
  std::uint64_t state_;
};

double clamp01(double t) { return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t); }

struct Closest {
  double t1, t2, distance;
};

// Closest points of two segments (Ericson, Real-Time Collision Detection 5.1.9), written
// operation for operation as gen_network.py's closest() so both give the same network.
Closest closest(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  const double c = dot(d1, r), b = dot(d1, d2);
  const double den = a * e - b * b;
  double s = den > 1e-14 * a * e ? clamp01((b * f - c * e) / den) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = clamp01(-c / a);
  } else if (t > 1.0) {
    t = 1.0;
    s = clamp01((b - c) / a);
  }
  Vec3 x1, x2;
  for (int k = 0; k < 3; ++k) {
    x1[k] = p1[k] + d1[k] * s;
    x2[k] = p2[k] + d2[k] * t;
  }
  const Vec3 dd = x1 - x2;
  return {s, t, std::sqrt(dot(dd, dd))};
}

struct Fibre {
  Vec3 a, b;
  bool left = false, right = false;
  double length() const {
    const Vec3 d = b - a;
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
};
struct Link {
  int i, j;
  double si, sj;
};
struct Network {
  std::vector<Fibre> fibres;
  std::vector<Link> links;
};

// gen_network.py's network(): the same draws in the same order.
Network make_network(std::uint64_t seed, const NetworkParams& p) {
  SplitMix64 rng(seed);
  Network net;
  std::vector<Fibre>& fibres = net.fibres;
  int draws = 0;
  while (int(fibres.size()) < p.fibres) {
    if (++draws > 100000) throw std::runtime_error("cannot place the fibres");
    const double cx = rng.uniform(0.0, p.W), cy = rng.uniform(0.0, p.H);
    const double th = rng.uniform(-0.5 * M_PI, 0.5 * M_PI);
    const double c = std::cos(th), s = std::sin(th);
    double t0 = -0.5 * p.ell, t1 = 0.5 * p.ell;
    bool left = false, right = false;
    if (c > 1e-12) {
      if (cx + t0 * c < 0.0) {
        t0 = -cx / c;
        left = true;
      }
      if (cx + t1 * c > p.W) {
        t1 = (p.W - cx) / c;
        right = true;
      }
    }
    if (t1 - t0 < p.ell_min) continue;
    double a2[2] = {cx + t0 * c, cy + t0 * s};
    double b2[2] = {cx + t1 * c, cy + t1 * s};
    if (left) a2[0] = 0.0;
    if (right) b2[0] = p.W;
    for (int k = 0; k < p.z_tries; ++k) {
      const double z = rng.uniform(-p.h, p.h);
      const Vec3 a(a2[0], a2[1], z), b(b2[0], b2[1], z);
      bool ok = true;
      for (const Fibre& f : fibres) ok = ok && closest(a, b, f.a, f.b).distance >= p.d_min;
      if (ok) {
        fibres.push_back({a, b, left, right});
        break;
      }
    }
  }
  std::vector<Link> links;
  for (int i = 0; i < int(fibres.size()); ++i)
    for (int j = i + 1; j < int(fibres.size()); ++j) {
      const Closest cl = closest(fibres[i].a, fibres[i].b, fibres[j].a, fibres[j].b);
      if (cl.distance < p.d_link)
        links.push_back({i, j, cl.t1 * fibres[i].length(), cl.t2 * fibres[j].length()});
    }
  // Trim the dangling ends: every fibre spans its outermost anchors (cross-links, gripped
  // ends); fibres with fewer than two anchors or a span below seg_min are dropped; repeated
  // until nothing changes (as gen_network.py).
  std::vector<bool> alive(fibres.size(), true);
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 0; k < int(fibres.size()); ++k) {
      if (!alive[k]) continue;
      Fibre& f = fibres[k];
      std::vector<double> s;
      for (const Link& l : links)
        if (l.i == k) s.push_back(l.si);
      for (const Link& l : links)
        if (l.j == k) s.push_back(l.sj);
      const double length = f.length();
      if (f.left) s.push_back(0.0);
      if (f.right) s.push_back(length);
      const double lo = s.empty() ? 0 : *std::min_element(s.begin(), s.end());
      const double hi = s.empty() ? 0 : *std::max_element(s.begin(), s.end());
      if (s.size() < 2 || hi - lo < p.seg_min) {
        alive[k] = false;
        std::erase_if(links, [k](const Link& l) { return l.i == k || l.j == k; });
        changed = true;
        continue;
      }
      if (lo > 1e-9 || hi < length - 1e-9) {
        Vec3 d, a, b;
        for (int c = 0; c < 3; ++c) d[c] = (f.b[c] - f.a[c]) / length;
        for (int c = 0; c < 3; ++c) a[c] = f.a[c] + lo * d[c];
        for (int c = 0; c < 3; ++c) b[c] = f.a[c] + hi * d[c];
        f.a = a;
        f.b = b;
        for (Link& l : links) {
          if (l.i == k) l.si = l.si - lo;
          if (l.j == k) l.sj = l.sj - lo;
        }
        changed = true;
      }
    }
  }
  // Keep the fibres connected to a grip (union-find as in gen_network.py).
  std::vector<int> parent(fibres.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int k) {
    while (parent[k] != k) {
      parent[k] = parent[parent[k]];
      k = parent[k];
    }
    return k;
  };
  for (const Link& l : links) parent[root(l.i)] = root(l.j);
  std::set<int> gripped;
  for (int k = 0; k < int(fibres.size()); ++k)
    if (alive[k] && (fibres[k].left || fibres[k].right)) gripped.insert(root(k));
  std::vector<int> keep, index(fibres.size(), -1);
  for (int k = 0; k < int(fibres.size()); ++k)
    if (alive[k] && gripped.count(root(k))) {
      index[k] = int(keep.size());
      keep.push_back(k);
    }
  bool spans = false;
  for (int r : gripped) {
    bool l = false, rr = false;
    for (int k : keep)
      if (root(k) == r) {
        l = l || fibres[k].left;
        rr = rr || fibres[k].right;
      }
    spans = spans || (l && rr);
  }
  if (!spans) throw std::runtime_error("no connected path of fibres from x = 0 to x = W");
  std::vector<Fibre> kept;
  for (int k : keep) kept.push_back(fibres[k]);
  for (const Link& l : links)
    if (index[l.i] >= 0 && index[l.j] >= 0)
      net.links.push_back({index[l.i], index[l.j], l.si, l.sj});
  net.fibres = kept;
  return net;
}

std::string fibre_name(int n) {
  char b[16];
  std::snprintf(b, sizeof b, "f%02d", n);
  return b;
}

// The model of gen_network.py's write_yaml().
model::ModelDefinition network_model(const Network& net, const NetworkParams& p) {
  model::ModelDefinition d;
  d.title = "cross-linked network";
  for (int n = 0; n < int(net.fibres.size()); ++n) {
    const Fibre& f = net.fibres[n];
    model::BeamDefinition b;
    b.name = fibre_name(n);
    b.geometry.kind = model::GeometryDefinition::Kind::Line;
    b.geometry.start = f.a;
    b.geometry.end = f.b;
    b.elements = std::max(2, int(std::ceil(f.length() / p.element_length - 1e-9)));
    b.order = 2;
    b.section.kind = model::SectionDefinition::Kind::Circle;
    b.section.radius = p.radius;
    b.section.youngs_modulus = p.E;
    b.section.poisson_ratio = p.nu;
    d.beams.push_back(b);
    if (f.left) {
      model::SupportDefinition s;
      s.at.beam = b.name;
      s.at.kind = model::NodeRef::Kind::Start;
      s.fixed.fill(true);
      d.supports.push_back(s);
    }
    if (f.right) {
      model::SupportDefinition s;
      s.at.beam = b.name;
      s.at.kind = model::NodeRef::Kind::End;
      s.fixed = {false, true, true, true, true, true};
      d.supports.push_back(s);
      model::PrescribedDefinition u;
      u.at = s.at;
      u.dof = 0;
      u.value = p.stretch * p.W;
      d.prescribed.push_back(u);
    }
  }
  model::InteractionDefinition vdw;
  vdw.name = "vdw";
  vdw.pairs = model::InteractionDefinition::Pairs::All;
  vdw.ssip.kind = potential::SsipDefinition::Kind::Quadrature;
  vdw.ssip.resolution = p.resolution;
  vdw.ssip.potential = potential::MoleculePotential::power(p.vdw_k, 6.0, p.x_reg);
  vdw.points = 5;
  vdw.segments = 1;
  vdw.cutoff = p.cutoff;
  d.interactions.push_back(vdw);
  for (int k = 0; k < int(net.links.size()); ++k) {
    const Link& l = net.links[k];
    model::CouplingDefinition c;
    char name[16];
    std::snprintf(name, sizeof name, "link%03d", k);
    c.name = name;
    c.a.beam = fibre_name(l.i);
    c.a.kind = model::SectionRef::Kind::Arclength;
    c.a.s = l.si;
    model::SectionRef b;
    b.beam = fibre_name(l.j);
    b.kind = model::SectionRef::Kind::Arclength;
    b.s = l.sj;
    c.b = b;
    c.method = model::CouplingDefinition::Method::Penalty;
    c.eps_r = p.eps_r;
    c.eps_psi = p.eps_psi;
    d.couplings.push_back(c);
  }
  d.solver.load_steps = p.load_steps;
  d.solver.residual_tolerance = 1e-8;
  d.solver.max_iterations = 30;
  return d;
}

constexpr std::uint64_t kSeed = 6;

// Total reaction along x of the clamped (left) fibre ends.
double left_reaction(const model::BeamModel& m, const model::ModelDefinition& d,
                     const model::NodalState& s) {
  Eigen::VectorXd f;
  m.assemble_internal(s, f, nullptr);  // no external load: the residual is f_int
  std::set<std::string> clamped;
  for (const auto& sup : d.supports)
    if (sup.at.kind == model::NodeRef::Kind::Start) clamped.insert(sup.at.beam);
  double fx = 0;
  for (const model::Reaction& r : m.reactions(f))
    if (clamped.count(r.beam) && r.node == 0) fx += r.force.x();
  return fx;
}

struct CurvePoint {
  double stretch, reaction, vdw, links;
};

// Solves the network model and records the reaction-stretch curve.
solve::StaticSolution solve_network(const model::ModelDefinition& d, std::vector<CurvePoint>& curve,
                                    double stretch) {
  model::BeamModel m(d);
  curve.assign(1, {0, 0, 0, 0});
  auto observe = [&](const model::StepRecord&, const model::NodalState& s, double lf) {
    std::vector<model::InteractionRecord> ir;
    std::vector<model::CouplingRecord> cr;
    m.interaction_output(s, ir, cr);
    double links = 0;
    for (const auto& c : cr) links += c.energy;
    curve.push_back({lf * stretch, left_reaction(m, d, s), ir.empty() ? 0.0 : ir[0].energy, links});
  };
  std::ostringstream log;
  solve::StaticSolution sol =
      solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log, observe);
  if (sol.result.status != "converged") ADD_FAILURE() << log.str();
  return sol;
}

TEST(CrosslinkedNetwork, NewtonConvergesQuadraticallyUnderTension) {
  const NetworkParams p;
  const Network net = make_network(kSeed, p);
  const model::ModelDefinition d = network_model(net, p);
  int left = 0, right = 0;
  for (const Fibre& f : net.fibres) left += f.left, right += f.right;
  {
    const model::BeamModel m(d);
    std::cout << "network (seed " << kSeed << "): " << net.fibres.size() << " fibres (" << left
              << " clamped, " << right << " pulled), " << net.links.size() << " cross-links; "
              << m.elements().size() << " elements, " << m.num_dofs() << " dofs\n";
  }
  ASSERT_GE(net.fibres.size(), 20u);
  ASSERT_GE(net.links.size(), 20u);

  std::vector<CurvePoint> curve;
  const solve::StaticSolution sol = solve_network(d, curve, p.stretch);
  ASSERT_EQ(sol.result.status, "converged");
  EXPECT_EQ(int(sol.result.steps.size()), p.load_steps) << "no cut-back expected";

  // Quadratic rate. Iteration 0 of a step is the residual before its prescribed increment,
  // so pairs (r_k, r_k+1) start at k = 1. Round-off: the last residual of a step, reached
  // with an increment at round-off level, is the noise floor of the internal forces (1e-10
  // to 1e-9 relative to the reactions, which are small against EA: the network is
  // bending-dominated). The final pair of a step is the last one with r_k above round-off
  // (10 x the floor) and below 1; its ratio log r_k+1 / log r_k must be >= 1.8. If r_k+1 is
  // itself at the floor (<= 2 x floor) the ratio is only a lower bound; when that bound is
  // below 1.8 the pair says nothing, and the pair before it (clean: its r_k+1 is above
  // round-off) must show the rate instead.
  for (const auto& st : sol.result.steps) {
    const auto& r = st.residual_norms;
    const double floor = r.back();
    std::cout << "  step " << st.step << " (stretch " << st.load_factor * p.stretch
              << "): " << st.iterations << " iterations, |R|/ref:";
    for (double x : r) std::cout << " " << x;
    std::vector<std::size_t> pairs;
    for (std::size_t k = 1; k + 1 < r.size(); ++k)
      if (r[k] < 1.0 && r[k] > 10 * floor) pairs.push_back(k);
    ASSERT_FALSE(pairs.empty()) << "step " << st.step;
    auto ratio = [&](std::size_t k) { return std::log(r[k + 1]) / std::log(r[k]); };
    std::size_t k = pairs.back();
    if (ratio(k) < 1.8 && r[k + 1] <= 2 * floor && pairs.size() > 1) k = pairs[pairs.size() - 2];
    std::cout << "\n    log r_k+1 / log r_k = " << ratio(k) << " (k = " << k << ", floor " << floor
              << ")\n";
    EXPECT_GE(ratio(k), 1.8) << "step " << st.step;
    EXPECT_LT(floor, 1e-8);
  }

  // Tension: the clamped ends pull back (negative x reaction on them), growing with the
  // stretch; vdW attracts (negative energy), the cross-links are strained.
  std::cout << "  stretch   reaction_x(clamped)   vdW energy   cross-link energy\n";
  for (const CurvePoint& c : curve)
    std::cout << "  " << c.stretch << "  " << c.reaction << "  " << c.vdw << "  " << c.links
              << "\n";
  for (std::size_t k = 1; k < curve.size(); ++k) {
    EXPECT_LT(curve[k].reaction, curve[k - 1].reaction) << "step " << k;
    EXPECT_LT(curve[k].vdw, 0.0);
    EXPECT_GT(curve[k].links, 0.0);
  }
  // The grips balance the clamps (no other external load).
  double grips = 0;
  for (const model::Reaction& r : sol.result.reactions)
    for (int n = 0; n < int(net.fibres.size()); ++n)
      if (r.beam == fibre_name(n) && net.fibres[n].right && r.node > 0) grips += r.force.x();
  EXPECT_NEAR(grips, -curve.back().reaction, 1e-6 * std::abs(curve.back().reaction));

  // The same network without vdW: the attraction mostly pre-stresses the stiff cross-links
  // at the closest crossings, a small change of the reaction (+0.05 % at 1 % stretch,
  // -0.01 % at 10 %).
  model::ModelDefinition bare = d;
  bare.interactions.clear();
  std::vector<CurvePoint> bare_curve;
  ASSERT_EQ(solve_network(bare, bare_curve, p.stretch).result.status, "converged");
  std::cout << "  stretch   reaction with vdW / without\n";
  for (std::size_t k = 1; k < curve.size(); ++k)
    std::cout << "  " << curve[k].stretch << "  " << curve[k].reaction / bare_curve[k].reaction
              << "\n";
  EXPECT_NE(curve.back().reaction, bare_curve.back().reaction);
  EXPECT_NEAR(curve.back().reaction / bare_curve.back().reaction, 1.0, 1e-2);
}

// The choice of law: at the centroid distances of the network (3 R = closest pair, 6 R =
// cross-link threshold, 12 R = cutoff) the molecular SSIP (eq. 23) at the example's
// resolution 2 and the closed-form large-separation law against the molecular law resolved
// to convergence (order 14, checked against order 10), for two fibres crossing at a right
// angle and two parallel fibres. Order 2 stays within 12 % at 3 R and 0.3 % beyond, the
// closed form is off by 46-48 % at 3 R and 4 % at 6 R (its error is O((R/d)^4)), and both
// cost about the same in the whole run (BENCHMARKS.md): the example uses order 2.
TEST(CrosslinkedNetwork, VdwLawAtNetworkDistances) {
  const NetworkParams p;
  const double R = p.radius;
  const section::CrossSection disk{section::circle(R), {}};
  const auto phi = potential::MoleculePotential::power(p.vdw_k, 6.0, p.x_reg);
  const auto phi0 = potential::MoleculePotential::power(p.vdw_k, 6.0);
  const auto ls = potential::DiskLargeSeparationLaw::from_sections(disk, disk, phi0, 2);
  const potential::MolecularLaw ref(disk, disk, phi0, 14), ref10(disk, disk, phi0, 10),
      low(disk, disk, phi, p.resolution);
  // Section frames: e1 = fibre axis. Crossed: b's axis along a's e2, offset along e3.
  const Vec3 crossed(0, 0, 0.5 * M_PI), parallel(0, 0, 0);
  std::cout
      << "  d/R  config    molecular(14)   (10)/(14)-1   large_sep/ref-1   molecular(2)/ref-1\n";
  for (double dR : {3.0, 6.0, 12.0}) {
    for (int c = 0; c < 2; ++c) {
      const Vec3 R21(0, c == 0 ? 0.0 : dR * R, c == 0 ? dR * R : 0.0);  // parallel: side by side
      const Vec3& Psi = c == 0 ? crossed : parallel;
      const double e = ref.evaluate(R21, Psi, false).pi;
      const double e10 = ref10.evaluate(R21, Psi, false).pi;
      const double el = ls.evaluate(R21, Psi, false).pi / e - 1;
      const double e2 = low.evaluate(R21, Psi, false).pi / e - 1;
      std::cout << "  " << dR << "  " << (c == 0 ? "crossed " : "parallel") << "  " << e << "  "
                << e10 / e - 1 << "  " << el << "  " << e2 << "\n";
      EXPECT_LT(std::abs(e10 / e - 1), 1e-5);  // the reference is converged
      EXPECT_LT(std::abs(e2), dR < 4 ? 0.15 : 0.005) << dR;
      EXPECT_GT(std::abs(el), std::abs(e2)) << dR;
    }
  }
}

// The example file is the network of the seed: same fibres, supports, links and law.
TEST(CrosslinkedNetwork, ExampleFileIsTheNetworkOfTheSeed) {
  const NetworkParams p;
  const model::ModelDefinition d = network_model(make_network(kSeed, p), p);
  const model::ModelDefinition f =
      io::read_model_file(SECTIO_SOURCE_DIR "/examples/crosslinked_network/network.yaml");
  ASSERT_EQ(f.beams.size(), d.beams.size());
  for (std::size_t k = 0; k < d.beams.size(); ++k) {
    EXPECT_EQ(f.beams[k].name, d.beams[k].name);
    EXPECT_EQ(f.beams[k].geometry.start, d.beams[k].geometry.start) << d.beams[k].name;
    EXPECT_EQ(f.beams[k].geometry.end, d.beams[k].geometry.end) << d.beams[k].name;
    EXPECT_EQ(f.beams[k].elements, d.beams[k].elements);
    EXPECT_EQ(f.beams[k].order, d.beams[k].order);
    EXPECT_EQ(f.beams[k].section.radius, d.beams[k].section.radius);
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
    EXPECT_EQ(f.prescribed[k].dof, d.prescribed[k].dof);
    EXPECT_EQ(f.prescribed[k].value, d.prescribed[k].value);
  }
  ASSERT_EQ(f.couplings.size(), d.couplings.size());
  for (std::size_t k = 0; k < d.couplings.size(); ++k) {
    const auto &a = f.couplings[k], &b = d.couplings[k];
    EXPECT_EQ(a.a.beam, b.a.beam);
    EXPECT_NEAR(a.a.s, b.a.s, 1e-12) << b.name;  // the reader clamps s to the length
    ASSERT_TRUE(a.b.has_value());
    EXPECT_EQ(a.b->beam, b.b->beam);
    EXPECT_NEAR(a.b->s, b.b->s, 1e-12) << b.name;
    EXPECT_EQ(a.eps_r, b.eps_r);
    EXPECT_EQ(a.eps_psi, b.eps_psi);
    EXPECT_EQ(a.method, b.method);
  }
  ASSERT_EQ(f.interactions.size(), 1u);
  const auto& v = f.interactions[0];
  EXPECT_EQ(v.pairs, model::InteractionDefinition::Pairs::All);
  EXPECT_EQ(v.ssip.kind, potential::SsipDefinition::Kind::Quadrature);
  EXPECT_EQ(v.ssip.resolution, p.resolution);
  EXPECT_EQ(v.ssip.potential.regularization(), p.x_reg);
  EXPECT_EQ(v.cutoff, p.cutoff);
  EXPECT_EQ(v.points, 5);
  double k = 0, mm = 0;
  ASSERT_TRUE(v.ssip.potential.single_power(k, mm));
  EXPECT_EQ(k, p.vdw_k);
  EXPECT_EQ(mm, 6.0);
  EXPECT_EQ(f.solver.load_steps, p.load_steps);
}

}  // namespace
