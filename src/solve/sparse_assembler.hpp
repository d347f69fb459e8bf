#pragma once
// Assembles a sparse matrix from dense element blocks straight into compressed-column
// storage whose sparsity pattern is kept from one assembly to the next (Newton iterations
// of a model share it; it grows only when the pair search finds new element pairs).
//
// Why not a triplet list: a 10,000-fibre network inserts 5e8 entries per tangent (36 x 36
// per element pair) into 1.7e8 nonzeros; as triplets that is 8.5 GB plus the compressed
// copy setFromTriplets builds, here it is the matrix alone (BENCHMARKS.md, "Networks at
// scale"). Entries outside the pattern are kept as triplets and merged in chunks, so the
// first assembly also stays near the size of the matrix.
//
// The sums are made in insertion order, so the result bits depend only on the order of the
// add() calls (the model adds in a fixed order whatever the number of threads).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <utility>
#include <vector>

namespace sectio::solve {

class SparseAssembler {
 public:
  explicit SparseAssembler(int n, std::size_t pending_limit = std::size_t(1) << 24);

  // Drops the pattern: the next assembly builds it from its own entries.
  void forget_pattern();
  // Starts an assembly: every value of the pattern becomes zero, the pattern stays.
  void begin();
  // Adds k(a, b) at (index[a], index[b]) for every a, b with index[a], index[b] >= 0
  // (negative indices, constrained dofs, are skipped). Indices may repeat.
  void add(const std::vector<int>& index, const Eigen::MatrixXd& k);
  // Merges the entries that fell outside the pattern and returns the matrix (compressed).
  const Eigen::SparseMatrix<double>& finish();

  const Eigen::SparseMatrix<double>& matrix() const { return k_; }
  // How many merges have grown the pattern (it starts empty, so the first assembly of a
  // non-zero matrix counts at least one).
  int pattern_growths() const { return growths_; }

 private:
  void merge_pending();

  Eigen::SparseMatrix<double> k_;
  std::vector<Eigen::Triplet<double>> pending_;
  std::size_t pending_limit_;
  int growths_ = 0;
  std::vector<std::pair<int, int>> sorted_;  // (index, local position) of one block
};

}  // namespace sectio::solve
