#pragma once
// Pair search for beam-to-beam interaction (issue 4): which element pairs can interact within
// the cutoff. Each element gets an axis-aligned box around its current nodes (and, for
// curved higher-order elements, enough centerline points), enlarged by the cutoff; only pairs
// whose boxes overlap are integrated. The search bins the boxes into a uniform grid, so its
// cost is O(N) for boxes of bounded size and density instead of the O(N^2) of testing every
// pair (figures in BENCHMARKS.md, "Pair search"). It keeps no index between calls: call it
// again whenever the fibers have moved (every Newton iteration costs one O(N) rebuild), or
// use VerletPairs, which calls it with the boxes enlarged by an extra skin and repeats only
// when a point has moved by more than half the skin.
#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

namespace sectio::interaction {

struct Box {  // axis-aligned, lo <= hi on every axis
  Eigen::Vector3d lo, hi;
};

// Box around a set of points, enlarged by `margin` (>= 0) on every side. Throws
// std::invalid_argument for no points, a negative or non-finite margin, or a non-finite
// point (naming its index).
Box bounding_box(const std::vector<Eigen::Vector3d>& points, double margin);

// All pairs (i, j), i < j, whose boxes overlap (touching counts: lo_i <= hi_j and
// lo_j <= hi_i on every axis), sorted lexicographically, each pair once. `skip(i, j)`
// (optional) excludes pairs, e.g. elements of the same beam; it is called only for
// overlapping pairs, with i < j. The result is deterministic and identical to
// overlapping_pairs_brute_force. Throws std::invalid_argument naming the index of the first
// box with a non-finite coordinate or lo > hi. Boxes far larger than the typical one (e.g.
// spanning everything) are tested against all others directly instead of being binned; if
// more than ~sqrt(N) boxes are that large, the cells grow to fit them (still exact, slower).
// Thread-safe; each thread keeps its scratch arrays for the next call (a few hundred bytes
// per box of its largest call: 30-40 MB for 10^5 fibre elements), as allocating them afresh
// cost more than the search.
std::vector<std::pair<int, int>> overlapping_pairs(const std::vector<Box>& boxes,
                                                   const std::function<bool(int, int)>& skip = {});

// Reference: tests every pair, O(N^2). Same contract as overlapping_pairs.
std::vector<std::pair<int, int>> overlapping_pairs_brute_force(
    const std::vector<Box>& boxes, const std::function<bool(int, int)>& skip = {});

// The overlap test of overlapping_pairs (touching counts).
bool boxes_overlap(const Box& a, const Box& b);

// A Verlet list over overlapping_pairs (issue 16.3): the pairs of the boxes
// bounding_box(points[k], margin), exactly as overlapping_pairs gives them (same pairs, same
// order), from a candidate list searched with boxes enlarged by skin / 2 more and searched
// again only when a point has moved more than skin / 2 (less a round-off guard of
// 1e-13 x the coordinates' size) since the last search, or the number of boxes, of points,
// the margin or the skin changed. Between searches a call costs the boxes and one exact
// overlap test per candidate. `skip` must not change between calls (it is applied to the
// candidates). Not thread-safe (one list per user; guard it when shared).
class VerletPairs {
 public:
  explicit VerletPairs(double skin = 0) : skin_(skin) {}
  std::vector<std::pair<int, int>> find(const std::vector<std::vector<Eigen::Vector3d>>& points,
                                        double margin,
                                        const std::function<bool(int, int)>& skip = {});
  double skin() const { return skin_; }
  void set_skin(double skin);    // forgets the candidates if it changes
  void forget() { built_ = false; }
  int searches() const { return searches_; }  // candidate searches so far
  int calls() const { return calls_; }
  std::size_t candidates() const { return candidates_.size(); }

 private:
  double skin_ = 0, margin_ = -1;
  bool built_ = false;
  std::vector<std::size_t> count_;        // points per box at the last search
  std::vector<Eigen::Vector3d> ref_;      // all points at the last search
  std::vector<std::pair<int, int>> candidates_;
  int searches_ = 0, calls_ = 0;
};

}  // namespace sectio::interaction
