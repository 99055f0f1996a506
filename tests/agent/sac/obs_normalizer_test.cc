// ObsNormalizer (agent/sac/obs_normalizer.h): the running statistics against sums by hand,
// the std floor and the clip, the batch form against the one-sample form, the checkpoint round
// trip, and refused input.
#include "agent/sac/obs_normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "common/error.h"

namespace brhpo {
namespace {

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

Eigen::VectorXf Vec(std::initializer_list<float> v) {
  Eigen::VectorXf x(static_cast<int>(v.size()));
  int i = 0;
  for (float f : v) x[i++] = f;
  return x;
}

TEST(ObsNormalizerTest, IsTheIdentityBeforeTheFirstObservation) {
  ObsNormalizer norm(3);
  Eigen::VectorXf out(3);
  norm.Apply(Vec({0.5f, -2.0f, 4.0f}), out);
  EXPECT_EQ(out, Vec({0.5f, -2.0f, 4.0f}));
  norm.Apply(Vec({7.0f, -9.0f, 0.0f}), out);  // the clip applies from the start
  EXPECT_EQ(out, Vec({5.0f, -5.0f, 0.0f}));
}

TEST(ObsNormalizerTest, MeanAndPopulationStdOfWhatItSawWithAFloorAndAClip) {
  ObsNormalizer norm(3);
  // Column 0: 1, 2, 3, 6 (mean 3, variance 3.5); column 1: 30 times the first (mean 90, std
  // 30 sqrt 3.5); column 2 constant 7 (std floored at 0.01).
  for (float v : {1.0f, 2.0f, 3.0f, 6.0f}) norm.Observe(Vec({v, 30.0f * v, 7.0f}));
  EXPECT_EQ(norm.count(), 4);
  EXPECT_NEAR(norm.mean()[0], 3.0f, 1e-6f);
  EXPECT_NEAR(norm.mean()[1], 90.0f, 1e-4f);
  EXPECT_NEAR(norm.mean()[2], 7.0f, 1e-6f);
  EXPECT_NEAR(norm.std()[0], std::sqrt(3.5f), 1e-6f);
  EXPECT_NEAR(norm.std()[1], 30.0f * std::sqrt(3.5f), 1e-4f);
  EXPECT_FLOAT_EQ(norm.std()[2], 0.01f);
  Eigen::VectorXf out(3);
  norm.Apply(Vec({5.0f, 150.0f, 7.0f}), out);
  const float z = 2.0f / std::sqrt(3.5f);
  EXPECT_NEAR(out[0], z, 1e-6f);
  EXPECT_NEAR(out[1], z, 1e-5f);  // the same point in 30x the units: the same input
  EXPECT_FLOAT_EQ(out[2], 0.0f);
  norm.Apply(Vec({100.0f, -1000.0f, 7.001f}), out);
  EXPECT_EQ(out[0], 5.0f);
  EXPECT_EQ(out[1], -5.0f);
  EXPECT_NEAR(out[2], 0.1f, 1e-3f);
}

TEST(ObsNormalizerTest, BatchFormEqualsOneColumnAtATime) {
  ObsNormalizer norm(2);
  for (int i = 0; i < 10; ++i) norm.Observe(Vec({0.1f * i, 20.0f - 3.0f * i}));
  Eigen::MatrixXf m(2, 4);
  m << 0.0f, 0.3f, 9.0f, -4.0f, 20.0f, 1.0f, -50.0f, 11.0f;
  Eigen::MatrixXf want(2, 4);
  Eigen::VectorXf col(2);
  for (int c = 0; c < 4; ++c) {
    norm.Apply(m.col(c), col);
    want.col(c) = col;
  }
  norm.ApplyInPlace(m);
  EXPECT_EQ(m, want);
}

TEST(ObsNormalizerTest, CheckpointRoundTripAndRefusals) {
  ObsNormalizer norm(2);
  for (int i = 0; i < 5; ++i) norm.Observe(Vec({1.0f * i, -2.0f * i * i}));
  Checkpoint ck;
  norm.Save(&ck, "obs_norm");
  ObsNormalizer back(2);
  back.Load(ck, "obs_norm");
  EXPECT_EQ(back.count(), 5);
  EXPECT_EQ(back.mean(), norm.mean());
  EXPECT_EQ(back.std(), norm.std());

  ObsNormalizer wider(3);
  EXPECT_EQ(Message([&] { wider.Load(ck, "obs_norm"); }),
            "error: obs_norm: dim is 2 in the file, 3 in this agent");
  EXPECT_EQ(wider.count(), 0);
  ObsNormalizer other_clip(2, 10.0f);
  EXPECT_EQ(Message([&] { other_clip.Load(ck, "obs_norm"); }),
            "error: obs_norm: clip and min_std are 5.000000, 0.010000 in the file, 10.000000, "
            "0.010000 in this agent");
  // A truncated section, and one whose sum of squares is negative.
  Checkpoint cut;
  cut.Put("obs_norm", ck.Get("obs_norm").substr(0, ck.Get("obs_norm").size() - 8));
  EXPECT_EQ(Message([&] { back.Load(cut, "obs_norm"); }),
            "error: obs_norm: holds 24 bytes of sums, 32 expected");
  std::string bytes = ck.Get("obs_norm");
  const double negative = -1.0;
  bytes.replace(bytes.size() - 8, 8, reinterpret_cast<const char*>(&negative), 8);
  Checkpoint bad;
  bad.Put("obs_norm", bytes);
  EXPECT_EQ(Message([&] { back.Load(bad, "obs_norm"); }),
            "error: obs_norm: its sums are not finite, or a sum of squares is negative");
  EXPECT_EQ(back.count(), 5);  // unchanged by the refused loads
}

TEST(ObsNormalizerTest, BadInputIsRefused) {
  EXPECT_EQ(Message([] { ObsNormalizer(0); }), "error: ObsNormalizer: dim must be >= 1, got 0");
  EXPECT_EQ(Message([] { ObsNormalizer(2, 0.0f); }),
            "error: ObsNormalizer: clip must be a positive number");
  EXPECT_EQ(Message([] { ObsNormalizer(2, 5.0f, -1.0f); }),
            "error: ObsNormalizer: min_std must be a positive number");
  ObsNormalizer norm(2);
  EXPECT_EQ(Message([&] {
              norm.Observe(Vec({1.0f, 2.0f, 3.0f}));
            }),
            "error: ObsNormalizer::Observe: observation has 3 entries, expected 2");
  EXPECT_EQ(Message([&] {
              norm.Observe(Vec({1.0f, NAN}));
            }),
            "error: ObsNormalizer::Observe: observation is not finite");
  EXPECT_EQ(norm.count(), 0);
}

}  // namespace
}  // namespace brhpo
