#pragma once
#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

namespace sectio::solve {

// The sparsity pattern of a compressed matrix, to tell when a symbolic analysis (or a
// distributed matrix's layout) can be reused: the same number of nonzeros is not enough
// (a pair search may swap entries).
class SparsityPattern {
 public:
  // True if k has the stored pattern; otherwise stores k's.
  bool same_as(const Eigen::SparseMatrix<double>& k) {
    const Eigen::Index n = k.outerSize(), nnz = k.nonZeros();
    const bool same = valid_ && rows_ == k.rows() && outer_.size() == std::size_t(n + 1) &&
                      inner_.size() == std::size_t(nnz) &&
                      std::equal(outer_.begin(), outer_.end(), k.outerIndexPtr()) &&
                      std::equal(inner_.begin(), inner_.end(), k.innerIndexPtr());
    if (!same) {
      rows_ = k.rows();
      outer_.assign(k.outerIndexPtr(), k.outerIndexPtr() + n + 1);
      inner_.assign(k.innerIndexPtr(), k.innerIndexPtr() + nnz);
      valid_ = true;
    }
    return same;
  }
  void invalidate() { valid_ = false; }

 private:
  bool valid_ = false;
  Eigen::Index rows_ = 0;
  std::vector<int> outer_, inner_;
};

}  // namespace sectio::solve
