// Pair search cost (issue 4): N random straight fibre elements (length 10 r, radius r = 1)
// at a fixed volume fraction (the cube grows with N), boxes around each element enlarged by
// half the cutoff (so boxes meet when the elements may be within the cutoff). The uniform
// grid (overlapping_pairs) against testing every pair and against a Boost.Geometry R-tree
// (packed bulk load, one intersects query per box), which was measured and not kept.
//   build/bench/bench_pair_search --benchmark_filter='PairSearch'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <random>

#include "interaction/pair_search.hpp"

namespace {
namespace si = sectio::interaction;
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

constexpr double kRadius = 1.0;
constexpr double kLength = 10 * kRadius;
constexpr double kCutoff = 4 * kRadius;   // centerline distance where the law is cut
constexpr double kVolumeFraction = 0.02;  // fibre volume / cube volume (dense case: 0.1)

std::vector<si::Box> fibre_boxes(int n, double volume_fraction = kVolumeFraction) {
  const double fibre_volume = M_PI * kRadius * kRadius * kLength;
  const double side = std::cbrt(n * fibre_volume / volume_fraction);
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(0, side);
  std::normal_distribution<double> nd(0, 1);
  std::vector<si::Box> boxes;
  boxes.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c(u(g), u(g), u(g));
    const Eigen::Vector3d t = Eigen::Vector3d(nd(g), nd(g), nd(g)).normalized();
    boxes.push_back(
        si::bounding_box({c - 0.5 * kLength * t, c + 0.5 * kLength * t}, 0.5 * kCutoff));
  }
  return boxes;
}

// Times one search over the boxes; reports the pairs found per box.
template <class Search>
void time_search(benchmark::State& st, const std::vector<si::Box>& boxes, Search search) {
  std::size_t pairs = 0;
  for (auto _ : st) {
    const auto p = search(boxes);
    pairs = p.size();
    benchmark::DoNotOptimize(p.data());
  }
  st.counters["pairs_per_box"] = double(pairs) / double(boxes.size());
  st.SetComplexityN(st.range(0));
}

// N = 100, 1000, ... up to kMax, in microseconds, with a fitted complexity.
template <int kMax>
void sizes(benchmark::internal::Benchmark* b) {
  b->RangeMultiplier(10)->Range(100, kMax)->Unit(benchmark::kMicrosecond)->Complexity();
}

const auto grid = [](const std::vector<si::Box>& b) { return si::overlapping_pairs(b); };

void BM_PairSearchGrid(benchmark::State& st) {
  time_search(st, fibre_boxes(int(st.range(0))), grid);
}
BENCHMARK(BM_PairSearchGrid)->Apply(sizes<100000>);

// A five times denser network (10 % fibre volume, ~8 pairs per box).
void BM_PairSearchGridDense(benchmark::State& st) {
  time_search(st, fibre_boxes(int(st.range(0)), 0.1), grid);
}
BENCHMARK(BM_PairSearchGridDense)->Apply(sizes<100000>);

void BM_PairSearchBruteForce(benchmark::State& st) {
  time_search(st, fibre_boxes(int(st.range(0))),
              [](const std::vector<si::Box>& b) { return si::overlapping_pairs_brute_force(b); });
}
BENCHMARK(BM_PairSearchBruteForce)->Apply(sizes<10000>);

// The alternative: an R-tree rebuilt per call (the boxes move every Newton iteration), its
// buffers kept between calls like the grid's workspace.
std::vector<std::pair<int, int>> rtree_pairs(const std::vector<si::Box>& boxes) {
  using Point = bg::model::point<double, 3, bg::cs::cartesian>;
  using RBox = bg::model::box<Point>;
  using Value = std::pair<RBox, int>;
  static std::vector<Value> values, hits;
  static std::vector<int> partners;
  values.clear();
  for (int i = 0; i < int(boxes.size()); ++i) {
    const si::Box& b = boxes[i];
    values.emplace_back(
        RBox(Point(b.lo.x(), b.lo.y(), b.lo.z()), Point(b.hi.x(), b.hi.y(), b.hi.z())), i);
  }
  const bgi::rtree<Value, bgi::quadratic<16>> tree(values);  // packed (STR) bulk load
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < int(boxes.size()); ++i) {
    hits.clear();
    tree.query(bgi::intersects(values[i].first), std::back_inserter(hits));
    partners.clear();
    for (const Value& v : hits)
      if (v.second > i) partners.push_back(v.second);
    std::sort(partners.begin(), partners.end());
    for (const int j : partners) out.emplace_back(i, j);
  }
  return out;
}

void BM_PairSearchRtree(benchmark::State& st) {
  const auto boxes = fibre_boxes(int(st.range(0)));
  if (rtree_pairs(boxes) != si::overlapping_pairs(boxes)) st.SkipWithError("R-tree differs");
  time_search(st, boxes, rtree_pairs);
}
BENCHMARK(BM_PairSearchRtree)->Apply(sizes<100000>);

}  // namespace

// Issue 16.3: the Verlet list (VerletPairs) against a fresh search per call, both with the
// boxes around the sample points made in the call: N fibre elements of 5 sample points,
// margin half the cutoff, every point drifting by 0.05 r per call (Newton iterations of a
// slowly deforming network), skin 0.5 min(cutoff, element length) = 2 r as the model uses
// it (so a new search every ~20 calls). Argument 1: 0 = skin 0 (a fresh search per call),
// 1 = the skin. Reports candidate searches per call.
void BM_VerletPairs(benchmark::State& st) {
  const int n = int(st.range(0));
  const double skin = st.range(1) ? 0.5 * std::min(kCutoff, kLength) : 0.0;
  const double fibre_volume = M_PI * kRadius * kRadius * kLength;
  const double side = std::cbrt(n * fibre_volume / kVolumeFraction);
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(0, side);
  std::normal_distribution<double> nd(0, 1);
  std::vector<std::vector<Eigen::Vector3d>> points(n);
  std::vector<Eigen::Vector3d> velocity(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c(u(g), u(g), u(g));
    const Eigen::Vector3d t = Eigen::Vector3d(nd(g), nd(g), nd(g)).normalized();
    for (int k = 0; k < 5; ++k) points[i].push_back(c + (k / 4.0 - 0.5) * kLength * t);
    velocity[i] = 0.05 * kRadius * Eigen::Vector3d(nd(g), nd(g), nd(g)).normalized();
  }
  si::VerletPairs list(skin);
  std::size_t pairs = 0;
  for (auto _ : st) {
    st.PauseTiming();
    for (int i = 0; i < n; ++i)
      for (auto& p : points[i]) p += velocity[i];
    st.ResumeTiming();
    const auto p = list.find(points, 0.5 * kCutoff);
    pairs = p.size();
    benchmark::DoNotOptimize(p.data());
  }
  st.counters["pairs_per_box"] = double(pairs) / double(n);
  st.counters["searches_per_call"] = double(list.searches()) / double(list.calls());
  st.SetLabel(skin > 0 ? "skin 2 r" : "skin 0 (fresh search per call)");
}
BENCHMARK(BM_VerletPairs)
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
