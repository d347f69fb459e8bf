#include "solve/sparse_assembler.hpp"

#include <algorithm>

namespace sectio::solve {

SparseAssembler::SparseAssembler(int n, std::size_t pending_limit)
    : k_(n, n), pending_limit_(std::max<std::size_t>(pending_limit, 1)) {
  k_.makeCompressed();
}

void SparseAssembler::forget_pattern() {
  k_ = Eigen::SparseMatrix<double>(k_.rows(), k_.cols());
  k_.makeCompressed();
  pending_.clear();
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
  extra.setFromTriplets(pending_.begin(), pending_.end());  // sorted, duplicates summed
  pending_.clear();
  // The union of the two patterns, column by column, allocated once at its exact size:
  // Eigen's k_ + extra grows its storage by doubling, 3x the matrix at the peak (11 GB
  // for the 10,000-fibre network), this holds the old and the new matrix only.
  const Eigen::Index n = k_.outerSize();
  auto merge_column = [&](Eigen::Index c, auto&& emit) {
    Eigen::SparseMatrix<double>::InnerIterator a(k_, c), b(extra, c);
    while (a || b) {
      if (b && (!a || b.index() < a.index())) {
        emit(b.index(), b.value());
        ++b;
      } else if (a && (!b || a.index() < b.index())) {
        emit(a.index(), a.value());
        ++a;
      } else {
        emit(a.index(), a.value() + b.value());
        ++a;
        ++b;
      }
    }
  };
  Eigen::Index total = 0;
  for (Eigen::Index c = 0; c < n; ++c) merge_column(c, [&](Eigen::Index, double) { ++total; });
  Eigen::SparseMatrix<double> merged(k_.rows(), k_.cols());
  merged.resizeNonZeros(total);
  int* outer = merged.outerIndexPtr();
  int* inner = merged.innerIndexPtr();
  double* value = merged.valuePtr();
  Eigen::Index at = 0;
  outer[0] = 0;
  for (Eigen::Index c = 0; c < n; ++c) {
    merge_column(c, [&](Eigen::Index r, double v) {
      inner[at] = static_cast<int>(r);
      value[at] = v;
      ++at;
    });
    outer[c + 1] = static_cast<int>(at);
  }
  k_.swap(merged);
}

}  // namespace sectio::solve
