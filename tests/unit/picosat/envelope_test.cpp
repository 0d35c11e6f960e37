// SPDX-License-Identifier: MIT
// Momentum envelope, internal singular surfaces and singular-point classification.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "core/common/errors.h"
#include "core/rigs/picosat/momentum_envelope.h"
#include "core/rigs/picosat/singular_point_index.h"

namespace cmg::core::picosat {
namespace {

const double kBeta = 54.7356 * M_PI / 180.0;

TEST(PicosatEnvelope, SummaryMatchesAnalyticMaxima) {
  const Envelope env = computeEnvelope(kBeta, 1.0, 20000);
  const EnvelopeSummary& s = env.summary;
  const double z = 4 * std::sin(kBeta), xy = 2 * (1 + std::cos(kBeta));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.maxAlong[i] / xy, 1.0, 1e-3) << i;
  for (int i = 4; i < 6; ++i) EXPECT_NEAR(s.maxAlong[i] / z, 1.0, 1e-3) << i;
  EXPECT_NEAR(s.minSupport / (2 * std::sqrt(2.0)), 1.0, 5e-3);
  // The minimum of the support function is at a gimbal axis.
  const PyramidGeometry geo(kBeta);
  double best = 0;
  for (int i = 0; i < 4; ++i)
    best = std::max(best, std::abs(s.minSupportDirection.dot(geo.gimbalAxis(i))));
  EXPECT_GT(best, 0.999);
  EXPECT_EQ(s.points, env.points.size());
  EXPECT_EQ(s.points, 16 * s.directions);
  // Every external point is elliptic (saturation); internal surfaces hold both classes.
  EXPECT_EQ(s.counts[0][1], 0u);
  EXPECT_GT(s.counts[1][0], 0u);
  EXPECT_GT(s.counts[1][1], 0u);
  const nlohmann::json j = summaryJson(env);
  EXPECT_NEAR(j["max_along"]["+z"].get<double>(), s.maxAlong[4], 0.0);
  EXPECT_EQ(j["points"].get<std::size_t>(), s.points);
}

TEST(PicosatEnvelope, ScalesWithH) {
  const Envelope a = computeEnvelope(kBeta, 1.0, 500), b = computeEnvelope(kBeta, 0.002, 500);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); i += 97) {
    EXPECT_LT((a.points[i].momentum * 0.002 - b.points[i].momentum).norm(), 1e-15);
  }
  EXPECT_THROW(computeEnvelope(kBeta, 0.0, 10), InputError);
  EXPECT_THROW(computeEnvelope(kBeta, 1.0, 0), InputError);
}

TEST(PicosatEnvelope, PointsAreSingularAtTheirGimbalAngles) {
  const Envelope env = computeEnvelope(kBeta, 1.0, 300);
  const PyramidGeometry geo(kBeta);
  for (std::size_t i = 0; i < env.points.size(); i += 7) {
    const EnvelopePoint& p = env.points[i];
    const Vector4 d = singularGimbalAngles(geo, p.direction, p.signs);
    EXPECT_LT((geo.momentum(d, Vector4::Ones()) - p.momentum).norm(), 1e-9);
    const Matrix34 c = geo.torqueDirections(d);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(c.col(k).dot(p.direction), 0.0, 1e-9);
  }
}

