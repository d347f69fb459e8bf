#include "potential/sampled_potential.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace sectio::potential {

SampledPotential::SampledPotential(std::vector<double> x, std::vector<double> phi, double smoothing)
    : x_(std::move(x)), y_(std::move(phi)), smoothing_(smoothing) {
  const std::size_t n = x_.size();
  if (y_.size() != n) throw SampleError("as many x as Phi values are needed", -1);
  if (n < kMinSamples)
    throw SampleError("a table needs at least " + std::to_string(kMinSamples) +
                          " samples (a cubic spline with not-a-knot ends), got " +
                          std::to_string(n),
                      -1);
  if (n > kMaxSamples)
    throw SampleError(
        "a table has at most " + std::to_string(kMaxSamples) + " samples, got " + std::to_string(n),
        -1);
  double largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::ostringstream m;
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      m << "sample " << i << ": x and Phi must be finite numbers";
      throw SampleError(m.str(), int(i));
    }
    if (i == 0 && !(x_[0] > 0)) {
      m << "sample 0: x must be > 0 (a distance), got " << x_[0];
      throw SampleError(m.str(), 0);
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      m << "sample " << i << ": x must increase strictly (x = " << x_[i] << " after " << x_[i - 1]
        << ")";
      throw SampleError(m.str(), int(i));
    }
    largest = std::max(largest, std::abs(y_[i]));
  }
  if (std::abs(y_.back()) > kTailTolerance * largest) {
    std::ostringstream m;
    m << "sample " << n - 1 << ": beyond the last sample Phi = 0 (a cutoff), so the samples must "
      << "decay: |Phi| at the last sample (" << std::abs(y_.back()) << ") must be at most "
      << kTailTolerance << " of the largest |Phi| (" << largest
      << "); sample further out or end with Phi = 0";
    throw SampleError(m.str(), int(n - 1));
  }

  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = x_[i + 1] - x_[i];
  const Eigen::Index size = Eigen::Index(n);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(size);  // Phi'' at the samples
  if (!(smoothing >= 0) || !std::isfinite(smoothing))
    throw SampleError("smoothing must be a finite number >= 0", -1);
  if (smoothing == 0) {
    // Interpolation: continuity of Phi' at the interior samples, and not-a-knot (Phi'''
    // continuous) at samples 1 and n-2.
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
    t.emplace_back(0, 0, h[1]);
    t.emplace_back(0, 1, -(h[0] + h[1]));
    t.emplace_back(0, 2, h[0]);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      t.emplace_back(int(i), int(i - 1), h[i - 1]);
      t.emplace_back(int(i), int(i), 2.0 * (h[i - 1] + h[i]));
      t.emplace_back(int(i), int(i + 1), h[i]);
      rhs(Eigen::Index(i)) = 6.0 * ((y_[i + 1] - y_[i]) / h[i] - (y_[i] - y_[i - 1]) / h[i - 1]);
    }
    const std::size_t L = n - 1;
    t.emplace_back(int(L), int(L - 2), h[L - 1]);
    t.emplace_back(int(L), int(L - 1), -(h[L - 2] + h[L - 1]));
    t.emplace_back(int(L), int(L), h[L - 2]);
    Eigen::SparseMatrix<double> A(size, size);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) throw SampleError("the spline system is singular", -1);
    M = lu.solve(rhs);
  } else {
    // Smoothing (Reinsch): the natural cubic spline S minimizing
    //   sum_i (Phi_i - S(x_i))^2 + smoothing * integral S''^2 dx,
    // from (R + a Q^T Q) gamma = Q^T y, S(x_i) = y - a Q gamma, gamma = S'' at the interior
    // samples (Green & Silverman, Nonparametric Regression and GLMs, 1994, section 2.3).
    const Eigen::Index m = size - 2;
    std::vector<Eigen::Triplet<double>> q, r;
    for (Eigen::Index k = 0; k < m; ++k) {  // interior sample k + 1
      const double h0 = h[std::size_t(k)], h1 = h[std::size_t(k) + 1];
      q.emplace_back(k, k, 1.0 / h0);
      q.emplace_back(k + 1, k, -1.0 / h0 - 1.0 / h1);
      q.emplace_back(k + 2, k, 1.0 / h1);
      r.emplace_back(k, k, (h0 + h1) / 3.0);
      if (k + 1 < m) {
        r.emplace_back(k, k + 1, h1 / 6.0);
        r.emplace_back(k + 1, k, h1 / 6.0);
      }
    }
    Eigen::SparseMatrix<double> Q(size, m), R(m, m);
    Q.setFromTriplets(q.begin(), q.end());
    R.setFromTriplets(r.begin(), r.end());
    const Eigen::Map<const Eigen::VectorXd> y(y_.data(), size);
    const Eigen::SparseMatrix<double> QtQ = Q.transpose() * Q;
    const Eigen::SparseMatrix<double> A = R + smoothing * QtQ;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) throw SampleError("the smoothing system is singular", -1);
    const Eigen::VectorXd gamma = lu.solve(Eigen::VectorXd(Q.transpose() * y));
    const Eigen::VectorXd fit = y - smoothing * (Q * gamma);
    M.segment(1, m) = gamma;
    for (std::size_t i = 0; i < n; ++i) y_[i] = fit(Eigen::Index(i));
  }
  if (!M.allFinite() ||
      !std::all_of(y_.begin(), y_.end(), [](double v) { return std::isfinite(v); }))
    throw SampleError("the spline through the samples is not finite", -1);

  b_.resize(n - 1);
  c_.resize(n - 1);
  d_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    b_[i] = (y_[i + 1] - y_[i]) / h[i] -
            h[i] * (2.0 * M(Eigen::Index(i)) + M(Eigen::Index(i + 1))) / 6.0;
    c_[i] = 0.5 * M(Eigen::Index(i));
    d_[i] = (M(Eigen::Index(i + 1)) - M(Eigen::Index(i))) / (6.0 * h[i]);
  }
  // Equal spacing (to round-off): the interval of x is found by one division.
  const double mean = (x_.back() - x_.front()) / double(n - 1);
  bool equal = true;
  for (std::size_t i = 0; i + 1 < n && equal; ++i)
    equal = std::abs(x_[i] - (x_.front() + double(i) * mean)) <= 1e-12 * x_.back();
  if (equal) inverse_spacing_ = 1.0 / mean;
}

