// SPDX-License-Identifier: MIT
// The steering law's 3×3 eigen-decomposition by Jacobi rotations (issue 17) gives the results
// of the general SelfAdjointEigenSolver it replaced, to rounding: the singular values, det ĀĀᵀ
// and the gimbal rates of every law, at random configurations, at δ = 0 (σ2 = σ3 repeated),
// at singular configurations (σ3 = 0) and with failed units (zero columns).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/rigs/picosat/momentum_envelope.h"
#include "core/rigs/picosat/pyramid_geometry.h"
#include "core/rigs/picosat/steering_law.h"

namespace cmg::core::picosat {
namespace {

const double kBeta = std::acos(1.0 / std::sqrt(3.0));

// The former implementation of the spectral laws (pinv, sr, sda): U diag(f(σ²)) Uᵀ b̄ from
// Eigen's solver.
Vector4 reference(const SteeringParams& p, const Matrix34& a, const Eigen::Vector3d& b,
                  Eigen::Vector3d* sv) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a * a.transpose());
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix3d& u = eig.eigenvectors();
  *sv << std::sqrt(ev[2]), std::sqrt(ev[1]), std::sqrt(ev[0]);
  const double det = ev[0] * ev[1] * ev[2];
  const double lambda = p.lambda0 * std::exp(-p.mu * det);
  const double cut = p.pinvTol * p.pinvTol * ev[2];
  Eigen::Vector3d f;
  for (int i = 0; i < 3; ++i) {
    switch (p.law) {
      case SteeringLawKind::Pinv:
        f[i] = (ev[i] > cut && ev[i] > 0.0) ? 1.0 / ev[i] : 0.0;
        break;
      case SteeringLawKind::Sr:
        f[i] = 1.0 / (ev[i] + lambda);
        break;
      default: {
        double w = 0.0;
        if (ev[i] <= p.sdaBlendLow) {
          w = 1.0;
        } else if (ev[i] < p.sdaBlendHigh) {
          const double x = (p.sdaBlendHigh - ev[i]) / (p.sdaBlendHigh - p.sdaBlendLow);
          w = x * x * (3.0 - 2.0 * x);
        }
        const double d = ev[i] + p.sdaAlpha * w;
        f[i] = (d > cut && d > 0.0) ? 1.0 / d : 0.0;
      }
    }
  }
  return a.transpose() * (u * f.cwiseProduct(u.transpose() * b));
}

void expectSameAsReference(const Matrix34& a, const Eigen::Vector3d& b, const char* what) {
  for (SteeringLawKind law : {SteeringLawKind::Pinv, SteeringLawKind::Sr, SteeringLawKind::Sda}) {
    SteeringParams p;
    p.law = law;
    SteeringResult r;
    SteeringLaw(p).compute(a, b, 0.0, r);
    Eigen::Vector3d sv;
    const Vector4 ref = reference(p, a, b, &sv);
    const double scale = std::max(1.0, ref.norm());
    EXPECT_LT((r.rates - ref).norm(), 1e-11 * scale) << what << " " << toString(law);
    // σ² is what either solver computes to a few ulp of ‖Ā‖² (so a σ3 of an exactly singular Ā
    // is √(rounding) ~ 1e-8 for both, not 0).
    EXPECT_LT((r.singularValues.cwiseAbs2() - sv.cwiseAbs2()).norm(), 1e-14)
        << what << " " << toString(law);
    EXPECT_NEAR(r.detAAT, sv[0] * sv[0] * sv[1] * sv[1] * sv[2] * sv[2], 1e-13) << what;
    EXPECT_NEAR(r.weakestDirection.norm(), 1.0, 1e-14) << what;
  }
  // The dithered laws solve their own systems; only their reported singular values change.
  for (SteeringLawKind law : {SteeringLawKind::Gsr, SteeringLawKind::Sea}) {
    SteeringParams p;
    p.law = law;
    SteeringResult r;
    SteeringLaw(p).compute(a, b, 0.3, r);
    Eigen::Vector3d sv;
    reference(p, a, b, &sv);
    EXPECT_LT((r.singularValues.cwiseAbs2() - sv.cwiseAbs2()).norm(), 1e-14)
        << what << " " << toString(law);
  }
}

TEST(SteeringEigen, RandomConfigurationsGiveTheFormerRatesToRounding) {
  const PyramidGeometry geo(kBeta);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), cmd(-0.5, 0.5);
  for (int k = 0; k < 2000; ++k) {
    const Vector4 d(angle(rng), angle(rng), angle(rng), angle(rng));
    expectSameAsReference(geo.torqueDirections(d), Eigen::Vector3d(cmd(rng), cmd(rng), cmd(rng)),
                          "random");
  }
}

TEST(SteeringEigen, RepeatedSingularValuesAtZeroAnglesAndSingularConfigurations) {
  const PyramidGeometry geo(kBeta);
  const Eigen::Vector3d b(0.2, -0.1, 0.35);
  expectSameAsReference(geo.torqueDirections(Vector4::Zero()), b, "delta = 0");
  // Exactly singular configurations: the gimbal angles of sampled singular points.
  const Envelope env = computeEnvelope(kBeta, 1.0, 50);
  for (std::size_t i = 0; i < env.points.size(); i += 13) {
    const Vector4 d = singularGimbalAngles(geo, env.points[i].direction, env.points[i].signs);
    expectSameAsReference(geo.torqueDirections(d), b, "singular");
  }
  // Failed units: their columns removed (zero), rank 3 or less.
  Matrix34 a = geo.torqueDirections(Vector4(0.3, -0.2, 0.9, 0.1));
  a.col(1).setZero();
  expectSameAsReference(a, b, "one unit failed");
  a.col(3).setZero();
  expectSameAsReference(a, b, "two units failed");
  expectSameAsReference(Matrix34::Zero(), b, "every unit failed");
}

}  // namespace
}  // namespace cmg::core::picosat
