// Issue 5: the tangent assembler (solve/sparse_assembler.hpp) that keeps its sparsity
// pattern across Newton iterations. Against Eigen's setFromTriplets on the same blocks:
// random blocks with repeated and constrained (-1) indices, a merge limit small enough to
// merge in the middle of a block, a second assembly inside the kept pattern, a pattern
// that grows by one block and an assembly that leaves part of the pattern untouched.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "solve/sparse_assembler.hpp"

namespace {

using sectio::solve::SparseAssembler;
using SpMat = Eigen::SparseMatrix<double>;

struct Block {
  std::vector<int> index;
  Eigen::MatrixXd k;
};

std::vector<Block> random_blocks(int n, int count, std::mt19937& rng) {
  std::uniform_int_distribution<int> size(1, 12), idx(-1, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  std::vector<Block> out(count);
  for (Block& b : out) {
    b.index.resize(size(rng));
    for (int& i : b.index) i = idx(rng);  // -1 = constrained, repeats happen
    b.k.resize(b.index.size(), b.index.size());
    for (int c = 0; c < b.k.cols(); ++c)
      for (int r = 0; r < b.k.rows(); ++r) b.k(r, c) = val(rng);
  }
  return out;
}

SpMat by_triplets(int n, const std::vector<Block>& blocks) {
  std::vector<Eigen::Triplet<double>> t;
  for (const Block& b : blocks)
    for (std::size_t a = 0; a < b.index.size(); ++a)
      for (std::size_t c = 0; c < b.index.size(); ++c)
        if (b.index[a] >= 0 && b.index[c] >= 0) t.emplace_back(b.index[a], b.index[c], b.k(a, c));
  SpMat m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

const SpMat& assemble(SparseAssembler& s, const std::vector<Block>& blocks) {
  s.begin();
  for (const Block& b : blocks) s.add(b.index, b.k);
  return s.finish();
}

// Sums of up to a few dozen terms of size 1 in another order: 1e-13 is far above round-off
// and far below any misplaced entry (size ~ 1).
double difference(const SpMat& a, const SpMat& b) {
  return (Eigen::MatrixXd(a) - Eigen::MatrixXd(b)).cwiseAbs().maxCoeff();
}

TEST(SparseAssembler, MatchesTripletsAndKeepsItsPattern) {
  std::mt19937 rng(7);
  const int n = 60;
  const std::vector<Block> blocks = random_blocks(n, 200, rng);
  const SpMat ref = by_triplets(n, blocks);
  for (std::size_t limit : {std::size_t(5), std::size_t(1) << 24}) {
    SparseAssembler s(n, limit);
    const SpMat first = assemble(s, blocks);
    EXPECT_LT(difference(first, ref), 1e-13) << "limit " << limit;
    const int growths = s.pattern_growths();
    EXPECT_GE(growths, 1);
    // The second assembly finds every entry in the pattern: no growth, same matrix.
    const SpMat& second = assemble(s, blocks);
    EXPECT_EQ(s.pattern_growths(), growths);
    EXPECT_EQ(second.nonZeros(), ref.nonZeros());
    EXPECT_LT(difference(second, ref), 1e-13);
    EXPECT_TRUE(second.isCompressed());
  }
}

TEST(SparseAssembler, PatternGrowsWithNewBlocksAndKeepsOldEntriesAsZeros) {
  std::mt19937 rng(11);
  const int n = 400;  // sparse enough that the extra block below adds new entries
  std::vector<Block> blocks = random_blocks(n, 30, rng);
  SparseAssembler s(n);
  assemble(s, blocks);
  const int growths = s.pattern_growths();
  // A new pair appears: the pattern grows once, the values are those of all blocks.
  Block extra{{3, 399, 17, -1}, Eigen::MatrixXd::Constant(4, 4, 2.5)};
  ASSERT_EQ(s.matrix().coeff(3, 399), 0.0);
  blocks.push_back(extra);
  EXPECT_LT(difference(assemble(s, blocks), by_triplets(n, blocks)), 1e-13);
  EXPECT_EQ(s.pattern_growths(), growths + 1);
  // It disappears again: its entries stay in the pattern with value zero.
  blocks.pop_back();
  const long nnz = s.matrix().nonZeros();
  const SpMat& m = assemble(s, blocks);
  EXPECT_EQ(m.nonZeros(), nnz);
  EXPECT_EQ(s.pattern_growths(), growths + 1);
  EXPECT_LT(difference(m, by_triplets(n, blocks)), 1e-13);
}

TEST(SparseAssembler, SameInsertionOrderGivesTheSameBits) {
  std::mt19937 rng(3);
  const int n = 50;
  const std::vector<Block> blocks = random_blocks(n, 300, rng);
  SparseAssembler a(n, 17), b(n, 17);
  const SpMat& ma = assemble(a, blocks);
  const SpMat& mb = assemble(b, blocks);
  ASSERT_EQ(ma.nonZeros(), mb.nonZeros());
  for (long i = 0; i < ma.nonZeros(); ++i) ASSERT_EQ(ma.valuePtr()[i], mb.valuePtr()[i]);
}

TEST(SparseAssembler, EmptyAndFullyConstrainedBlocks) {
  SparseAssembler s(4);
  s.begin();
  s.add({-1, -1}, Eigen::MatrixXd::Ones(2, 2));
  EXPECT_EQ(s.finish().nonZeros(), 0);
  EXPECT_EQ(s.pattern_growths(), 0);
  s.begin();
  s.add({2}, Eigen::MatrixXd::Constant(1, 1, 4.0));
  EXPECT_EQ(s.finish().coeff(2, 2), 4.0);
}

}  // namespace
