#pragma once
// A molecule potential Phi(x) of the user's own (issue 19.5), a term of MoleculePotential
// beside the built-in ones: a formula (potential/formula_potential.hpp) or a spline through
// (x, Phi) samples (potential/sampled_potential.hpp). Both return exact derivatives of what
// they evaluate (forward jets, resp. the spline's own polynomial), never finite differences.
#include <string>

namespace sectio::potential {

class CustomPotential {
 public:
  virtual ~CustomPotential() = default;
  // Phi, Phi', Phi'' at x (x > 0, x >= domain_start()).
  virtual void evaluate(double x, double& phi, double& d1, double& d2) const = 0;
  // Smallest x where Phi is defined: the first sample of a table, 0 for a formula.
  virtual double domain_start() const { return 0.0; }
  // One line for messages and result files.
  virtual std::string describe() const = 0;
};

}  // namespace sectio::potential
