// The Verlet list of the pair search (issue 16.3): at every call the same pairs, in the same
// order, as a fresh overlapping_pairs of the exact boxes, while points drift; far fewer
// candidate searches than calls for small motions; a point moving more than half the skin
// triggers a new search, one moving a little less does not; a zero skin searches every time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>

#include "interaction/pair_search.hpp"

namespace {

using namespace sectio::interaction;
using Vec3 = Eigen::Vector3d;
using Points = std::vector<std::vector<Vec3>>;

// n random straight "elements" of 4 points each, length ~1, in a cube of side `side`.
Points make_points(int n, double side, std::mt19937& g) {
  std::uniform_real_distribution<double> u(0, 1), v(-1, 1);
  Points p(n);
  for (auto& e : p) {
    const Vec3 c(side * u(g), side * u(g), side * u(g));
    const Vec3 d = Vec3(v(g), v(g), v(g)).normalized();
    for (int k = 0; k < 4; ++k) e.push_back(c + (k / 3.0 - 0.5) * d);
  }
  return p;
}

std::vector<std::pair<int, int>> fresh(const Points& p, double margin,
                                       const std::function<bool(int, int)>& skip = {}) {
  std::vector<Box> boxes;
  for (const auto& e : p) boxes.push_back(bounding_box(e, margin));
  return overlapping_pairs(boxes, skip);
}

TEST(VerletPairs, SamePairsAsAFreshSearchWhilePointsDrift) {
  std::mt19937 g(3);
  std::normal_distribution<double> n(0, 1);
  Points p = make_points(400, 6.0, g);
  const double margin = 0.2, skin = 0.2;
  VerletPairs list(skin);
  const auto skip = [](int i, int j) { return (i + j) % 7 == 0; };
  std::size_t total = 0;
  for (int call = 0; call < 60; ++call) {
    const auto expected = fresh(p, margin, skip);
    EXPECT_EQ(list.find(p, margin, skip), expected) << "call " << call;
    total += expected.size();
    // Drift: ~0.01 per call and point (so about 10 calls per half skin).
    for (auto& e : p)
      for (auto& x : e) x += 0.006 * Vec3(n(g), n(g), n(g));
  }
  EXPECT_GT(total, 60u * 100u) << "too few pairs for a meaningful test";
  EXPECT_EQ(list.calls(), 60);
  EXPECT_GE(list.searches(), 2) << "the drift never triggered a new search";
  EXPECT_LE(list.searches(), 20) << "the skin saved no searches";
  std::cout << "60 calls, " << list.searches() << " candidate searches, " << list.candidates()
            << " candidates for " << fresh(p, margin, skip).size() << " pairs\n";
}

TEST(VerletPairs, APointMovingMoreThanHalfTheSkinTriggersASearch) {
  std::mt19937 g(8);
  Points p = make_points(200, 4.0, g);
  const double margin = 0.1, skin = 0.4;
  VerletPairs list(skin);
  EXPECT_EQ(list.find(p, margin), fresh(p, margin));
  EXPECT_EQ(list.searches(), 1);
  // One point 0.99 x half the skin away from where it was: no new search, same pairs.
  Points q = p;
  q[17][2] += Vec3(0.6, 0.0, 0.8) * (0.99 * 0.5 * skin);
  EXPECT_EQ(list.find(q, margin), fresh(q, margin));
  EXPECT_EQ(list.searches(), 1);
  // 1.01 x half the skin: a new search.
  q = p;
  q[17][2] += Vec3(0.6, 0.0, 0.8) * (1.01 * 0.5 * skin);
  EXPECT_EQ(list.find(q, margin), fresh(q, margin));
  EXPECT_EQ(list.searches(), 2);
  // Measured from the last search, not from the last call: two moves of 0.3 x skin each.
  Points r = q;
  r[40][0].x() += 0.3 * skin;
  EXPECT_EQ(list.find(r, margin), fresh(r, margin));
  EXPECT_EQ(list.searches(), 2);
  r[40][0].x() += 0.3 * skin;
  EXPECT_EQ(list.find(r, margin), fresh(r, margin));
  EXPECT_EQ(list.searches(), 3);
  // A move that creates a pair far from any candidate: a whole element jumps next to another.
  Points s = r;
  const Vec3 shift = r[5][0] - r[6][0] + Vec3(0.05, 0, 0);
  for (auto& x : s[6]) x += shift;
  const auto expected = fresh(s, margin);
  EXPECT_NE(std::find(expected.begin(), expected.end(), std::pair<int, int>(5, 6)), expected.end());
  EXPECT_EQ(list.find(s, margin), expected);
  EXPECT_EQ(list.searches(), 4);
  // Another margin, number of boxes or of points: a new search.
  EXPECT_EQ(list.find(s, 2 * margin), fresh(s, 2 * margin));
  EXPECT_EQ(list.searches(), 5);
  s.pop_back();
  EXPECT_EQ(list.find(s, 2 * margin), fresh(s, 2 * margin));
  EXPECT_EQ(list.searches(), 6);
  s[3].pop_back();
  EXPECT_EQ(list.find(s, 2 * margin), fresh(s, 2 * margin));
  EXPECT_EQ(list.searches(), 7);
}

TEST(VerletPairs, ZeroSkinSearchesEveryCallAndBadInputIsRefused) {
  std::mt19937 g(2);
  Points p = make_points(50, 2.0, g);
  VerletPairs list(0.0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(list.find(p, 0.1), fresh(p, 0.1));
  EXPECT_EQ(list.searches(), 3);
  // A non-finite point is refused as by bounding_box (not hidden by the candidate list).
  VerletPairs skinned(0.5);
  EXPECT_EQ(skinned.find(p, 0.1), fresh(p, 0.1));
  p[4][1].y() = std::nan("");
  EXPECT_THROW(skinned.find(p, 0.1), std::invalid_argument);
  VerletPairs bad(-1.0);
  EXPECT_THROW(bad.find(p, 0.1), std::invalid_argument);
}

}  // namespace
