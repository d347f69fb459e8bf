// Analytic spin stiffness G = d(sum_k spin_k^T m)/d(delta theta_j) at fixed m of the
// Crisfield-Jelenic interpolation (issue 16.2): against the forward-AD reference to 1e-12
// relative, against central differences of the spin shape functions (section().spin),
// objectivity under a superposed rigid rotation, the rigid-rotation identity, zero moments,
// large relative rotations near pi (between the two reference nodes of an even node count,
// and between an outer node and the reference triad), and the add-into overload.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "so3/so3.hpp"

namespace {

using namespace sectio::beam;
namespace s3 = sectio::so3;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kPi = std::numbers::pi;

Vec3 rand_vec(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(g), u(g), u(g));
}
Vec3 rand_unit(std::mt19937& g) {
  Vec3 v;
  do v = rand_vec(g, 1.0);
  while (v.norm() < 0.1);
  return v.normalized();
}

struct Case {
  std::unique_ptr<SimoReissnerElement> e;
  std::vector<Vec3> x;
  std::vector<Mat3> R;
};

// A helical element of n nodes in a state with a large overall rotation and nodal rotations
// of up to `spread` rad (relative rotations between nodes up to ~2 spread).
Case make_case(int n, std::mt19937& g, double spread) {
  const auto c = make_helix(Vec3::Zero(), Vec3(0, 0.3, 1), 0.6, 0.5, 0.4);
  const BeamMesh m = mesh_curve(*c, 1, n - 1);
  sectio::section::SectionStiffness k;
  k.EA = 10.0, k.GA2 = 4.0, k.GA3 = 3.0, k.GIT = 2.0, k.EI2 = 1.5, k.EI3 = 1.2;
  Case s;
  s.e = std::make_unique<SimoReissnerElement>(m.X, m.Lambda, k);
  const Mat3 Q = s3::exp<double>(rand_vec(g, 2.5));
  for (int i = 0; i < n; ++i) {
    s.x.push_back(Q * m.X[i] + rand_vec(g, 0.1));
    s.R.push_back(Q * s3::exp<double>(rand_unit(g) * (spread * (0.3 + 0.7 * std::abs(rand_vec(g, 1.0)(0))))));
  }
  return s;
}

// g = spin^T m from the spin shape functions.
VectorXd moment_work(const Case& s, const std::vector<Mat3>& R, double xi, const Vec3& m) {
  return s.e->section(s.x, R, xi).spin.transpose() * m;
}

// Central differences of g along dtheta_j = h e_c (left multiplicative, as the dofs).
MatrixXd central_differences(const Case& s, double xi, const Vec3& m, double h) {
  const int n = s.e->num_nodes();
  MatrixXd G(3 * n, 3 * n);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c) {
      std::vector<Mat3> Rp = s.R, Rm = s.R;
      Rp[j] = s3::exp<double>(Vec3(h * Vec3::Unit(c))) * s.R[j];
      Rm[j] = s3::exp<double>(Vec3(-h * Vec3::Unit(c))) * s.R[j];
      G.col(3 * j + c) = (moment_work(s, Rp, xi, m) - moment_work(s, Rm, xi, m)) / (2.0 * h);
    }
  return G;
}

// Points between the nodes (at a node the section triad is the nodal one and G vanishes,
// see VanishesAtNodes): near both ends, and three at random fractions 0.15..0.85 of random
// node intervals.
std::vector<double> sample_xi(int n, std::mt19937& g) {
  std::vector<double> xi = {-0.95, 0.95};
  std::uniform_int_distribution<int> interval(0, n - 2);
  std::uniform_real_distribution<double> u(0.15, 0.85);
  for (int i = 0; i < 3; ++i) xi.push_back(-1.0 + 2.0 * (interval(g) + u(g)) / (n - 1));
  return xi;
}