void SampledPotential::evaluate(double x, double& phi, double& d1, double& d2) const {
  const std::size_t n = x_.size();
  if (std::isnan(x)) {  // passed on (and no float-to-index cast of NaN below)
    phi = d1 = d2 = x;
    return;
  }
  if (x > x_.back()) {
    phi = d1 = d2 = 0;
    return;
  }
  std::size_t i;
  if (inverse_spacing_ > 0) {
    const double f = (x - x_.front()) * inverse_spacing_;
    i = f <= 0 ? 0 : std::min(std::size_t(f), n - 2);
    // round-off of the division at a sample: the interval that holds x
    if (i > 0 && x < x_[i]) --i;
    if (i + 2 < n && x >= x_[i + 1]) ++i;
  } else {
    i = std::size_t(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
    i = i == 0 ? 0 : std::min(i - 1, n - 2);
  }
  // below x_0 (only reached by raw(): MoleculePotential regularizes above x_0) the first
  // interval's cubic is continued
  const double u = x - x_[i];
  phi = y_[i] + u * (b_[i] + u * (c_[i] + u * d_[i]));
  d1 = b_[i] + u * (2.0 * c_[i] + 3.0 * u * d_[i]);
  d2 = 2.0 * c_[i] + 6.0 * u * d_[i];
}

std::string SampledPotential::describe() const {
  std::ostringstream os;
  os << "spline(" << x_.size() << " samples, x in [" << x_.front() << ", " << x_.back() << "]";
  if (smoothing_ > 0) os << ", smoothing " << smoothing_;
  os << ")";
  return os.str();
}

}  // namespace sectio::potential
