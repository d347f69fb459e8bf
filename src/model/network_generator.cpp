#include "model/network_generator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <deque>
#include <numbers>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace sectio::model {
namespace {

using Vec3 = Eigen::Vector3d;
using P = NetworkParameters;

// splitmix64 (Steele, Lea & Flood 2014): the generator of the crosslinked example, so that
// the networks are the same on every platform (no std:: distributions).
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

// Shortest text that reads back to the same double.
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string vec(const Vec3& v) {
  std::string s;
  s.reserve(80);
  s += '[';
  for (int k = 0; k < 3; ++k) {
    if (k) s += ", ";
    s += num(v[k]);
  }
  s += ']';
  return s;
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw NetworkParameterError(key + ": " + what);
}

// Uniform grid over segments: each segment is cut into pieces no longer than a cell and
// entered in every cell the piece's box touches, so that a query with reach r <= cell only
// visits the cells around its own pieces. Cells are hashed (a dense array of a 3D box
// with cells of a few radii would not fit).
class SegmentGrid {
 public:
  explicit SegmentGrid(double cell) : h_(cell) {}

  void insert(int id, const Segment& s) {
    if (id >= int(stamp_.size())) stamp_.resize(id + 1, 0);
    for_cells(s, 0.0, [&](std::uint64_t key) {
      auto& v = cells_[key];
      if (v.empty() || v.back() != id) v.push_back(id);
    });
  }

  // Calls visit(id) once for every segment entered in a cell within `reach` of s (a
  // superset of the segments closer than reach).
  template <class F>
  void query(const Segment& s, double reach, F&& visit) {
    ++stamp_now_;
    for_cells(s, reach, [&](std::uint64_t key) {
      const auto it = cells_.find(key);
      if (it == cells_.end()) return;
      for (int id : it->second)
        if (stamp_[id] != stamp_now_) {
          stamp_[id] = stamp_now_;
          visit(id);
        }
    });
  }

 private:
  static constexpr std::int64_t kOffset = 1 << 20;
  template <class F>
  void for_cells(const Segment& s, double inflate, F&& f) const {
    const Vec3 d = s.b - s.a;
    const int pieces = std::max(1, int(std::ceil(d.norm() / h_)));
    for (int k = 0; k < pieces; ++k) {
      const Vec3 p = s.a + (double(k) / pieces) * d, q = s.a + (double(k + 1) / pieces) * d;
      std::int64_t lo[3], hi[3];
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::int64_t(std::floor((std::min(p[c], q[c]) - inflate) / h_)) + kOffset;
        hi[c] = std::int64_t(std::floor((std::max(p[c], q[c]) + inflate) / h_)) + kOffset;
      }
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
          for (std::int64_t l = lo[2]; l <= hi[2]; ++l)
            f((std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(l));
    }
  }

