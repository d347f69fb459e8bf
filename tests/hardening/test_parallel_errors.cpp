// Hardening: an exception thrown inside an OpenMP loop body (std::bad_alloc in an element's
// tangent under a memory limit, say) reaches the caller as that exception, from the lowest
// iteration that threw, instead of std::terminate (model/parallel_errors.hpp; issue 20.3).
#include <gtest/gtest.h>

#include <new>
#include <stdexcept>
#include <string>

#include "model/parallel_errors.hpp"

using sectio::model::ParallelErrors;

namespace {
// A parallel loop of n iterations in which iterations `a` and `b` throw.
void loop(int n, int a, int b) {
  ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) try {
    if (i == a) throw std::runtime_error("iteration " + std::to_string(i));
    if (i == b) throw std::bad_alloc();
  } catch (...) {
    errors.keep(i);
  }
  errors.rethrow();
}
}  // namespace

TEST(ParallelErrors, TheLowestIterationsExceptionLeavesTheLoop) {
  for (int repeat = 0; repeat < 20; ++repeat) {  // whatever the threads' order
    try {
      loop(1000, 731, 977);
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "iteration 731");
    }
    EXPECT_THROW(loop(1000, 999, 13), std::bad_alloc);
  }
  EXPECT_NO_THROW(loop(1000, -1, -1));
}
