// Pair search (issue 4): the binned search must return exactly what testing every pair
// returns, for any box set (sizes over decades, flat and point boxes, boxes touching exactly,
// boxes spanning everything, far outliers), sorted and each pair once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "interaction/pair_search.hpp"

namespace si = sectio::interaction;
using Eigen::Vector3d;
using Pairs = std::vector<std::pair<int, int>>;
using PairSet = std::set<std::pair<int, int>>;

namespace {

enum class Kind { Uniform, LogSizes, Flat, Points, Lattice, Huge, Outliers, Identical, Count };

// n random boxes of the given kind in a cube whose side grows with n (about fixed density).
std::vector<si::Box> random_boxes(std::mt19937& g, int n, Kind kind) {
  std::uniform_real_distribution<double> u(0, 1);
  const double side = 1.5 * std::cbrt(double(std::max(n, 1)));
  std::vector<si::Box> boxes;
  for (int i = 0; i < n; ++i) {
    const Vector3d c(side * u(g), side * u(g), side * u(g));
    Vector3d half = Vector3d::Constant(0.0);
    switch (kind) {
      case Kind::Uniform:
        half = Vector3d(u(g), u(g), u(g));
        break;
      case Kind::LogSizes:  // extents over four decades, anisotropic
        for (int a = 0; a < 3; ++a) half(a) = std::pow(10.0, -3 + 4 * u(g));
        break;
      case Kind::Flat:  // one or two axes of zero extent: flat and needle boxes
        half = Vector3d(u(g), u(g), u(g));
        half(int(3 * u(g)) % 3) = 0;
        if (u(g) < 0.3) half(int(3 * u(g)) % 3) = 0;
        break;
      case Kind::Points:
        break;
      case Kind::Lattice: {  // integer corners and extents: many faces, edges, corners touch
        si::Box b;
        const int k = std::max(2, int(side / 2));
        for (int a = 0; a < 3; ++a) {
          b.lo(a) = std::floor(k * u(g));
          b.hi(a) = b.lo(a) + std::floor(3 * u(g));
        }
        boxes.push_back(b);
        continue;
      }
      case Kind::Huge:  // a few boxes spanning everything, up to the largest doubles
        half = Vector3d(u(g), u(g), u(g));
        if (u(g) < 0.05) {
          const double big = u(g) < 0.5 ? 1e300 : std::numeric_limits<double>::max();
          boxes.push_back({Vector3d::Constant(-big), Vector3d::Constant(big)});
          continue;
        }
        break;
      case Kind::Outliers:  // a dense cluster and a few boxes very far away
        half = Vector3d(u(g), u(g), u(g));
        if (u(g) < 0.03) {
          const double far = u(g) < 0.5 ? 1e12 : -1e200;
          boxes.push_back({Vector3d::Constant(far) - half, Vector3d::Constant(far) + half});
          continue;
        }
        break;
      case Kind::Identical:
        boxes.push_back({Vector3d(0, 1, 2), Vector3d(1, 1, 3)});
        continue;
      case Kind::Count:
        break;
    }
    boxes.push_back({c - half, c + half});
  }
  return boxes;
}

bool strictly_sorted(const Pairs& p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k].first >= p[k].second) return false;
    if (k > 0 && !(p[k - 1] < p[k])) return false;
  }
  return true;
}

}  // namespace

TEST(PairSearch, EqualsBruteForceOnRandomSets) {
  int compared = 0;
  std::size_t pairs = 0;
  for (int seed = 0; seed < 400; ++seed) {
    std::mt19937 g(seed);
    const Kind kind = Kind(seed % int(Kind::Count));
    const int n = int(std::uniform_int_distribution<int>(0, 600)(g));
    const auto boxes = random_boxes(g, n, kind);
    const Pairs fast = si::overlapping_pairs(boxes);
    const Pairs ref = si::overlapping_pairs_brute_force(boxes);
    ASSERT_EQ(fast, ref) << "seed " << seed << " kind " << int(kind) << " n " << n;
    ASSERT_TRUE(strictly_sorted(fast));
    ++compared;
    pairs += ref.size();
  }
  EXPECT_EQ(compared, 400);
  EXPECT_GT(pairs, 10000u);  // the sets are not trivially empty
}

// A few boxes and one far away: the grid table is then only 4-6 slots wide per axis, so
// boxes spanning several cells meet again in slots shared by different cells (the periodic
// wrap). Unit cubes set the cell size to 1; at most 3 boxes are 3.2 long on one axis and
// span 4 cells. Each pair must still come out once.
TEST(PairSearch, EqualsBruteForceWhenTableSlotsAreShared) {
  std::size_t pairs = 0;
  for (int seed = 0; seed < 3000; ++seed) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<double> u(0, 6);
    const int n = 4 + seed % 10;
    std::vector<si::Box> boxes;
    for (int i = 0; i < n; ++i) {
      const Vector3d lo(u(g), u(g), u(g));
      Vector3d extent = Vector3d::Ones();
      if (i < 3) extent(seed % 3) = 3.2;
      boxes.push_back({lo, lo + extent});
    }
    boxes.insert(boxes.begin() + seed % n,
                 si::Box{Vector3d::Constant(1e6), Vector3d::Constant(1e6 + 1)});
    const Pairs ref = si::overlapping_pairs_brute_force(boxes);
    ASSERT_EQ(si::overlapping_pairs(boxes), ref) << "seed " << seed;
    pairs += ref.size();
  }
  EXPECT_GT(pairs, 4000u);  // about 1.5 overlapping pairs per set
}