  double h_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t stamp_now_ = 0;
};

// Parameter of the point of segment s closest to x, and the distance.
std::pair<double, double> point_segment(const Vec3& x, const Segment& s) {
  const Vec3 d = s.b - s.a;
  const double t = clamp01((x - s.a).dot(d) / d.dot(d));
  return {t, (s.a + t * d - x).norm()};
}

// A fibre of the network under construction.
struct Fibre {
  Segment seg;
  bool left = false, right = false;  // clipped at x = 0 (clamped) / x = Lx (gripped)
  bool alive = true;
  std::vector<int> links;
  double length() const { return (seg.b - seg.a).norm(); }
};
struct Link {
  int i = 0, j = 0;
  double si = 0, sj = 0;  // reference arclengths on fibres i and j
  bool alive = true;
};

// Direction of a fibre (t.x >= 0: the start is the end at lower x).
Vec3 draw_direction(SplitMix64& rng, const P& p) {
  Vec3 t;
  switch (p.orientation) {
    case P::Orientation::Random: {  // uniform on the sphere (Archimedes)
      const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2 * std::numbers::pi);
      const double r = std::sqrt(std::max(0.0, 1 - z * z));
      t = Vec3(r * std::cos(phi), r * std::sin(phi), z);
      break;
    }
    case P::Orientation::Planar: {
      const double th = rng.uniform(-0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
      t = Vec3(std::cos(th), std::sin(th), 0.0);
      break;
    }
    case P::Orientation::Aligned: {  // uniform on the spherical cap about x
      const double c0 = std::cos(p.spread_deg * std::numbers::pi / 180.0);
      const double c = rng.uniform(c0, 1.0), phi = rng.uniform(0.0, 2 * std::numbers::pi);
      const double s = std::sqrt(std::max(0.0, 1 - c * c));
      t = Vec3(c, s * std::cos(phi), s * std::sin(phi));
      break;
    }
  }
  if (t.x() < 0) t = -t;
  return t;
}

// Offsets of the fibres of a bundle in its cross-section plane: the k points of a
// triangular lattice of spacing 1 closest to the centre (1, 2, 3: a line and a triangle,
// 7: the hexagon with its centre, ...).
std::vector<Eigen::Vector2d> bundle_pattern(int k) {
  std::vector<std::pair<std::pair<double, double>, Eigen::Vector2d>> pts;
  const int K = int(std::ceil(std::sqrt(double(k)))) + 2;
  for (int i = -K; i <= K; ++i)
    for (int j = -K; j <= K; ++j) {
      const Eigen::Vector2d x(i + 0.5 * j, 0.5 * std::sqrt(3.0) * j);
      // radius rounded so that lattice points on one ring tie exactly; then by angle
      const double r = std::round(x.squaredNorm() * 1e6);
      double a = std::atan2(x.y(), x.x());
      if (a < -1e-12) a += 2 * std::numbers::pi;
      pts.push_back({{r, a}, x});
    }
  std::sort(pts.begin(), pts.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
  std::vector<Eigen::Vector2d> out;
  for (int n = 0; n < k; ++n) out.push_back(pts[n].second);
  return out;
}

// The segment of the line c + tau t, |tau| <= L/2, inside the box (Liang-Barsky), with the
// ends that the faces x = 0 and x = Lx cut. False if it misses the box.
bool clip(const Vec3& c, const Vec3& t, const P& p, Fibre& f) {
  double t0 = -0.5 * p.fibre_length, t1 = 0.5 * p.fibre_length;
  int face0 = -1, face1 = -1;  // 2 * axis + (0: lower face, 1: upper face)
  for (int k = 0; k < 3; ++k) {
    if (std::abs(t[k]) < 1e-12) {
      if (c[k] < 0 || c[k] > p.box[k]) return false;
      continue;
    }
    double ta = (0.0 - c[k]) / t[k], tb = (p.box[k] - c[k]) / t[k];
    int fa = 2 * k, fb = 2 * k + 1;
    if (ta > tb) {
      std::swap(ta, tb);
      std::swap(fa, fb);
    }
    if (ta > t0) t0 = ta, face0 = fa;
    if (tb < t1) t1 = tb, face1 = fb;
  }
  if (!(t1 > t0)) return false;
  f.seg.a = c + t0 * t;
  f.seg.b = c + t1 * t;
  f.left = face0 == 0;   // t.x >= 0: only the start can meet x = 0
  f.right = face1 == 1;
  if (f.left) f.seg.a.x() = 0.0;
  if (f.right) f.seg.b.x() = p.box.x();
  return true;
}

std::string padded(const char* prefix, int n, int width) {
  std::string s = std::to_string(n);
  if (int(s.size()) < width) s.insert(0, width - s.size(), '0');
  return prefix + s;
}

int digits(int n) { return n < 10 ? 1 : 1 + digits(n / 10); }

const char* orientation_name(P::Orientation o) {
  return o == P::Orientation::Random ? "random" : o == P::Orientation::Planar ? "planar" : "aligned";
}
const char* law_name(P::VdwLaw l) {
  switch (l) {
    case P::VdwLaw::None: return "none";
    case P::VdwLaw::Quadrature: return "quadrature";
    case P::VdwLaw::LargeSeparation: return "large_separation";
    case P::VdwLaw::SmallGap: return "small_gap";
  }
  return "";
}

}  // namespace

NetworkParameters resolved(const NetworkParameters& in) {
  NetworkParameters p = in;
  auto finite = [](double v) { return std::isfinite(v); };
  auto positive = [&](const char* key, double v) {
    if (!(finite(v) && v > 0)) bad(key, "expected a positive number, got " + num(v));
  };
  if (p.fibres < 1) bad("fibres", "expected a positive integer, got " + std::to_string(p.fibres));
  // The model file of 50,000 fibres is ~60 MB (1.2 kB a fibre at 6 elements), near the
  // reader's 64 MiB limit; more would be generated for minutes and not be read back.
  if (p.fibres > 50000)
    bad("fibres", "expected at most 50,000 fibres (a cap on the generator's work: the model "
                  "file of 50,000 fibres is ~60 MB, near the model reader's 64 MiB limit), got " +
                      std::to_string(p.fibres));
  for (int k = 0; k < 3; ++k)
    if (!(finite(p.box[k]) && p.box[k] > 0))
      bad("box", "expected three positive numbers [Lx, Ly, Lz], got " + vec(p.box));
  positive("length", p.fibre_length);
  positive("radius", p.radius);
  if (p.elements < 1)
    bad("elements", "expected a positive integer, got " + std::to_string(p.elements));
  if (p.order < 1 || p.order > 4)
    bad("order", "expected an integer in 1..4, got " + std::to_string(p.order));
  positive("youngs-modulus", p.youngs_modulus);
  if (!(p.poisson_ratio > -1 && p.poisson_ratio <= 0.5))
    bad("poisson-ratio", "expected a number in (-1, 0.5], got " + num(p.poisson_ratio));
  if (!(finite(p.spread_deg) && p.spread_deg >= 0 && p.spread_deg <= 90))
    bad("spread", "expected an angle in [0, 90] degrees, got " + num(p.spread_deg));
  if (p.spread_deg > 0 && p.orientation != P::Orientation::Aligned)
    bad("spread", "the angular spread is for orientation aligned only");

  const double R = p.radius;
  if (p.d_min == 0) p.d_min = 3 * R;
  if (!(finite(p.d_min) && p.d_min >= 2 * R))
    bad("d-min", "expected a centreline distance >= 2 radius = " + num(2 * R) +
                     " (closer fibres overlap), got " + num(p.d_min));
  if (p.d_link == 0) p.d_link = 6 * R;
  if (!(finite(p.d_link) && p.d_link >= 2 * R))
    bad("d-link", "expected a distance >= 2 radius = " + num(2 * R) + ", got " + num(p.d_link));
  if (!(p.d_link > p.d_min))
    bad("d-link", "expected a distance > d-min = " + num(p.d_min) +
                      " (no two fibres come closer than d-min, so no cross-link would form), got " +
                      num(p.d_link));
  if (p.bundle_size < 1)
    bad("bundle-size", "expected a positive integer, got " + std::to_string(p.bundle_size));
  if (p.bundle_spacing == 0) p.bundle_spacing = p.d_min;
  if (!(finite(p.bundle_spacing) && p.bundle_spacing >= p.d_min))
    bad("bundle-spacing", "expected a centre distance >= d-min = " + num(p.d_min) + ", got " +
                              num(p.bundle_spacing));
  if (p.min_length == 0) p.min_length = p.fibre_length / 3;
  if (!(finite(p.min_length) && p.min_length > 0 && p.min_length <= p.fibre_length))
    bad("min-length", "expected a number in (0, length = " + num(p.fibre_length) + "], got " +
                          num(p.min_length));
  if (p.min_span == 0) p.min_span = p.fibre_length / 12;
  if (!(finite(p.min_span) && p.min_span >= 0))
    bad("min-span", "expected a non-negative number, got " + num(p.min_span));

  const double h_e = p.fibre_length / p.elements;
  const double A = std::numbers::pi * R * R, I = 0.25 * std::numbers::pi * R * R * R * R;
  if (p.eps_r == 0 && p.eps_psi == 0) {
    p.eps_r = 6 * p.youngs_modulus * A / h_e;
    p.eps_psi = 20 * p.youngs_modulus * I / h_e;
  }
  if (!(finite(p.eps_r) && p.eps_r >= 0))
    bad("eps-r", "expected a non-negative number, got " + num(p.eps_r));
  if (!(finite(p.eps_psi) && p.eps_psi >= 0))
    bad("eps-psi", "expected a non-negative number, got " + num(p.eps_psi));
  if (p.eps_r == 0 && p.eps_psi == 0) bad("eps-r", "eps-r and eps-psi are both 0");
  // default 200 N + 1000, in 64 bits (200 x 1e8 fibres overflows an int) and at most
  // INT_MAX attempts
  if (p.max_draws == 0)
    p.max_draws = int(std::min<long long>(200LL * p.fibres + 1000,
                                          std::numeric_limits<int>::max()));
  if (p.max_draws < 0)
    bad("max-draws", "expected a positive integer, got " + std::to_string(p.max_draws));

  if (p.vdw_law != P::VdwLaw::None) {
    if (!p.vdw_k) p.vdw_k = -5e-8 * (p.youngs_modulus / 1e4) * std::pow(R / 0.005, 4);
    if (!finite(*p.vdw_k)) bad("vdw-k", "expected a finite number, got " + num(*p.vdw_k));
    if (!(finite(p.steric_k) && p.steric_k >= 0))
      bad("steric-k", "expected a non-negative number, got " + num(p.steric_k));
    if (p.steric_k > 0 && p.vdw_law == P::VdwLaw::LargeSeparation)
      bad("steric-k", "the large_separation law takes one power law only (no steric term)");
    if (p.vdw_law == P::VdwLaw::Quadrature) {
      if (p.x_reg == 0) p.x_reg = R / 2;
      if (!(finite(p.x_reg) && p.x_reg > 0))
        bad("x-reg", "expected a positive number, got " + num(p.x_reg));
      if (p.resolution < 1 || p.resolution > 64)
        bad("resolution", "expected an integer in 1..64, got " + std::to_string(p.resolution));
    } else if (p.x_reg != 0) {
      bad("x-reg", std::string("only for vdw-law quadrature (") + law_name(p.vdw_law) +
                       " is a closed form without x_reg)");
    }
    if (p.vdw_law == P::VdwLaw::SmallGap) {
      if (p.g_reg == 0) p.g_reg = R / 4;
      if (!(finite(p.g_reg) && p.g_reg > 0))
        bad("g-reg", "expected a positive number, got " + num(p.g_reg));
    } else if (p.g_reg != 0) {
      bad("g-reg", "only for vdw-law small_gap");
    }
    if (p.cutoff == 0) p.cutoff = 12 * R;
    if (!(finite(p.cutoff) && p.cutoff > 2 * R))
      bad("cutoff", "expected a distance > 2 radius = " + num(2 * R) + ", got " + num(p.cutoff));
    if (p.points < 1 || p.points > 32)
      bad("points", "expected an integer in 1..32, got " + std::to_string(p.points));
    if (p.segments < 1 || p.segments > 64)
      bad("segments", "expected an integer in 1..64, got " + std::to_string(p.segments));
  }
  if (p.shear_direction != 1 && p.shear_direction != 2)
    bad("shear-direction", "expected y or z");
  if (!(finite(p.strain) && p.strain != 0))
    bad("strain", "expected a finite non-zero number, got " + num(p.strain));
  if (p.load_steps < 1)
    bad("load-steps", "expected a positive integer, got " + std::to_string(p.load_steps));
  if (p.max_iterations < 1)
    bad("max-iterations", "expected a positive integer, got " + std::to_string(p.max_iterations));
  positive("residual-tolerance", p.residual_tolerance);
  // the grid packs cell indices in 21 bits per axis
  const double cell = std::max({p.d_link, p.fibre_length / 4});
  for (int k = 0; k < 3; ++k)
    if (p.box[k] / cell > 5e5) bad("box", "too large for the grid: " + vec(p.box));
  return p;
}

SegmentPair closest_points(const Segment& s1, const Segment& s2) {
  const Vec3 d1 = s1.b - s1.a, d2 = s2.b - s2.a, r = s1.a - s2.a;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2);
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
  SegmentPair out;
  out.t1 = s;
  out.t2 = t;
  out.distance = ((s1.a + s * d1) - (s2.a + t * d2)).norm();
  return out;
}