// The three references for one state: AD to 1e-12 of its norm, central differences to 1e-7
// (h = 1e-5: truncation ~1e-10, cancellation ~1e-11), and the rigid-rotation identity
// G [w; ..; w] = S(w) g_k - spin_k^T S(w) m (m fixed while the triads turn).
void check_state(const Case& s, double xi, const Vec3& m, const std::string& what) {
  const int n = s.e->num_nodes();
  const MatrixXd G = s.e->spin_stiffness(s.x, s.R, xi, m);
  const MatrixXd Gad = s.e->spin_stiffness_ad(s.x, s.R, xi, m);
  ASSERT_EQ(G.rows(), 3 * n);
  ASSERT_EQ(G.cols(), 3 * n);
  const double scale = Gad.norm();
  ASSERT_GT(scale, 1e-3 * m.norm()) << what;
  EXPECT_LE((G - Gad).norm(), 1e-12 * scale) << what << " xi " << xi;
  const MatrixXd Gfd = central_differences(s, xi, m, 1e-5);
  EXPECT_LE((G - Gfd).norm(), 1e-7 * scale) << what << " xi " << xi;
  const Vec3 w(0.3, -0.7, 0.4);
  const auto k = s.e->section(s.x, s.R, xi);
  const VectorXd g = k.spin.transpose() * m;
  const VectorXd Gw = G * w.replicate(n, 1);
  for (int a = 0; a < n; ++a) {
    const Vec3 expect = w.cross(Vec3(g.segment<3>(3 * a))) -
                        k.spin.middleCols<3>(3 * a).transpose() * w.cross(m);
    EXPECT_LE((Gw.segment<3>(3 * a) - expect).norm(), 1e-12 * scale) << what << " node " << a;
  }
}

TEST(SpinStiffness, MatchesAdAndCentralDifferencesForLargeRotations) {
  std::mt19937 g(16);
  for (int n = 2; n <= 5; ++n)
    for (int trial = 0; trial < 3; ++trial) {
      const Case s = make_case(n, g, 1.4);
      for (double xi : sample_xi(n, g))
        check_state(s, xi, rand_vec(g, 2.0), "n " + std::to_string(n));
    }
}

// Near-pi relative rotations: phi = rv(Lambda_I^T Lambda_J) near pi for even node counts (the
// reference triad half way), and an end node turned by nearly pi against the reference triad.
TEST(SpinStiffness, RelativeRotationsNearPi) {
  std::mt19937 g(7);
  for (int n = 2; n <= 5; ++n)
    for (double angle : {0.9 * kPi, 0.97 * kPi, 0.995 * kPi}) {
      Case s = make_case(n, g, 0.3);
      const int I = (n - 1) / 2, J = n / 2;
      if (I != J) {
        s.R[J] = s.R[I] * s3::exp<double>(Vec3(angle * rand_unit(g)));
        const Vec3 phi = s3::log<double>(Mat3(s.R[I].transpose() * s.R[J]));
        ASSERT_NEAR(phi.norm(), angle, 1e-9);
      }
      if (n >= 3) {  // node 0 against the reference triad Lambda_r = Lambda_I exp(phi / 2)
        Mat3 Lr = s.R[I];
        if (I != J) Lr = s.R[I] * s3::exp<double>(Vec3(0.5 * s3::log<double>(Mat3(s.R[I].transpose() * s.R[J]))));
        s.R[0] = Lr * s3::exp<double>(Vec3(angle * rand_unit(g)));
      }
      for (double xi : sample_xi(n, g))
        check_state(s, xi, rand_vec(g, 2.0), "n " + std::to_string(n) + " angle " + std::to_string(angle));
    }
}

TEST(SpinStiffness, ZeroMomentGivesZero) {
  std::mt19937 g(3);
  for (int n = 2; n <= 5; ++n) {
    const Case s = make_case(n, g, 1.4);
    for (double xi : sample_xi(n, g)) {
      EXPECT_EQ(s.e->spin_stiffness(s.x, s.R, xi, Vec3::Zero()).norm(), 0.0);
      EXPECT_EQ(s.e->spin_stiffness_ad(s.x, s.R, xi, Vec3::Zero()).norm(), 0.0);
    }
  }
}

