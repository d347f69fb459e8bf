#include "interaction/pair_search.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace sectio::interaction {
namespace {

// A binned box covers at most kMaxSpan cells per axis (<= 64 cells); boxes wider than that
// are "large" and tested against all boxes directly.
constexpr int kMaxSpan = 4;
// Cell size = kCellFactor x the median box extent. Measured on the fibre benchmark
// (bench_pair_search, 10^4 boxes, cachegrind): 1.5 and 2 save 13-18 % of the L1 misses at
// 2 % fibre volume but cost 12-36 % more instructions at 10 %; 0.5 and 0.75 ran 1.5-2.5x
// slower. 1 is the compromise.
constexpr double kCellFactor = 1.0;
// |cell coordinate| bound, so that cell coordinates and their differences fit in int64.
constexpr double kMaxCellCoordinate = 0x1p61;

bool overlap(const Box& a, const Box& b) {
  // Non-short-circuit: one branch per test instead of six unpredictable ones.
  return (a.lo.x() <= b.hi.x()) & (b.lo.x() <= a.hi.x()) & (a.lo.y() <= b.hi.y()) &
         (b.lo.y() <= a.hi.y()) & (a.lo.z() <= b.hi.z()) & (b.lo.z() <= a.hi.z());
}

void validate(const std::vector<Box>& boxes) {
  if (boxes.size() > std::size_t(INT_MAX))
    throw std::invalid_argument("pair search: more than INT_MAX boxes");
  static constexpr char kAxis[] = "xyz";
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double lo = boxes[i].lo(a), hi = boxes[i].hi(a);
      if (!std::isfinite(lo) || !std::isfinite(hi))
        throw std::invalid_argument("pair search: box " + std::to_string(i) +
                                    " has a non-finite coordinate");
      if (lo > hi)
        throw std::invalid_argument("pair search: box " + std::to_string(i) + " has lo > hi on " +
                                    kAxis[a]);
    }
  }
}

// Cell size from the box extents e (max over the axes of hi - lo): the median, but large
// enough that at most ~sqrt(N) boxes exceed kMaxSpan cells, so that the directly tested boxes
// cost O(N^1.5) at worst, not O(N^2). Extents that overflow to +inf (boxes spanning nearly
// all doubles) are left out: those boxes are tested directly whatever the cell size.
// Returns +inf if there is no finite extent.
double cell_size(const std::vector<double>& extents, std::vector<double>& e) {
  e.clear();
  for (const double x : extents)
    if (std::isfinite(x)) e.push_back(x);
  const std::size_t n = e.size();
  if (n == 0) return HUGE_VAL;
  auto median = e.begin() + n / 2;
  std::nth_element(e.begin(), median, e.end());
  const double h_median = kCellFactor * *median;
  const std::size_t few = std::size_t(std::sqrt(double(n)));
  auto upper = e.begin() + (n - 1 - std::min(few, n - 1));
  // After the first partition [median, end) holds the upper half: search only there.
  std::nth_element(upper >= median ? median : e.begin(), upper, e.end());
  // e <= (kMaxSpan - 1.5) h guarantees floor(hi/h) - floor(lo/h) + 1 <= kMaxSpan.
  return std::max(h_median, *upper / (kMaxSpan - 1.5));
}

// Cell size for boxes that are nearly all points (median extent zero): the mean spacing of
// the points, or 1 if they all coincide.
double point_cell_size(const std::vector<Box>& boxes, const std::vector<double>& e) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (e[i] > 0) continue;
    lo = lo.cwiseMin(boxes[i].lo);
    hi = hi.cwiseMax(boxes[i].hi);
  }
  double h = (hi - lo).maxCoeff() / std::cbrt(double(boxes.size()));
  if (!std::isfinite(h)) h = std::numeric_limits<double>::max();
  return h > 0 ? h : 1.0;
}

