#pragma once
// An exception may not leave an OpenMP parallel region (the runtime calls std::terminate:
// e.g. std::bad_alloc in an element's tangent under a memory limit). Loop bodies catch it
// into this, and it is rethrown after the loop: the one of the lowest iteration, so the
// message does not depend on the number of threads.
//   ParallelErrors errors;
//   #pragma omp parallel for
//   for (int i = 0; i < n; ++i) try { ... } catch (...) { errors.keep(i); }
//   errors.rethrow();
#include <exception>
#include <mutex>

namespace sectio::model {

class ParallelErrors {
 public:
  // In the catch block of iteration i.
  void keep(int i) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_ || i < index_) {
      error_ = std::current_exception();
      index_ = i;
    }
  }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
  int index_ = 0;
};

}  // namespace sectio::model
