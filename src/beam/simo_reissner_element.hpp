#pragma once
// Simo–Reissner beam finite element (paper section 3) with the objective, path-
// independent triad interpolation of Crisfield & Jelenić (1999): nodal triads are
// interpolated through local rotation vectors about a reference triad
//   Lambda_r = Lambda_I exp(rv(Lambda_I^T Lambda_J) / 2),
//   Psi_i = rv(Lambda_r^T Lambda_i),  Lambda(xi) = Lambda_r exp(sum_i N_i(xi) Psi_i),
// with I = J the middle node for an odd node count and the two middle nodes otherwise.
// The centerline is Lagrange-interpolated through n = order + 1 equally spaced nodes.
//
// Element physics only: the element sees its own nodes in order along the element
// (node 0 at xi = -1, node n-1 at xi = +1) and never global dof numbers.
// Dofs per node, in this order: delta r (3, additive) and delta theta (3, spatial
// multiplicative spin, eq. 9). Rotations are updated by Lambda <- exp(S(dtheta)) Lambda.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "section/section_stiffness.hpp"

namespace sectio::beam {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct GaussPointOutput {
  double xi = 0;          // element parameter in [-1, 1]
  double weight = 0;      // Gauss weight times reference Jacobian |dX/dxi|
  Vec3 position;          // current centerline point
  Mat3 triad;             // current triad Lambda
  Vec3 Gamma, Omega;      // material deformation measures (zero in the reference state)
  Vec3 F, M;              // material stress resultants F = C_F Gamma, M = C_M Omega
  Vec3 f, m;              // spatial stress resultants f = Lambda F, m = Lambda M
};

// A cross-section at element parameter xi (for interactions and couplings at any point):
// its current centroid and triad and the generalized shape functions of its variations,
//   delta r(xi)     = sum_k N_k delta r_k,
//   delta theta(xi) = sum_k spin_k delta theta_k    (spatial spins, 3 x 3 block per node),
// exact for the Crisfield–Jelenić interpolation (the spin blocks depend on the state).
struct SectionKinematics {
  double xi = 0;
  Vec3 position;
  Mat3 triad;
  std::vector<double> N;                         // n Lagrange shape values
  Eigen::Matrix<double, 3, Eigen::Dynamic> spin;  // 3 x 3n: [spin_0 ... spin_{n-1}]
};

class SimoReissnerElement {
 public:
  // X0, Lambda0: reference nodal positions and triads (n = 2..5 nodes);
  // gauss_points: Gauss–Legendre points for the elastic energy (default: n - 1,
  // i.e. reduced integration against shear locking). Throws std::invalid_argument.
  SimoReissnerElement(std::vector<Vec3> X0, std::vector<Mat3> Lambda0,
                      section::SectionStiffness stiffness, int gauss_points = 0);

  int num_nodes() const;
  int num_dofs() const { return 6 * num_nodes(); }
  // Discrete reference length: integral of |dX/dxi| over the element.
  double reference_length() const;

  // Internal elastic energy of the element, eq. (19).
  double energy(const std::vector<Vec3>& x, const std::vector<Mat3>& R) const;

  // Residual (internal force vector, 6n) = d Pi_int along (delta r_i, delta theta_i),
  // and, if tangent != nullptr, the consistent tangent (6n x 6n): the exact derivative of
  // the residual with respect to (additive dr_i, left multiplicative dtheta_i).
  // Returns the energy.
  double residual(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                  Eigen::VectorXd& residual, Eigen::MatrixXd* tangent = nullptr) const;

  // Deformation measures and stress resultants at the Gauss points.
  std::vector<GaussPointOutput> gauss_output(const std::vector<Vec3>& x,
                                             const std::vector<Mat3>& R) const;

  // Consistent nodal force vector (6n) of a dead distributed load q per unit reference
  // length (moments part zero).
  Eigen::VectorXd line_load(const Vec3& q) const;

  // Section kinematics at xi in [-1, 1] in the state (x, R); see SectionKinematics.
  SectionKinematics section(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                            double xi) const;
  // Geometric stiffness of a moment m acting through the section at xi: the 3n x 3n matrix
  // d(sum_k spin_k^T m)/d(delta theta_j) at fixed m (the variation of the generalized shape
  // functions, derived by hand). Row/column blocks are node rotations.
  Eigen::MatrixXd spin_stiffness(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                                 double xi, const Vec3& m) const;
  // The same matrix added into the rotation blocks of an element tangent without a heap
  // allocation: tangent(offset + 6k + 3.., offset + 6l + 3..) += G(3k.., 3l..).
  // Throws std::invalid_argument if tangent is smaller than offset + 6n.
  void add_spin_stiffness(const std::vector<Vec3>& x, const std::vector<Mat3>& R, double xi,
                          const Vec3& m, Eigen::Ref<Eigen::MatrixXd> tangent,
                          int offset = 0) const;
  // Reference for tests and benchmarks: spin_stiffness by forward AD of the closed form of
  // the spin shape functions.
  Eigen::MatrixXd spin_stiffness_ad(const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                                    double xi, const Vec3& m) const;
  // Reference centroid and triad at xi, and the reference Jacobian |dX0/dxi| (ds = J dxi).
  void reference_section(double xi, Vec3& position, Mat3& triad) const;
  double reference_jacobian(double xi) const;

  // Current centerline position and triad at element parameter xi in [-1, 1]
  // (for output: smooth curves and triads between nodes).
  void interpolate(const std::vector<Vec3>& x, const std::vector<Mat3>& R, double xi,
                   Vec3& position, Mat3& triad) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// Reference tangent by forward-mode AD of the residual kernel (tests, benchmarks, and the
// check of the analytic tangent): same data as the element built from the first arguments.
double residual_ad_tangent(const std::vector<Vec3>& X0, const std::vector<Mat3>& Lambda0,
                           const section::SectionStiffness& k, int gauss_points,
                           const std::vector<Vec3>& x, const std::vector<Mat3>& R,
                           Eigen::VectorXd& residual, Eigen::MatrixXd& tangent);

}  // namespace sectio::beam