Eigen::Vector3d median_lower_corner(const std::vector<Box>& boxes, std::vector<double>& x) {
  x.resize(boxes.size());
  Eigen::Vector3d m;
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < boxes.size(); ++i) x[i] = boxes[i].lo(a);
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    m(a) = x[x.size() / 2];
  }
  return m;
}

using Cell = std::array<std::int64_t, 3>;
using Span = std::array<int, 3>;

// Scratch arrays of the grid search, kept per thread between calls: the search runs every
// Newton iteration, and allocating a few hundred bytes per box afresh each time cost more in
// page faults than the search itself (measured: 30 ms instead of 3 ms wall for 10^4 boxes).
struct Workspace {
  std::vector<double> extent, sorted;
  std::vector<Cell> cell_lo, lo;
  std::vector<Span> span, sp;
  std::vector<char> large;
  std::vector<int> large_ids, grid_ids, perm, second;
  std::vector<Box> box;
  std::vector<std::size_t> offset, fill, first_slot, cell_slot, cell_start, start;
  std::vector<std::uint8_t> cell_first;
  struct Member {
    int box;
    unsigned first;  // bit a set: this cell is the box's lowest on axis a
  };
  std::vector<Member> members;
  std::vector<std::pair<int, int>> raw;
};

// Pairs (i < j), each once, in any order -> sorted lexicographically: a counting sort on i,
// then a small sort of each i's partners. O(N + P).
std::vector<std::pair<int, int>> sorted_pairs(int n, Workspace& w) {
  w.start.assign(std::size_t(n) + 1, 0);
  for (const auto& p : w.raw) ++w.start[std::size_t(p.first) + 1];
  for (int i = 0; i < n; ++i) w.start[i + 1] += w.start[i];
  w.second.resize(w.raw.size());
  w.fill.assign(w.start.begin(), w.start.end() - 1);
  for (const auto& p : w.raw) w.second[w.fill[p.first]++] = p.second;
  std::vector<std::pair<int, int>> out;
  out.reserve(w.raw.size());
  for (int i = 0; i < n; ++i) {
    std::sort(w.second.begin() + w.start[i], w.second.begin() + w.start[i + 1]);
    for (std::size_t k = w.start[i]; k < w.start[i + 1]; ++k) out.emplace_back(i, w.second[k]);
  }
  return out;
}

}  // namespace

Box bounding_box(const std::vector<Eigen::Vector3d>& points, double margin) {
  if (points.empty()) throw std::invalid_argument("bounding_box: no points");
  if (!(margin >= 0) || !std::isfinite(margin))
    throw std::invalid_argument("bounding_box: margin must be finite and >= 0");
  Box b{points[0], points[0]};
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].allFinite())
      throw std::invalid_argument("bounding_box: point " + std::to_string(k) +
                                  " has a non-finite coordinate");
    b.lo = b.lo.cwiseMin(points[k]);
    b.hi = b.hi.cwiseMax(points[k]);
  }
  b.lo.array() -= margin;
  b.hi.array() += margin;
  return b;
}