std::vector<SegmentPair> close_segment_pairs(const std::vector<Segment>& segments, double distance,
                                             double cell) {
  if (cell <= 0) {
    double mean = 0;
    for (const Segment& s : segments) mean += (s.b - s.a).norm();
    mean = segments.empty() ? 1.0 : mean / segments.size();
    cell = std::max(distance, mean / 4);
  }
  cell = std::max(cell, distance);
  SegmentGrid grid(cell);
  for (int k = 0; k < int(segments.size()); ++k) grid.insert(k, segments[k]);
  std::vector<SegmentPair> out;
  std::vector<int> found;
  for (int i = 0; i < int(segments.size()); ++i) {
    found.clear();
    grid.query(segments[i], distance, [&](int j) {
      if (j > i) found.push_back(j);
    });
    std::sort(found.begin(), found.end());
    for (int j : found) {
      SegmentPair c = closest_points(segments[i], segments[j]);
      if (c.distance < distance) {
        c.i = i;
        c.j = j;
        out.push_back(c);
      }
    }
  }
  return out;
}

std::vector<Segment> place_fibres(const NetworkParameters& parameters, int* draws_out,
                                  std::vector<char>* left, std::vector<char>* right) {
  const P p = resolved(parameters);
  SplitMix64 rng(p.seed);
  const double cell = std::max(p.d_link, p.fibre_length / 4);
  int draws = 0;
  // 1. Placement: a bundle (or single fibre) at a uniform centre with a drawn direction,
  // clipped to the box, kept if every fibre of it is at least d_min from every fibre placed.
  const std::vector<Eigen::Vector2d> pattern = bundle_pattern(p.bundle_size);
  std::vector<Fibre> fibres;
  fibres.reserve(p.fibres);
  SegmentGrid grid(cell);
  while (int(fibres.size()) < p.fibres) {
    if (++draws > p.max_draws)
      throw std::runtime_error(
          "cannot place " + std::to_string(p.fibres) + " fibres: " +
          std::to_string(fibres.size()) + " placed after " + std::to_string(p.max_draws) +
          " draws (the box is too full for d_min = " + num(p.d_min) +
          "): fewer fibres, a larger box, a smaller d-min, or more --max-draws");
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = rng.uniform(0.0, p.box[k]);
    const Vec3 t = draw_direction(rng, p);
    // cross-section axes of a bundle: u in the xy plane where possible
    Vec3 u = t.cross(Vec3::UnitZ());
    u = u.norm() > 1e-6 ? u.normalized() : Vec3::UnitY();
    const Vec3 v = t.cross(u);
    std::vector<Fibre> members;
    for (const Eigen::Vector2d& o : pattern) {
      if (int(fibres.size() + members.size()) >= p.fibres) break;
      Fibre f;
      const Vec3 cc = c + p.bundle_spacing * (o.x() * u + o.y() * v);
      if (!clip(cc, t, p, f) || f.length() < p.min_length) continue;
      members.push_back(f);
    }
    if (members.empty()) continue;
    bool clear = true;
    for (const Fibre& f : members) {
      grid.query(f.seg, p.d_min, [&](int j) {
        if (clear && closest_points(f.seg, fibres[j].seg).distance < p.d_min) clear = false;
      });
      if (!clear) break;
    }
    if (!clear) continue;
    for (Fibre& f : members) {
      grid.insert(int(fibres.size()), f.seg);
      fibres.push_back(std::move(f));
    }
  }
  if (draws_out) *draws_out = draws;
  std::vector<Segment> out;
  if (left) left->clear();
  if (right) right->clear();
  for (const Fibre& f : fibres) {
    out.push_back(f.seg);
    if (left) left->push_back(f.left);
    if (right) right->push_back(f.right);
  }
  return out;
}

