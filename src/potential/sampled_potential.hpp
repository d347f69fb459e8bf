#pragma once
// Phi(x) given as (x, Phi) samples (issue 19.5): the cubic spline through them with
// not-a-knot ends. Why this spline (docs/ssip-guide.md "Laws of one's own"):
//  - C2 (Phi'' continuous), so the SSIP Hessian that Newton uses is continuous; a monotone
//    (Fritsch-Carlson) Hermite spline is only C1, its Phi'' jumps at every sample;
//  - not-a-knot ends keep the O(h^4) error up to the first and the last sample (a natural
//    spline forces Phi'' = 0 there and is O(h^2) near the ends, where the repulsive wall of a
//    molecule law is steepest).
// Outside the samples:
//  - below the first sample x_0 Phi is not defined: the potential must be regularized with
//    x_reg >= x_0 (MoleculePotential refuses it otherwise), so the regularization polynomial
//    takes over below x_reg;
//  - beyond the last sample x_N, Phi = 0: a cutoff. The samples must decay: |Phi(x_N)| at most
//    kTailTolerance of the largest |Phi| sampled (the jump of Phi at the cutoff).
#include <stdexcept>
#include <string>
#include <vector>

#include "potential/custom_potential.hpp"

namespace sectio::potential {

class SampledPotential final : public CustomPotential {
 public:
  static constexpr double kTailTolerance = 1e-2;
  static constexpr std::size_t kMinSamples = 4;  // a not-a-knot spline needs 4
  static constexpr std::size_t kMaxSamples = 100000;

  // Throws std::invalid_argument (with the index of the offending sample in the message and
  // in bad_sample()): fewer than 4 or more than kMaxSamples samples, x not > 0 or not strictly
  // increasing, a value not finite, a tail that does not decay.
  // smoothing > 0: instead of interpolating, the natural cubic spline S that minimizes
  //   sum_i (Phi_i - S(x_i))^2 + smoothing * integral S''(x)^2 dx
  // (Reinsch's smoothing spline, for noisy samples; smoothing has the units of x^3; still
  // C2, with S'' = 0 at the first and last samples).
  SampledPotential(std::vector<double> x, std::vector<double> phi, double smoothing = 0.0);

  void evaluate(double x, double& phi, double& d1, double& d2) const override;
  double domain_start() const override { return x_.front(); }
  std::string describe() const override;

  std::size_t size() const { return x_.size(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& phi() const { return y_; }  // the spline's values there
  double smoothing() const { return smoothing_; }

 private:
  std::vector<double> x_, y_;
  // Per interval i: Phi = a + b u + c u^2 + d u^3, u = x - x_i (a = y_i).
  std::vector<double> b_, c_, d_;
  double smoothing_ = 0;
  double inverse_spacing_ = 0;  // equal spacing: the interval by division, else by bisection
};

// Why samples are refused, with the index of the sample (-1: the samples as a whole).
class SampleError : public std::invalid_argument {
 public:
  SampleError(const std::string& message, int sample)
      : std::invalid_argument(message), sample_(sample) {}
  int sample() const { return sample_; }

 private:
  int sample_;
};

}  // namespace sectio::potential