TEST(PairSearch, EqualsBruteForceOnALargeSet) {
  std::mt19937 g(7);
  const auto boxes = random_boxes(g, 20000, Kind::Uniform);
  const Pairs fast = si::overlapping_pairs(boxes);
  EXPECT_GT(fast.size(), 20000u);
  EXPECT_EQ(fast, si::overlapping_pairs_brute_force(boxes));
}

TEST(PairSearch, TouchingCountsAndAHairlineGapDoesNot) {
  const si::Box unit{Vector3d(0, 0, 0), Vector3d(1, 1, 1)};
  const Vector3d dirs[] = {Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1),
                           Vector3d(1, 1, 0), Vector3d(1, 1, 1), Vector3d(-1, 1, -1)};
  for (const Vector3d& d : dirs) {
    // Face, edge or corner contact at exactly one unit shift.
    const si::Box touching{unit.lo + d, unit.hi + d};
    EXPECT_EQ(si::overlapping_pairs({unit, touching}), (Pairs{{0, 1}}));
    // Shifted by one ulp further along the first nonzero axis: apart.
    si::Box apart = touching;
    const int a = d(0) != 0 ? 0 : d(1) != 0 ? 1 : 2;
    const double inf = std::numeric_limits<double>::infinity();
    apart.lo(a) = std::nextafter(apart.lo(a), d(a) > 0 ? inf : -inf);
    apart.hi(a) = std::nextafter(apart.hi(a), d(a) > 0 ? inf : -inf);
    EXPECT_TRUE(si::overlapping_pairs({unit, apart}).empty());
    EXPECT_TRUE(si::overlapping_pairs_brute_force({unit, apart}).empty());
  }
  // Degenerate boxes: a point on a face, a flat box lying in a face.
  const si::Box point{Vector3d(1, 0.5, 1), Vector3d(1, 0.5, 1)};  // on an edge
  const si::Box flat{Vector3d(0, 0, 1), Vector3d(1, 1, 1)};
  EXPECT_EQ(si::overlapping_pairs({unit, point, flat}), (Pairs{{0, 1}, {0, 2}, {1, 2}}));
}

TEST(PairSearch, SkipPredicateExcludesPairsOfTheSameBeam) {
  // 60 "beams" of 8 consecutive elements each, boxes along random chains.
  std::mt19937 g(3);
  std::normal_distribution<double> nd(0, 1);
  std::vector<si::Box> boxes;
  for (int b = 0; b < 60; ++b) {
    Vector3d x(10 * nd(g), 10 * nd(g), 10 * nd(g));
    for (int e = 0; e < 8; ++e) {
      const Vector3d y = x + Vector3d(nd(g), nd(g), nd(g));
      boxes.push_back(si::bounding_box({x, y}, 0.5));
      x = y;
    }
  }
  const auto same_beam = [](int i, int j) { return i / 8 == j / 8; };
  PairSet asked;
  const auto recording = [&](int i, int j) {
    asked.insert({i, j});
    EXPECT_LT(i, j);
    return same_beam(i, j);
  };
  const Pairs fast = si::overlapping_pairs(boxes, recording);
  const Pairs all = si::overlapping_pairs(boxes);
  EXPECT_EQ(fast, si::overlapping_pairs_brute_force(boxes, same_beam));
  // The predicate saw exactly the overlapping pairs, and removed exactly the same-beam ones.
  EXPECT_EQ(asked, PairSet(all.begin(), all.end()));
  int removed = 0;
  for (const auto& [i, j] : all) removed += same_beam(i, j);
  EXPECT_GT(removed, 60 * 7 - 1);  // at least every neighbour pair within a beam
  EXPECT_EQ(fast.size() + removed, all.size());
  for (const auto& [i, j] : fast) EXPECT_FALSE(same_beam(i, j));
}

TEST(PairSearch, EmptyAndSingleInput) {
  EXPECT_TRUE(si::overlapping_pairs({}).empty());
  EXPECT_TRUE(si::overlapping_pairs_brute_force({}).empty());
  const si::Box b{Vector3d(0, 0, 0), Vector3d(1, 1, 1)};
  EXPECT_TRUE(si::overlapping_pairs({b}).empty());
  EXPECT_EQ(si::overlapping_pairs({b, b}), (Pairs{{0, 1}}));
}