ModelDefinition generate_network(const NetworkParameters& parameters, NetworkSummary* summary) {
  const auto t_start = std::chrono::steady_clock::now();
  const P p = resolved(parameters);
  NetworkSummary sum;
  const double cell = std::max(p.d_link, p.fibre_length / 4);
  const double h_e = p.fibre_length / p.elements;

  std::vector<Fibre> fibres;
  {
    std::vector<char> left, right;
    const std::vector<Segment> placed = place_fibres(p, &sum.drawn, &left, &right);
    for (std::size_t k = 0; k < placed.size(); ++k) {
      Fibre f;
      f.seg = placed[k];
      f.left = left[k];
      f.right = right[k];
      fibres.push_back(std::move(f));
    }
  }
  sum.placed = int(fibres.size());

  // 2. Cross-links at close approaches: one at the closest points of a crossing; along a
  // (nearly) parallel stretch closer than d_link that is an element long or more, one per
  // element length (a bundle is linked along its length).
  std::vector<Segment> segs;
  for (const Fibre& f : fibres) segs.push_back(f.seg);
  std::vector<Link> links;
  for (const SegmentPair& pr : close_segment_pairs(segs, p.d_link, cell)) {
    const Segment &si = segs[pr.i], &sj = segs[pr.j];
    const double li = fibres[pr.i].length(), lj = fibres[pr.j].length();
    auto dist = [&](double t) { return point_segment(si.a + t * (si.b - si.a), sj).second; };
    // dist is convex in t: bisect for the ends of the interval where it is below d_link
    auto edge = [&](double inside, double outside) {
      if (dist(outside) < p.d_link) return outside;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (inside + outside);
        (dist(mid) < p.d_link ? inside : outside) = mid;
      }
      return inside;
    };
    const double lo = edge(pr.t1, 0.0), hi = edge(pr.t1, 1.0);
    const double stretch = (hi - lo) * li;
    if (stretch < h_e) {
      links.push_back({pr.i, pr.j, pr.t1 * li, pr.t2 * lj});
      continue;
    }
    const int n = int(std::ceil(stretch / h_e));
    for (int k = 0; k < n; ++k) {
      const double t = lo + (hi - lo) * (k + 0.5) / n;
      const auto [t2, d] = point_segment(si.a + t * (si.b - si.a), sj);
      if (d < p.d_link) links.push_back({pr.i, pr.j, t * li, t2 * lj});
    }
  }
  for (int k = 0; k < int(links.size()); ++k) {
    fibres[links[k].i].links.push_back(k);
    fibres[links[k].j].links.push_back(k);
  }

  // 3. Trimming: a dangling end carries no load and is only a floppy cantilever, so every
  // fibre is cut to the span of its anchors (links, gripped ends); a fibre with fewer than
  // two anchors or a span below min_span is dropped, which may free its neighbours' ends:
  // a worklist until nothing changes (O(fibres + links)).
  if (p.trim) {
    std::deque<int> work(fibres.size());
    std::iota(work.begin(), work.end(), 0);
    std::vector<char> trimmed(fibres.size(), 0);
    while (!work.empty()) {
      const int k = work.front();
      work.pop_front();
      Fibre& f = fibres[k];
      if (!f.alive) continue;
      const double length = f.length();
      double lo = f.left ? 0.0 : length, hi = f.right ? length : 0.0;
      int anchors = int(f.left) + int(f.right);
      for (int l : f.links) {
        if (!links[l].alive) continue;
        const double s = links[l].i == k ? links[l].si : links[l].sj;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
        ++anchors;
      }
      if (anchors < 2 || hi - lo < p.min_span) {
        f.alive = false;
        ++sum.dropped_short;
        for (int l : f.links) {
          if (!links[l].alive) continue;
          links[l].alive = false;
          work.push_back(links[l].i == k ? links[l].j : links[l].i);
        }
        continue;
      }
      if (lo > 1e-9 * length || hi < length * (1 - 1e-9)) {
        const Vec3 d = (f.seg.b - f.seg.a) / length;
        // an end that stays (a grip, a link at the end) keeps its exact coordinates
        const Vec3 a = lo > 0 ? Vec3(f.seg.a + lo * d) : f.seg.a;
        const Vec3 b = hi < length ? Vec3(f.seg.a + hi * d) : f.seg.b;
        f.seg.a = a;
        f.seg.b = b;
        for (int l : f.links) {
          if (links[l].i == k) links[l].si -= lo;
          if (links[l].j == k) links[l].sj -= lo;
        }
        trimmed[k] = 1;
      }
    }
    sum.trimmed = int(std::count(trimmed.begin(), trimmed.end(), 1));
  }

  // 4. Keep the components (through links) that join both grips: anything else would be
  // held by one grip only (a loose cantilever) or float free (a singular tangent).
  std::vector<int> parent(fibres.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int k) {
    while (parent[k] != k) {
      parent[k] = parent[parent[k]];
      k = parent[k];
    }
    return k;
  };
  for (const Link& l : links)
    if (l.alive) parent[root(l.i)] = root(l.j);
  std::vector<char> has_left(fibres.size(), 0), has_right(fibres.size(), 0);
  for (int k = 0; k < int(fibres.size()); ++k)
    if (fibres[k].alive) {
      has_left[root(k)] |= fibres[k].left;
      has_right[root(k)] |= fibres[k].right;
    }
  std::vector<int> index(fibres.size(), -1), keep;
  for (int k = 0; k < int(fibres.size()); ++k) {
    if (!fibres[k].alive) continue;
    const int r = root(k);
    if (has_left[r] && has_right[r]) {
      index[k] = int(keep.size());
      keep.push_back(k);
    } else {
      ++sum.dropped_unconnected;
    }
  }
  if (keep.empty())
    throw std::runtime_error("seed " + std::to_string(p.seed) + ": no connected path of fibres " +
                             "through cross-links joins x = 0 to x = Lx = " + num(p.box.x()) +
                             " (" + std::to_string(sum.placed) +
                             " fibres placed): more fibres, longer fibres, a larger d-link, "
                             "or a shorter box");

  // 5. The model.
  ModelDefinition d;
  d.title = p.title;
  if (d.title.empty()) {
    std::ostringstream t;
    t << "Random fibre network (" << p.fibres << " fibres drawn, " << orientation_name(p.orientation)
      << (p.bundle_size > 1 ? ", bundles of " + std::to_string(p.bundle_size) : std::string())
      << ", seed " << p.seed << ") in " << (p.test == P::Test::Tension ? "tension" : "shear");
    d.title = t.str();
  }
  const int width = std::max(2, digits(int(keep.size()) - 1));
  auto name_of = [&](int k) { return padded("f", index[k], width); };
  for (int k : keep) {
    const Fibre& f = fibres[k];
    BeamDefinition b;
    b.name = name_of(k);
    b.geometry.kind = GeometryDefinition::Kind::Line;
    b.geometry.start = f.seg.a;
    b.geometry.end = f.seg.b;
    b.elements = std::max(1, int(std::ceil(p.elements * f.length() / p.fibre_length - 1e-9)));
    b.order = p.order;
    b.section.kind = SectionDefinition::Kind::Circle;
    b.section.radius = p.radius;
    b.section.youngs_modulus = p.youngs_modulus;
    b.section.poisson_ratio = p.poisson_ratio;
    d.beams.push_back(b);
    sum.elements += b.elements;
    sum.nodes += b.elements * b.order + 1;
    if (f.left) {
      SupportDefinition s;
      s.at.beam = b.name;
      s.at.kind = NodeRef::Kind::Start;
      s.fixed.fill(true);
      d.supports.push_back(s);
      ++sum.clamped;
    }
    if (f.right) {
      const int moved = p.test == P::Test::Tension ? 0 : p.shear_direction;
      SupportDefinition s;
      s.at.beam = b.name;
      s.at.kind = NodeRef::Kind::End;
      s.fixed.fill(true);
      s.fixed[moved] = false;
      d.supports.push_back(s);
      PrescribedDefinition u;
      u.at = s.at;
      u.dof = moved;
      u.value = p.strain * p.box.x();
      d.prescribed.push_back(u);
      ++sum.gripped;
    }
  }
  if (p.vdw_law != P::VdwLaw::None) {
    InteractionDefinition v;
    v.name = "vdw";
    v.pairs = InteractionDefinition::Pairs::All;
    using K = potential::SsipDefinition::Kind;
    v.ssip.kind = p.vdw_law == P::VdwLaw::Quadrature        ? K::Quadrature
                  : p.vdw_law == P::VdwLaw::LargeSeparation ? K::LargeSeparation
                                                            : K::SmallGap;
    std::vector<potential::PotentialTerm> terms(1);
    terms[0].kind = potential::PotentialTerm::Kind::Power;
    terms[0].k = *p.vdw_k;
    terms[0].m = 6;
    if (p.steric_k > 0) {
      terms.push_back(terms[0]);
      terms[1].k = p.steric_k;
      terms[1].m = 12;
    }
    v.ssip.potential = potential::MoleculePotential(terms, p.x_reg);
    if (p.vdw_law == P::VdwLaw::Quadrature) v.ssip.resolution = p.resolution;
    if (p.vdw_law == P::VdwLaw::SmallGap) {
      v.ssip.regularization.kind = potential::GapRegularization::Kind::LinearForce;
      v.ssip.regularization.g_reg = p.g_reg;
    }
    v.points = p.points;
    v.segments = p.segments;
    v.cutoff = p.cutoff;
    d.interactions.push_back(v);
  }
  std::vector<int> link_order;
  for (int l = 0; l < int(links.size()); ++l)
    if (links[l].alive && index[links[l].i] >= 0 && index[links[l].j] >= 0) link_order.push_back(l);
  const int lwidth = std::max(3, digits(std::max(1, int(link_order.size())) - 1));
  for (int l : link_order) {
    const Link& k = links[l];
    CouplingDefinition c;
    c.name = padded("link", int(d.couplings.size()), lwidth);
    c.a.beam = name_of(k.i);
    c.a.kind = SectionRef::Kind::Arclength;
    c.a.s = std::clamp(k.si, 0.0, fibres[k.i].length());  // as the reader clamps
    SectionRef b;
    b.beam = name_of(k.j);
    b.kind = SectionRef::Kind::Arclength;
    b.s = std::clamp(k.sj, 0.0, fibres[k.j].length());
    c.b = b;
    c.method = CouplingDefinition::Method::Penalty;
    c.eps_r = p.eps_r;
    c.eps_psi = p.eps_psi;
    d.couplings.push_back(c);
  }
  d.solver.load_steps = p.load_steps;
  d.solver.max_iterations = p.max_iterations;
  d.solver.residual_tolerance = p.residual_tolerance;
  if (!p.linear_solver.empty()) d.solver.linear_solver = p.linear_solver;
  d.output.vtu = p.vtu;

  sum.fibres = int(keep.size());
  sum.cross_links = int(d.couplings.size());
  sum.dofs = 6 * sum.nodes;
  sum.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (summary) *summary = sum;
  return d;
}