std::vector<std::pair<int, int>> overlapping_pairs_brute_force(
    const std::vector<Box>& boxes, const std::function<bool(int, int)>& skip) {
  validate(boxes);
  std::vector<std::pair<int, int>> out;
  const int n = int(boxes.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (overlap(boxes[i], boxes[j]) && (!skip || !skip(i, j))) out.emplace_back(i, j);
  return out;
}

// Uniform grid of cell size h. Box i covers the cells floor((lo - origin)/h) ..
// floor((hi - origin)/h) on each axis. Two overlapping boxes share the cell holding the lower
// corner of their intersection, max(cell_lo_i, cell_lo_j) (subtraction, division and floor
// are monotone), and the pair is reported only from that cell: once, without a dedup pass.
// Cells are stored in a table of M_x x M_y x M_z slots indexed by the cell coordinates modulo
// M_a (a periodic grid: a hash that keeps the table O(N) even with outliers far away). A
// box's cells fall in distinct slots as long as its span <= M_a, which keeps "once" true;
// cells aliased from far away only add candidates that the exact tests reject. The binned
// boxes are processed in the order of their first slot (a counting sort), so that the boxes
// tested together are also close in memory; the pairs are sorted back at the end.
std::vector<std::pair<int, int>> overlapping_pairs(const std::vector<Box>& boxes,
                                                   const std::function<bool(int, int)>& skip) {
  validate(boxes);
  const int n = int(boxes.size());
  if (n < 2) return {};
  thread_local Workspace w;

  w.extent.resize(n);
  for (int i = 0; i < n; ++i) w.extent[i] = (boxes[i].hi - boxes[i].lo).maxCoeff();
  double h = cell_size(w.extent, w.sorted);
  if (!std::isfinite(h)) return overlapping_pairs_brute_force(boxes, skip);  // all huge
  if (h == 0) h = point_cell_size(boxes, w.extent);
  // Cells are counted from the median lower corner, so that a cluster far from the origin
  // keeps small cell coordinates; boxes whose cell coordinates would not fit in int64 (far
  // outliers, or x - origin overflowing to inf) are tested directly.
  const Eigen::Vector3d origin = median_lower_corner(boxes, w.sorted);

  w.cell_lo.resize(n);
  w.span.resize(n);
  w.large.assign(n, 0);
  w.large_ids.clear();
  w.grid_ids.clear();
  Cell cmin{INT64_MAX, INT64_MAX, INT64_MAX}, cmax{INT64_MIN, INT64_MIN, INT64_MIN};
  std::size_t entries = 0;
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double fl = std::floor((boxes[i].lo(a) - origin(a)) / h);
      const double fh = std::floor((boxes[i].hi(a) - origin(a)) / h);
      if (!(std::abs(fl) <= kMaxCellCoordinate && std::abs(fh) <= kMaxCellCoordinate &&
            fh - fl < kMaxSpan)) {
        w.large[i] = 1;
        break;
      }
      w.cell_lo[i][a] = std::int64_t(fl);
      w.span[i][a] = int(fh - fl) + 1;
    }
    if (w.large[i]) {
      w.large_ids.push_back(i);
      continue;
    }
    w.grid_ids.push_back(i);
    for (int a = 0; a < 3; ++a) {
      cmin[a] = std::min(cmin[a], w.cell_lo[i][a]);
      cmax[a] = std::max(cmax[a], w.cell_lo[i][a] + w.span[i][a] - 1);
    }
    entries += std::size_t(w.span[i][0]) * w.span[i][1] * w.span[i][2];
  }
  if (w.grid_ids.empty()) return overlapping_pairs_brute_force(boxes, skip);

  // Table moduli: about 2 slots per entry, shared out over the axes from the thinnest one
  // (so that a flat layer of fibers does not waste slots across its thickness).
  std::array<std::int64_t, 3> M{};
  {
    std::array<double, 3> extent;
    for (int a = 0; a < 3; ++a) extent[a] = double(cmax[a] - cmin[a]) + 1;
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int p, int q) { return extent[p] < extent[q]; });
    double budget = 2.0 * double(entries) + 64;
    for (int r = 0; r < 3; ++r) {
      const int a = order[r];
      const double share = std::floor(std::pow(budget, 1.0 / (3 - r)) + 1e-9);
      const double m = std::min(extent[a], std::max<double>(kMaxSpan, share));
      M[a] = std::int64_t(m);
      budget = std::max(1.0, budget / m);
    }
  }
  const std::size_t slots = std::size_t(M[0] * M[1] * M[2]);
  auto slot_of = [&](const Cell& c) {
    return std::size_t(((c[0] % M[0]) * M[1] + c[1] % M[1]) * M[2] + c[2] % M[2]);
  };

  // Local copies of the binned boxes in the order of their first slot (counting sort,
  // stable); from here on, box k is the local index, perm[k] the caller's.
  const int g = int(w.grid_ids.size());
  w.perm.resize(g);
  w.box.resize(g);
  w.lo.resize(g);
  w.sp.resize(g);
  w.first_slot.resize(g);
  w.offset.assign(slots + 1, 0);
  for (int k = 0; k < g; ++k) {
    Cell& c = w.cell_lo[w.grid_ids[k]];
    for (int a = 0; a < 3; ++a) c[a] -= cmin[a];  // >= 0 from here on
    w.first_slot[k] = slot_of(c);
    ++w.offset[w.first_slot[k] + 1];
  }
  for (std::size_t s = 0; s < slots; ++s) w.offset[s + 1] += w.offset[s];
  for (int k = 0; k < g; ++k) {
    const std::size_t to = w.offset[w.first_slot[k]]++;
    const int i = w.grid_ids[k];
    w.perm[to] = i;
    w.box[to] = boxes[i];
    w.lo[to] = w.cell_lo[i];
    w.sp[to] = w.span[i];
  }

  // The cells of every local box as (slot, first): first has bit a set if the cell is the
  // box's lowest on axis a. One modulo per axis and box, not per cell (64-bit divisions per
  // cell made the whole search three times slower).
  w.cell_slot.resize(entries);
  w.cell_first.resize(entries);
  w.cell_start.resize(std::size_t(g) + 1);
  std::fill(w.offset.begin(), w.offset.end(), 0);
  {
    std::size_t at = 0;
    for (int k = 0; k < g; ++k) {
      w.cell_start[k] = at;
      std::array<std::array<std::int64_t, kMaxSpan>, 3> part;
      for (int a = 0; a < 3; ++a) {
        std::int64_t m = w.lo[k][a] % M[a];
        for (int q = 0; q < w.sp[k][a]; ++q, m = m + 1 == M[a] ? 0 : m + 1) part[a][q] = m;
      }
      for (int x = 0; x < w.sp[k][0]; ++x)
        for (int y = 0; y < w.sp[k][1]; ++y) {
          const std::int64_t sxy = (part[0][x] * M[1] + part[1][y]) * M[2];
          const unsigned fxy = unsigned(x == 0) | unsigned(y == 0) << 1;
          for (int z = 0; z < w.sp[k][2]; ++z, ++at) {
            w.cell_slot[at] = std::size_t(sxy + part[2][z]);
            w.cell_first[at] = std::uint8_t(fxy | unsigned(z == 0) << 2);
            ++w.offset[w.cell_slot[at] + 1];
          }
        }
    }
    w.cell_start[g] = at;
  }
  for (std::size_t s = 0; s < slots; ++s) w.offset[s + 1] += w.offset[s];
  // Slot lists (CSR), filled in local order so that every list is sorted.
  w.members.resize(entries);
  w.fill.assign(w.offset.begin(), w.offset.end() - 1);
  for (int k = 0; k < g; ++k)
    for (std::size_t q = w.cell_start[k]; q < w.cell_start[k + 1]; ++q)
      w.members[w.fill[w.cell_slot[q]]++] = {k, w.cell_first[q]};

  w.raw.clear();
  const auto add = [&](int i, int j) { w.raw.emplace_back(std::min(i, j), std::max(i, j)); };
  for (int k = 0; k < g; ++k) {
    const Box& bk = w.box[k];
    for (std::size_t q = w.cell_start[k]; q < w.cell_start[k + 1]; ++q) {
      const std::size_t s = w.cell_slot[q];
      // Report from the cell holding the intersection's lower corner: on every axis, the
      // first cell of box k or of box l.
      const unsigned need = 7u & ~unsigned(w.cell_first[q]);
      // Members with index > k sit at the end of the sorted list.
      for (std::size_t r = w.offset[s + 1]; r > w.offset[s] && w.members[r - 1].box > k; --r) {
        const int l = w.members[r - 1].box;
        if (((w.members[r - 1].first & need) == need) & overlap(bk, w.box[l])) {
          // Guard against a slot shared with a far-away cell of box l: the lower corner
          // must be this very cell of box k (its cells have distinct slots).
          const Cell corner{std::max(w.lo[k][0], w.lo[l][0]), std::max(w.lo[k][1], w.lo[l][1]),
                            std::max(w.lo[k][2], w.lo[l][2])};
          if (slot_of(corner) == s) add(w.perm[k], w.perm[l]);
        }
      }
    }
  }
  // Large boxes against all others (a large pair once, from its lower index).
  for (const int i : w.large_ids)
    for (int j = 0; j < n; ++j)
      if (j != i && !(w.large[j] && j < i) && overlap(boxes[i], boxes[j])) add(i, j);

  std::vector<std::pair<int, int>> out = sorted_pairs(n, w);
  // The predicate runs last, after the workspace is done with (it may search again itself).
  if (skip)
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](const std::pair<int, int>& p) { return skip(p.first, p.second); }),
              out.end());
  return out;
}