TEST(PairSearch, HugeBoxesSpanningEverything) {
  const double big = std::numeric_limits<double>::max();
  std::vector<si::Box> boxes;
  for (int i = 0; i < 50; ++i)
    boxes.push_back({Vector3d::Constant(3 * i), Vector3d::Constant(3 * i + 1)});
  boxes.push_back({Vector3d::Constant(-big), Vector3d::Constant(big)});  // hi - lo overflows
  boxes.insert(boxes.begin() + 10, si::Box{Vector3d::Constant(-1e300), Vector3d::Constant(1e300)});
  const Pairs p = si::overlapping_pairs(boxes);
  EXPECT_EQ(p, si::overlapping_pairs_brute_force(boxes));
  EXPECT_EQ(p.size(), 2u * 50 + 1);  // both huge boxes meet all boxes, the others are apart
  // Only huge boxes: every pair.
  const std::vector<si::Box> all_huge(5, boxes.back());
  EXPECT_EQ(si::overlapping_pairs(all_huge).size(), 10u);
}

TEST(PairSearch, NonFiniteOrInvertedBoxIsRejectedWithItsIndex) {
  std::vector<si::Box> boxes(5, si::Box{Vector3d(0, 0, 0), Vector3d(1, 1, 1)});
  const auto expect_error = [](const std::vector<si::Box>& b, const std::string& what) {
    for (const bool brute : {false, true}) {
      try {
        brute ? si::overlapping_pairs_brute_force(b) : si::overlapping_pairs(b);
        ADD_FAILURE() << "no exception for " << what;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      }
    }
  };
  auto nan = boxes;
  nan[3].lo.y() = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, "box 3 has a non-finite coordinate");
  auto inf = boxes;
  inf[4].hi.z() = std::numeric_limits<double>::infinity();
  expect_error(inf, "box 4 has a non-finite coordinate");
  auto inverted = boxes;
  inverted[2].lo.x() = 2;
  expect_error(inverted, "box 2 has lo > hi on x");
  nan.resize(1);  // a single bad box is checked too
  nan[0].hi.x() = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, "box 0 has a non-finite coordinate");
}

TEST(PairSearch, DeterministicAndIndependentOfInputOrder) {
  std::mt19937 g(11);
  const auto boxes = random_boxes(g, 3000, Kind::LogSizes);
  const Pairs p = si::overlapping_pairs(boxes);
  EXPECT_EQ(p, si::overlapping_pairs(boxes));
  // Reversed input: the same pairs under the index map i -> n - 1 - i.
  const int n = int(boxes.size());
  const std::vector<si::Box> reversed(boxes.rbegin(), boxes.rend());
  PairSet mapped;
  for (const auto& [i, j] : si::overlapping_pairs(reversed)) mapped.insert({n - 1 - j, n - 1 - i});
  EXPECT_EQ(mapped, PairSet(p.begin(), p.end()));
}

// Each thread has its own scratch arrays; a predicate may itself search (it runs after the
// search is done with them).
TEST(PairSearch, ConcurrentAndReentrantCallsAgree) {
  std::vector<std::vector<si::Box>> sets;
  std::vector<Pairs> expected;
  for (int t = 0; t < 4; ++t) {
    std::mt19937 g(100 + t);
    sets.push_back(random_boxes(g, 2000 + 500 * t, Kind(t % 3)));
    expected.push_back(si::overlapping_pairs_brute_force(sets.back()));
  }
  std::vector<Pairs> got(sets.size());
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < sets.size(); ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep) got[t] = si::overlapping_pairs(sets[t]);
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(got, expected);

  int inner_calls = 0;
  const auto searching_skip = [&](int i, int j) {
    ++inner_calls;
    return si::overlapping_pairs({sets[0][i], sets[0][j]}).empty();  // never skips
  };
  EXPECT_EQ(si::overlapping_pairs(sets[0], searching_skip), expected[0]);
  EXPECT_EQ(inner_calls, int(expected[0].size()));
}

TEST(PairSearch, BoundingBoxOfPointsWithMargin) {
  const si::Box b =
      si::bounding_box({Vector3d(1, -2, 3), Vector3d(-1, 4, 3), Vector3d(0, 0, 5)}, 0.25);
  EXPECT_EQ(b.lo, Vector3d(-1.25, -2.25, 2.75));
  EXPECT_EQ(b.hi, Vector3d(1.25, 4.25, 5.25));
  const si::Box p = si::bounding_box({Vector3d(1, 2, 3)}, 0);
  EXPECT_EQ(p.lo, p.hi);
  EXPECT_THROW(si::bounding_box({}, 1), std::invalid_argument);
  EXPECT_THROW(si::bounding_box({Vector3d(0, 0, 0)}, -1), std::invalid_argument);
  EXPECT_THROW(si::bounding_box({Vector3d(0, 0, 0)}, std::nan("")), std::invalid_argument);
  try {
    si::bounding_box({Vector3d(0, 0, 0), Vector3d(0, std::nan(""), 0)}, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
}