std::string network_yaml(const ModelDefinition& d, const std::vector<std::string>& header) {
  std::string o;
  o.reserve(400 * d.beams.size() + 200 * d.couplings.size() + 1000);
  for (const std::string& h : header) o += "# " + h + "\n";
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  };
  o += "title: " + quoted(d.title) + "\n";
  o += "beams:\n";
  for (const BeamDefinition& b : d.beams) {
    o += "  - name: " + b.name + "\n";
    o += "    geometry: {type: line, start: " + vec(b.geometry.start) +
         ", end: " + vec(b.geometry.end) + "}\n";
    o += "    elements: " + std::to_string(b.elements) + "\n";
    o += "    order: " + std::to_string(b.order) + "\n";
    o += "    section: {shape: circle, radius: " + num(b.section.radius) + "}\n";
    o += "    material: {youngs_modulus: " + num(b.section.youngs_modulus) +
         ", poisson_ratio: " + num(b.section.poisson_ratio) + "}\n";
  }
  static const char* kDof[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  auto at = [](const NodeRef& r) { return r.kind == NodeRef::Kind::Start ? "start" : "end"; };
  if (!d.supports.empty()) o += "supports:\n";
  for (const SupportDefinition& s : d.supports) {
    o += "  - {beam: " + s.at.beam + ", at: " + at(s.at) + ", fix: ";
    if (std::all_of(s.fixed.begin(), s.fixed.end(), [](bool b) { return b; })) {
      o += "all}\n";
      continue;
    }
    std::string list;
    for (int k = 0; k < 6; ++k)
      if (s.fixed[k]) list += std::string(list.empty() ? "" : ", ") + kDof[k];
    o += "[" + list + "]}\n";
  }
  if (!d.prescribed.empty()) o += "prescribed:\n";
  for (const PrescribedDefinition& u : d.prescribed)
    o += "  - {beam: " + u.at.beam + ", at: " + at(u.at) + ", dof: " + kDof[u.dof] +
         ", value: " + num(u.value) + "}\n";
  if (!d.interactions.empty()) o += "interactions:\n";
  for (const InteractionDefinition& v : d.interactions) {
    using K = potential::SsipDefinition::Kind;
    o += "  - name: " + v.name + "\n";
    o += "    between: all\n";
    const auto& terms = v.ssip.potential.terms();
    auto term = [](const potential::PotentialTerm& t) {
      return t.m == 12 && t.k > 0 ? "{type: steric, k: " + num(t.k) + "}"
                                  : "{type: power, k: " + num(t.k) + ", m: " + num(t.m) + "}";
    };
    const double x_reg = v.ssip.potential.regularization();
    const std::string reg = x_reg > 0 ? ", x_reg: " + num(x_reg) : "";
    if (terms.size() == 1) {
      std::string t = term(terms[0]);
      t.pop_back();
      o += "    potential: " + t + reg + "}\n";
    } else {
      o += "    potential: {type: sum, terms: [";
      for (std::size_t k = 0; k < terms.size(); ++k) o += (k ? ", " : "") + term(terms[k]);
      o += "]" + reg + "}\n";
    }
    if (v.ssip.kind == K::Quadrature) {
      o += "    ssip: quadrature\n";
      o += "    resolution: " + std::to_string(v.ssip.resolution) + "\n";
    } else if (v.ssip.kind == K::LargeSeparation) {
      o += "    ssip: large_separation\n";
    } else {
      o += "    ssip: {type: small_gap, g_reg: " + num(v.ssip.regularization.g_reg) +
           ", regularization: linear_force}\n";
    }
    o += "    points: " + std::to_string(v.points) + "\n";
    o += "    segments: " + std::to_string(v.segments) + "\n";
    if (v.cutoff > 0) o += "    cutoff: " + num(v.cutoff) + "\n";
  }
  if (!d.couplings.empty()) o += "couplings:\n";
  for (const CouplingDefinition& c : d.couplings) {
    o += "  - {name: " + c.name + ", a: {beam: " + c.a.beam + ", at: {s: " + num(c.a.s) +
         "}}, b: {beam: " + c.b->beam + ", at: {s: " + num(c.b->s) +
         "}}, method: penalty, penalty: {translational: " + num(c.eps_r) +
         ", rotational: " + num(c.eps_psi) + "}}\n";
  }
  o += "solver: {load_steps: " + std::to_string(d.solver.load_steps) +
       ", max_iterations: " + std::to_string(d.solver.max_iterations) +
       ", residual_tolerance: " + num(d.solver.residual_tolerance);
  if (d.solver.linear_solver != SolverDefinition{}.linear_solver)
    o += ", linear_solver: " + d.solver.linear_solver;
  o += "}\n";
  o += std::string("output: {vtu: ") + (d.output.vtu ? "true" : "false") + "}\n";
  return o;
}

