// Analytic consistent tangent of the Simo–Reissner element against the forward-AD derivative
// of the residual kernel (agreement to 1e-10 relative) and against central differences of the
// residual, for 2..5 nodes, straight/curved/twisted references, reduced and full integration,
// and large random rotations.
#include <gtest/gtest.h>

#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "so3/so3.hpp"

namespace {

using namespace sectio::beam;
namespace s3 = sectio::so3;
using Eigen::MatrixXd;
using Eigen::VectorXd;

sectio::section::SectionStiffness stiffness() {
  sectio::section::SectionStiffness k;  // all different, to catch index mix-ups
  k.EA = 10.0, k.GA2 = 4.0, k.GA3 = 3.0, k.GIT = 2.0, k.EI2 = 1.5, k.EI3 = 1.2;
  return k;
}

std::unique_ptr<ReferenceCurve> curve(int s) {
  switch (s) {
    case 0: return make_line(Vec3(0.1, -0.2, 0.3), Vec3(1.1, 0.3, 0.0), Vec3(0, 0, 1));
    case 1: return make_arc(Vec3(0, 0, 0), 1.3, Vec3(0.2, 0.1, 1), Vec3(1, 0, 0), 1.2);
    default: return make_helix(Vec3(0, 0, 0), Vec3(0, 0.3, 1), 0.6, 0.5, 0.4);
  }
}

Vec3 rand_vec(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(g), u(g), u(g));
}

struct Case {
  BeamMesh mesh;
  int gp;
  std::vector<Vec3> x;
  std::vector<Mat3> R;
};

// Overall rigid rotation (up to ~3.5 rad) and translation, nodal rotations of amplitude
// `rot` and displacements of 20% of the length on top.
Case make_case(int shape, int order, int gp, double rot, std::mt19937& g) {
  Case c{mesh_curve(*curve(shape), 1, order), gp, {}, {}};
  const Mat3 Q = s3::exp<double>(rand_vec(g, 2.0));
  const Vec3 t = rand_vec(g, 0.5);
  for (std::size_t i = 0; i < c.mesh.X.size(); ++i) {
    c.x.push_back(Q * c.mesh.X[i] + t + rand_vec(g, 0.2));
    c.R.push_back(s3::exp<double>(rand_vec(g, rot)) * Q * c.mesh.Lambda[i]);
  }
  return c;
}

MatrixXd fd_tangent(const SimoReissnerElement& e, const Case& c, double h) {
  const int n = int(c.x.size());
  MatrixXd K(6 * n, 6 * n);
  VectorXd rp, rm;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 6; ++a) {
      auto xp = c.x, xm = c.x;
      auto Rp = c.R, Rm = c.R;
      if (a < 3) {
        xp[j](a) += h;
        xm[j](a) -= h;
      } else {
        Rp[j] = s3::exp<double>(Vec3(h * Vec3::Unit(a - 3))) * c.R[j];
        Rm[j] = s3::exp<double>(Vec3(-h * Vec3::Unit(a - 3))) * c.R[j];
      }
      e.residual(xp, Rp, rp);
      e.residual(xm, Rm, rm);
      K.col(6 * j + a) = (rp - rm) / (2 * h);
    }
  return K;
}

double rel(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

TEST(ElementTangent, AnalyticEqualsAutomaticDifferentiation) {
  std::mt19937 g(42);
  int count = 0;
  double worst = 0.0;
  for (int order = 1; order <= 4; ++order)
    for (int shape = 0; shape < 3; ++shape)
      for (int full = 0; full < 2; ++full)
        for (double rot : {0.0, 0.6, 1.5, 2.8}) {
          const int gp = full ? order + 1 : 0;
          const Case c = make_case(shape, order, gp, rot, g);
          const SimoReissnerElement e(c.mesh.X, c.mesh.Lambda, stiffness(), gp);
          VectorXd r, r0, rad;
          MatrixXd K, Kad;
          const double en = e.residual(c.x, c.R, r, &K);
          const double en0 = e.residual(c.x, c.R, r0);
          const double enad = residual_ad_tangent(c.mesh.X, c.mesh.Lambda, stiffness(), gp, c.x,
                                                  c.R, rad, Kad);
          EXPECT_NEAR(en, en0, 1e-12 * std::max(1.0, en0));
          EXPECT_NEAR(enad, en0, 1e-12 * std::max(1.0, en0));
          EXPECT_LE((r - r0).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, r0.cwiseAbs().maxCoeff()));
          EXPECT_LE((rad - r0).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, r0.cwiseAbs().maxCoeff()));
          const double d = rel(K, Kad);
          worst = std::max(worst, d);
          EXPECT_LE(d, 1e-10) << "order " << order << " shape " << shape << " gp " << gp
                              << " rot " << rot;
          ++count;
        }
  EXPECT_EQ(count, 96);
  std::cout << "max relative |K - K_AD| over " << count << " states: " << worst << "\n";
}

TEST(ElementTangent, AnalyticEqualsCentralDifferences) {
  std::mt19937 g(7);
  for (int order = 1; order <= 4; ++order)
    for (int shape = 0; shape < 3; ++shape) {
      const int gp = (shape == 1) ? order + 1 : 0;
      const Case c = make_case(shape, order, gp, 1.2, g);
      const SimoReissnerElement e(c.mesh.X, c.mesh.Lambda, stiffness(), gp);
      VectorXd r;
      MatrixXd K;
      e.residual(c.x, c.R, r, &K);
      EXPECT_LE(rel(K, fd_tangent(e, c, 1e-6)), 1e-6) << "order " << order << " shape " << shape;
    }
}

// Near the reference (Psi_k -> 0, phi -> 0: series branches) and exactly at it.
TEST(ElementTangent, SeriesBranchesNearTheIdentity) {
  std::mt19937 g(3);
  for (int order = 1; order <= 4; ++order)
    for (double rot : {0.0, 1e-9, 1e-5, 1e-2}) {
      Case c{mesh_curve(*curve(2), 1, order), 0, {}, {}};
      for (std::size_t i = 0; i < c.mesh.X.size(); ++i) {
        c.x.push_back(c.mesh.X[i] + rand_vec(g, 0.01));
        c.R.push_back(s3::exp<double>(rand_vec(g, rot)) * c.mesh.Lambda[i]);
      }
      const SimoReissnerElement e(c.mesh.X, c.mesh.Lambda, stiffness());
      VectorXd r, rad;
      MatrixXd K, Kad;
      e.residual(c.x, c.R, r, &K);
      residual_ad_tangent(c.mesh.X, c.mesh.Lambda, stiffness(), 0, c.x, c.R, rad, Kad);
      EXPECT_LE(rel(K, Kad), 1e-10) << "order " << order << " rot " << rot;
    }
}

}  // namespace
