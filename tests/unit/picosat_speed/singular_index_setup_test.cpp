// SPDX-License-Identifier: MIT
// The cheaper picosat set-up of issue 17 changes no result: the envelope's points are the same
// bits whichever entry point produces them (the shared partial sums of the 16 sign sets against
// the former running sum), the index built from the stream (no Envelope held) answers exactly
// as the one built from computeEnvelope, with the point's kind, class and signs, and the
// process-wide index is shared between runs of the same β, h and resolution only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/common/errors.h"
#include "core/rigs/picosat/momentum_envelope.h"
#include "core/rigs/picosat/singular_point_index.h"

namespace cmg::core::picosat {
namespace {

const double kBeta = std::acos(1.0 / std::sqrt(3.0));

bool sameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

TEST(PicosatEnvelopeSetUp, EveryPointIsTheRunningSumOfItsUnitTermsBitForBit) {
  // The sum h Σ ε_i p_i in unit order from zero, p_i = (u − (g_i·u) g_i)/|…|: what the sampler
  // computed before it shared the partial sums between sign sets.
  const PyramidGeometry geo(kBeta);
  const double h = 2e-3;
  const Envelope env = computeEnvelope(kBeta, h, 500);
  ASSERT_EQ(env.points.size(), 16 * envelopeDirectionCount(500));
  for (const EnvelopePoint& pt : env.points) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d g = geo.gimbalAxis(i);
      const Eigen::Vector3d w = pt.direction - g.dot(pt.direction) * g;
      const Eigen::Vector3d p = w / w.norm();
      if (pt.signs & (1u << i))
        sum += p;
      else
        sum -= p;
    }
    const Eigen::Vector3d expected = h * sum;
    ASSERT_TRUE(sameBits(pt.momentum, expected))
        << "signs " << signsText(pt.signs) << ": " << pt.momentum.transpose() << " vs "
        << expected.transpose();
  }
}

TEST(PicosatEnvelopeSetUp, StreamsInPointsAndInBlocksGiveTheSamePointsAndSummary) {
  const Envelope env = computeEnvelope(kBeta, 1.0, 300);
  std::vector<EnvelopePoint> one, blocks;
  const EnvelopeSummary a =
      streamEnvelope(kBeta, 1.0, 300, [&one](const EnvelopePoint& p) { one.push_back(p); });
  std::size_t calls = 0;
  const EnvelopeSummary b =
      streamEnvelopeBlocks(kBeta, 1.0, 300, [&](const EnvelopePoint* p, std::size_t n) {
        ++calls;
        blocks.insert(blocks.end(), p, p + n);
      });
  ASSERT_EQ(one.size(), env.points.size());
  ASSERT_EQ(blocks.size(), env.points.size());
  EXPECT_EQ(calls, a.directions);
  for (std::size_t i = 0; i < env.points.size(); ++i) {
    ASSERT_TRUE(sameBits(one[i].momentum, env.points[i].momentum)) << i;
    ASSERT_TRUE(sameBits(blocks[i].momentum, env.points[i].momentum)) << i;
    EXPECT_EQ(blocks[i].signs, env.points[i].signs);
    EXPECT_EQ(blocks[i].cls, env.points[i].cls);
    EXPECT_EQ(blocks[i].kind, env.points[i].kind);
  }
  EXPECT_EQ(summaryJson(a, kBeta), summaryJson(env));
  EXPECT_EQ(summaryJson(b, kBeta), summaryJson(env));
  EXPECT_THROW(streamEnvelopeBlocks(kBeta, 0.0, 10, {}), InputError);
}

void expectSameIndex(const Envelope& env, std::size_t resolution, bool internalOnly) {
  SingularPointIndex fromEnvelope, fromStream;
  fromEnvelope.build(env, internalOnly);
  fromStream.build(env.beta, env.h, resolution, internalOnly);
  ASSERT_EQ(fromEnvelope.size(), fromStream.size());
  EXPECT_EQ(fromEnvelope.cellSize(), fromStream.cellSize());
  EXPECT_EQ(summaryJson(fromStream.summary(), env.beta), summaryJson(env));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-4.0 * env.h, 4.0 * env.h);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q(uni(rng), uni(rng), uni(rng));
    const NearestSingularPoint a = fromEnvelope.nearest(q), b = fromStream.nearest(q);
    ASSERT_EQ(a.distance, b.distance) << k;
    ASSERT_EQ(a.index, b.index) << k;
    const EnvelopePoint& p = env.points[b.index];
    EXPECT_EQ(b.kind, p.kind);
    EXPECT_EQ(b.cls, p.cls);
    EXPECT_EQ(b.signs, p.signs);
    EXPECT_EQ(b.distance, (p.momentum - q).norm());
    if (internalOnly) {
      EXPECT_EQ(b.kind, SurfaceKind::Internal);
    }
  }
}

TEST(PicosatEnvelopeSetUp, TheStreamedIndexAnswersAsTheEnvelopeIndexWithKindClassAndSigns) {
  const Envelope env = computeEnvelope(kBeta, 2e-3, 700);
  expectSameIndex(env, 700, false);
  expectSameIndex(env, 700, true);
}

TEST(PicosatEnvelopeSetUp, TheSharedIndexIsBuiltOncePerBetaHAndResolution) {
  const auto a = sharedSingularPointIndex(kBeta, 2e-3, 600);
  const auto b = sharedSingularPointIndex(kBeta, 2e-3, 600);
  EXPECT_EQ(a.get(), b.get()) << "a second run with the same envelope reuses the index";
  const auto c = sharedSingularPointIndex(kBeta, 2.5e-3, 600);
  const auto d = sharedSingularPointIndex(kBeta, 2e-3, 601);
  const auto e = sharedSingularPointIndex(kBeta + 1e-3, 2e-3, 600);
  EXPECT_NE(a.get(), c.get());
  EXPECT_NE(a.get(), d.get());
  EXPECT_NE(a.get(), e.get());
  // Each is the index of its own envelope.
  SingularPointIndex own;
  own.build(computeEnvelope(kBeta, 2.5e-3, 600));
  const Eigen::Vector3d q(1e-3, -2e-3, 5e-4);
  EXPECT_EQ(c->nearest(q).distance, own.nearest(q).distance);
  EXPECT_EQ(c->size(), own.size());
  EXPECT_THROW(sharedSingularPointIndex(kBeta, -1.0, 600), InputError);
}

}  // namespace
}  // namespace cmg::core::picosat