std::string network_yaml(const NetworkParameters& parameters, NetworkSummary* summary) {
  NetworkSummary s;
  const ModelDefinition d = generate_network(parameters, &s);
  if (summary) *summary = s;
  const P p = resolved(parameters);
  std::vector<std::string> h;
  h.push_back("Generated by sectio generate network (docs/generate.md); do not edit by hand.");
  std::ostringstream a, b, c;
  a << "seed " << p.seed << ", fibres " << p.fibres << ", box " << vec(p.box) << ", length "
    << num(p.fibre_length) << ", radius " << num(p.radius) << ", elements " << p.elements
    << ", order " << p.order << ", orientation " << orientation_name(p.orientation);
  if (p.orientation == P::Orientation::Aligned) a << " (spread " << num(p.spread_deg) << " deg)";
  if (p.bundle_size > 1)
    a << ", bundles of " << p.bundle_size << " at spacing " << num(p.bundle_spacing);
  b << "d_min " << num(p.d_min) << ", d_link " << num(p.d_link) << ", eps_r " << num(p.eps_r)
    << ", eps_psi " << num(p.eps_psi) << ", vdW " << law_name(p.vdw_law) << ", "
    << (p.test == P::Test::Tension ? "tension" : "shear") << " to strain " << num(p.strain)
    << ", trim " << (p.trim ? "on" : "off");
  c << s.fibres << " fibres kept (" << s.clamped << " clamped at x = 0, " << s.gripped
    << " gripped at x = Lx), " << s.cross_links << " cross-links, " << s.elements
    << " elements, " << s.nodes << " nodes, " << s.dofs << " dofs";
  h.push_back(a.str());
  h.push_back(b.str());
  h.push_back(c.str());
  return network_yaml(d, h);
}

}  // namespace sectio::model