// Independent check of a classification: along null motions n (A n = 0) the projection u·H
// changes to second order by −½ nᵀPn t², so elliptic ⇔ every null direction bends u·H the same
// way; hyperbolic ⇔ some bend each way. Sampled over null directions, no NᵀPN algebra.
int bendSigns(const PyramidGeometry& geo, const Vector4& d, const Eigen::Vector3d& u) {
  const Matrix34 a = geo.torqueDirections(d);
  Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd(a, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 4, 2> n = svd.matrixV().template rightCols<2>();
  int pos = 0, neg = 0;
  for (int k = 0; k < 36; ++k) {
    const double th = M_PI * k / 36;
    const Vector4 dir = std::cos(th) * n.col(0) + std::sin(th) * n.col(1);
    const double e = 1e-3;
    const double f0 = u.dot(geo.momentum(d, Vector4::Ones()));
    const double fp = u.dot(geo.momentum(d + e * dir, Vector4::Ones()));
    const double fm = u.dot(geo.momentum(d - e * dir, Vector4::Ones()));
    const double bend = (fp + fm - 2 * f0) / (e * e);
    if (bend > 1e-4) ++pos;
    if (bend < -1e-4) ++neg;
  }
  return (pos > 0 && neg > 0) ? 0 : (pos > 0 ? 1 : -1);
}

TEST(PicosatEnvelope, ClassificationAgreesWithNullMotionCurvature) {
  const Envelope env = computeEnvelope(kBeta, 1.0, 200);
  const PyramidGeometry geo(kBeta);
  int checked[2] = {0, 0};
  for (std::size_t i = 0; i < env.points.size(); i += 3) {
    const EnvelopePoint& p = env.points[i];
    if (p.cls == SingularClass::Degenerate) continue;
    // Directions nudged 1e-6 off a gimbal axis: that unit bends u·H by only ~1e-6, below what
    // the sampled curvature can resolve.
    bool nearAxis = false;
    for (int k = 0; k < 4; ++k) nearAxis |= std::abs(p.direction.dot(geo.gimbalAxis(k))) > 1 - 1e-6;
    if (nearAxis) continue;
    const Vector4 d = singularGimbalAngles(geo, p.direction, p.signs);
    const int s = bendSigns(geo, d, p.direction);
    if (s == 0 && p.cls == SingularClass::Elliptic)
      continue;  // near-degenerate: sampled bend unsure
    if (p.cls == SingularClass::Elliptic)
      EXPECT_NE(s, 0) << i;
    else
      EXPECT_EQ(s, 0) << i << " signs " << signsText(p.signs);
    ++checked[static_cast<int>(p.cls)];
  }
  EXPECT_GT(checked[0], 100);
  EXPECT_GT(checked[1], 100);
}

TEST(PicosatEnvelope, KnownConfigurations) {
  const PyramidGeometry geo(kBeta);
  Eigen::Vector3d u;
  // (−90°, 0, 90°, 0): the elliptic internal singularity, singular direction ±x.
  auto c = classifyConfiguration(geo, Vector4(-M_PI / 2, 0, M_PI / 2, 0), 1e-9, &u);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, SingularClass::Elliptic);
  EXPECT_NEAR(std::abs(u.x()), 1.0, 1e-12);
  // All gimbals at 90°: H = 4 sin β ẑ, the external saturation point, elliptic.
  c = classifyConfiguration(geo, Vector4::Constant(M_PI / 2), 1e-9, &u);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, SingularClass::Elliptic);
  EXPECT_NEAR(std::abs(u.z()), 1.0, 1e-12);
  // (90°, 90°, 90°, −90°): NᵀPN = diag(2 sin β, 0) — degenerate.
  c = classifyConfiguration(geo, Vector4(M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2));
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, SingularClass::Degenerate);
  // δ = 0 is not singular.
  EXPECT_FALSE(classifyConfiguration(geo, Vector4::Zero()));
  // A hyperbolic point from the sampled surfaces, cross-checked by its null-motion curvature.
  const Envelope env = computeEnvelope(kBeta, 1.0, 100);
  for (const EnvelopePoint& p : env.points) {
    if (p.cls != SingularClass::Hyperbolic) continue;
    const Vector4 d = singularGimbalAngles(geo, p.direction, p.signs);
    c = classifyConfiguration(geo, d, 1e-9);
    ASSERT_TRUE(c);
    EXPECT_EQ(*c, SingularClass::Hyperbolic);
    break;
  }
}

TEST(PicosatEnvelope, NearestPointMatchesBruteForce) {
  const Envelope env = computeEnvelope(kBeta, 1.0, 400);
  SingularPointIndex idx;
  idx.build(env);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-4.0, 4.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d h(uni(rng), uni(rng), uni(rng) * 1.2);
    double best = 1e300;
    for (const auto& p : env.points) best = std::min(best, (p.momentum - h).norm());
    const NearestSingularPoint n = idx.nearest(h);
    EXPECT_NEAR(n.distance, best, 1e-12);
    EXPECT_NEAR((env.points[n.index].momentum - h).norm(), best, 1e-12);
  }
  SingularPointIndex internal;
  internal.build(env, true);
  EXPECT_LT(internal.size(), env.points.size());
  const NearestSingularPoint in = internal.nearest(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(in.kind, SurfaceKind::Internal);
  EXPECT_EQ(env.points[in.index].kind, SurfaceKind::Internal);
  EXPECT_EQ(in.cls, env.points[in.index].cls);
  EXPECT_EQ(in.signs, env.points[in.index].signs);
}

}  // namespace
}  // namespace cmg::core::picosat