// At a node the interpolated triad is the nodal triad (spin = [0 .. I .. 0] for every state),
// so its variation vanishes: G = 0 to round-off, while nearby it does not.
TEST(SpinStiffness, VanishesAtNodes) {
  std::mt19937 g(9);
  for (int n = 2; n <= 5; ++n) {
    const Case s = make_case(n, g, 1.4);
    const Vec3 m = rand_vec(g, 2.0);
    const double near = s.e->spin_stiffness(s.x, s.R, -1.0 + 0.5 / (n - 1), m).norm();
    ASSERT_GT(near, 0.1 * m.norm());
    for (int k = 0; k < n; ++k) {
      const double xi = -1.0 + 2.0 * k / (n - 1);
      EXPECT_LE(s.e->spin_stiffness(s.x, s.R, xi, m).norm(), 1e-14 * near) << n << " " << k;
    }
  }
}

// Superposed rigid rotation Q (eq. 54): the moment turns with the element, Q m, and
// G(Q Lambda, Q m) = diag(Q) G(Lambda, m) diag(Q)^T.
TEST(SpinStiffness, ObjectiveUnderSuperposedRotation) {
  std::mt19937 g(11);
  for (int n = 2; n <= 5; ++n)
    for (int trial = 0; trial < 3; ++trial) {
      Case s = make_case(n, g, 1.4);
      const Mat3 Q = s3::exp<double>(Vec3(rand_unit(g) * (0.5 + 2.5 * trial / 2.0)));
      MatrixXd Qd = MatrixXd::Zero(3 * n, 3 * n);
      for (int k = 0; k < n; ++k) Qd.block<3, 3>(3 * k, 3 * k) = Q;
      for (double xi : sample_xi(n, g)) {
        const Vec3 m = rand_vec(g, 2.0);
        const MatrixXd G = s.e->spin_stiffness(s.x, s.R, xi, m);
        std::vector<Mat3> QR = s.R;
        std::vector<Vec3> Qx = s.x;
        for (int k = 0; k < n; ++k) QR[k] = Q * s.R[k], Qx[k] = Q * s.x[k];
        const MatrixXd Gq = s.e->spin_stiffness(Qx, QR, xi, Vec3(Q * m));
        EXPECT_LE((Gq - Qd * G * Qd.transpose()).norm(), 1e-12 * G.norm()) << n << " " << xi;
      }
    }
}

// add_spin_stiffness adds exactly the blocks of spin_stiffness into the rotation rows and
// columns of a larger tangent and leaves every other entry alone.
TEST(SpinStiffness, AddIntoTangentBlocks) {
  std::mt19937 g(5);
  for (int n = 2; n <= 5; ++n) {
    const Case s = make_case(n, g, 1.4);
    const Vec3 m = rand_vec(g, 2.0);
    const double xi = 0.37;
    const int offset = 6;
    MatrixXd K = MatrixXd::Random(6 * n + 12, 6 * n + 12), K0 = K;
    s.e->add_spin_stiffness(s.x, s.R, xi, m, K, offset);
    const MatrixXd G = s.e->spin_stiffness(s.x, s.R, xi, m);
    for (int k = 0; k < n; ++k)
      for (int l = 0; l < n; ++l)
        K0.block<3, 3>(offset + 6 * k + 3, offset + 6 * l + 3) += G.block<3, 3>(3 * k, 3 * l);
    EXPECT_EQ((K - K0).norm(), 0.0) << n;
    MatrixXd small(6 * n + 5, 6 * n + 5);
    EXPECT_THROW(s.e->add_spin_stiffness(s.x, s.R, xi, m, small, offset), std::invalid_argument);
  }
}

}  // namespace
