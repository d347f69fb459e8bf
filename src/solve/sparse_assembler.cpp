#include "solve/sparse_assembler.hpp"

#include <algorithm>

namespace sectio::solve {

SparseAssembler::SparseAssembler(int n, std::size_t pending_limit)
    : k_(n, n), pending_limit_(std::max<std::size_t>(pending_limit, 1)) {
  k_.makeCompressed();
}

void SparseAssembler::begin() {
  std::fill(k_.valuePtr(), k_.valuePtr() + k_.nonZeros(), 0.0);
  pending_.clear();
}

void SparseAssembler::add(const std::vector<int>& index, const Eigen::MatrixXd& k) {
  sorted_.clear();
  for (int a = 0; a < static_cast<int>(index.size()); ++a)
    if (index[a] >= 0) sorted_.emplace_back(index[a], a);
  std::sort(sorted_.begin(), sorted_.end());
  const int* outer = k_.outerIndexPtr();
  const int* inner = k_.innerIndexPtr();
  double* value = k_.valuePtr();
  for (const auto& [col, b] : sorted_) {
    // Rows of the block in increasing order: each search starts where the last one ended.
    const int* pos = inner + outer[col];
    const int* end = inner + outer[col + 1];
    for (const auto& [row, a] : sorted_) {
      pos = std::lower_bound(pos, end, row);
      if (pos != end && *pos == row) {
        value[pos - inner] += k(a, b);
      } else {
        pending_.emplace_back(row, col, k(a, b));
      }
    }
    if (pending_.size() >= pending_limit_) {
      merge_pending();
      // The pattern moved: the pointers above are stale for the next column.
      outer = k_.outerIndexPtr();
      inner = k_.innerIndexPtr();
      value = k_.valuePtr();
    }
  }
}

const Eigen::SparseMatrix<double>& SparseAssembler::finish() {
  if (!pending_.empty()) merge_pending();
  return k_;
}

void SparseAssembler::merge_pending() {
  if (pending_.empty()) return;
  ++growths_;
  Eigen::SparseMatrix<double> extra(k_.rows(), k_.cols());
  extra.setFromTriplets(pending_.begin(), pending_.end());
  pending_.clear();
  // The sum keeps the union of both patterns, zero values included.
  Eigen::SparseMatrix<double> sum = k_ + extra;
  k_ = std::move(sum);
  k_.makeCompressed();
}

}  // namespace sectio::solve