bool boxes_overlap(const Box& a, const Box& b) { return overlap(a, b); }

void VerletPairs::set_skin(double skin) {
  if (skin != skin_) built_ = false;
  skin_ = skin;
}

std::vector<std::pair<int, int>> VerletPairs::find(
    const std::vector<std::vector<Eigen::Vector3d>>& points, double margin,
    const std::function<bool(int, int)>& skip) {
  if (!(skin_ >= 0) || !std::isfinite(skin_))
    throw std::invalid_argument("VerletPairs: the skin must be finite and >= 0");
  ++calls_;
  const std::size_t n = points.size();
  // The exact boxes of this call (they also check the points and the margin).
  std::vector<Box> boxes(n);
  double scale = 0;
  for (std::size_t k = 0; k < n; ++k) {
    boxes[k] = bounding_box(points[k], margin);
    scale = std::max({scale, boxes[k].lo.cwiseAbs().maxCoeff(), boxes[k].hi.cwiseAbs().maxCoeff()});
  }
  if (skin_ == 0) {
    ++searches_;
    return overlapping_pairs(boxes, skip);
  }
  // A point within skin/2 of where it was keeps its box, enlarged by margin, inside the
  // candidate box (enlarged by margin + skin/2), so every overlapping pair is a candidate;
  // the guard covers the rounding of the box corners.
  const double guard = 1e-13 * (scale + margin + skin_);
  const double allowed = 0.5 * skin_ - guard;
  bool rebuild = !built_ || margin != margin_ || count_.size() != n || !(allowed > 0);
  if (!rebuild) {
    const double allowed2 = allowed * allowed;
    std::size_t at = 0;
    for (std::size_t k = 0; k < n && !rebuild; ++k) {
      if (points[k].size() != count_[k]) {
        rebuild = true;
        break;
      }
      for (const Eigen::Vector3d& p : points[k])
        if (!((p - ref_[at++]).squaredNorm() <= allowed2)) {
          rebuild = true;
          break;
        }
    }
  }
  if (rebuild) {
    ++searches_;
    std::vector<Box> wide(n);
    const double wide_margin = margin + 0.5 * skin_;
    for (std::size_t k = 0; k < n; ++k) wide[k] = bounding_box(points[k], wide_margin);
    candidates_ = overlapping_pairs(wide, skip);
    count_.resize(n);
    ref_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      count_[k] = points[k].size();
      ref_.insert(ref_.end(), points[k].begin(), points[k].end());
    }
    margin_ = margin;
    built_ = true;
  }
  std::vector<std::pair<int, int>> out;
  out.reserve(candidates_.size());
  for (const auto& p : candidates_)
    if (overlap(boxes[p.first], boxes[p.second])) out.push_back(p);
  return out;
}

}  // namespace sectio::interaction
