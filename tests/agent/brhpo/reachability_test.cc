// Reachability R (Eq. 4) and the differentiable R~ of the high-level regularization (Eq. 7).
#include "agent/brhpo/reachability.h"

#include <gtest/gtest.h>

#include "agent/brhpo/reachability_term.h"
#include "common/rng.h"

namespace brhpo {
namespace {

Eigen::VectorXf V(float x, float y) {
  Eigen::VectorXf v(2);
  v << x, y;
  return v;
}

TEST(Reachability, RatioOfFinalToInitialDistance) {
  // Start 4 from the subgoal, end 1 from it: R = 1/4.
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(3, 0), V(4, 0), DistanceKind::kL2, 1e-6f), 0.25f);
  // Overshooting past the subgoal still measures the remaining distance.
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(6, 0), V(4, 0), DistanceKind::kL2, 1e-6f), 0.5f);
  // Moving away gives R > 1.
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(-4, 0), V(4, 0), DistanceKind::kL2, 1e-6f), 2.0f);
}

TEST(Reachability, ZeroInitialDistanceIsZero) {
  EXPECT_EQ(Reachability(V(1, 2), V(5, 5), V(1, 2), DistanceKind::kL2, 1e-6f), 0.0f);
  // Below the guard counts as zero too.
  EXPECT_EQ(Reachability(V(0, 0), V(5, 5), V(1e-7f, 0), DistanceKind::kL2, 1e-6f), 0.0f);
  // Just above it does not.
  EXPECT_GT(Reachability(V(0, 0), V(5, 5), V(1e-5f, 0), DistanceKind::kL2, 1e-6f), 1.0f);
}

TEST(Reachability, Norms) {
  // start (0,0), end (1,1), subgoal (3,4): initial L2 5, L1 7, Linf 4; final (2,3): 3.606, 5, 3.
  EXPECT_NEAR(Reachability(V(0, 0), V(1, 1), V(3, 4), DistanceKind::kL2, 1e-6f),
              std::sqrt(13.0f) / 5.0f, 1e-6);
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(1, 1), V(3, 4), DistanceKind::kL1, 1e-6f), 5.0f / 7);
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(1, 1), V(3, 4), DistanceKind::kLinf, 1e-6f), 0.75f);
  EXPECT_EQ(ParseDistance("linf"), DistanceKind::kLinf);
  EXPECT_THROW(ParseDistance("l3"), Error);
}

TEST(ReachabilityTilde, EqualsReachabilityOfTheAbsoluteSubgoal) {
  Eigen::VectorXf grad(2);
  const Eigen::VectorXf p = V(1, -1), p2 = V(2, 0.5f), g = V(0.7f, 1.9f);
  for (DistanceKind k : {DistanceKind::kL2, DistanceKind::kL1, DistanceKind::kLinf}) {
    EXPECT_NEAR(ReachabilityTilde(p, p2, g, k, 1e-6f, grad),
                Reachability(p, p2, Eigen::VectorXf(p + g), k, 1e-6f), 1e-6);
  }
  // Guard: a zero relative subgoal gives 0 and no gradient.
  EXPECT_EQ(ReachabilityTilde(p, p2, V(0, 0), DistanceKind::kL2, 1e-6f, grad), 0.0f);
  EXPECT_EQ(grad.norm(), 0.0f);
}

TEST(ReachabilityTilde, GradientMatchesFiniteDifferences) {
  Rng rng(3);
  Eigen::VectorXf grad(3), unused(3);
  for (DistanceKind k : {DistanceKind::kL2, DistanceKind::kL1, DistanceKind::kLinf}) {
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd p(3), p2(3), g(3);
      for (int i = 0; i < 3; ++i) {
        p[i] = rng.Uniform(-5, 5);
        p2[i] = rng.Uniform(-5, 5);
        g[i] = rng.Uniform(-3, 3);
      }
      ReachabilityTilde(p.cast<float>(), p2.cast<float>(), g.cast<float>(), k, 1e-6f, grad);
      // Central differences in double precision on the same formula.
      auto r = [&](const Eigen::VectorXd& gg) {
        auto norm = [k](const Eigen::VectorXd& v) {
          return k == DistanceKind::kL2   ? v.norm()
                 : k == DistanceKind::kL1 ? v.cwiseAbs().sum()
                                          : v.cwiseAbs().maxCoeff();
        };
        return norm(p2 - p - gg) / norm(gg);
      };
      for (int i = 0; i < 3; ++i) {
        const double h = 1e-6;
        Eigen::VectorXd gp = g, gm = g;
        gp[i] += h;
        gm[i] -= h;
        const double fd = (r(gp) - r(gm)) / (2 * h);
        EXPECT_NEAR(grad[i], fd, 2e-3 * (1 + std::abs(fd)))
            << "norm " << DistanceName(k) << " trial " << trial << " coord " << i;
      }
    }
  }
}

// reach_floor: the denominator is max(D(start, g), floor). Above the floor nothing changes; below
// it the drift is measured in units of the floor, and a zero start distance is no longer 0.
TEST(Reachability, FloorBoundsTheDenominator) {
  // Start 4 from the subgoal: a floor of 1 changes nothing.
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(3, 0), V(4, 0), DistanceKind::kL2, 1e-6f, 1.0f), 0.25f);
  // "Stay here": the subgoal 0.01 from the start, the end 0.2 from it. Unfloored R = 20.
  EXPECT_FLOAT_EQ(Reachability(V(0, 0), V(0.21f, 0), V(0.01f, 0), DistanceKind::kL2, 1e-6f), 20.0f);
  EXPECT_NEAR(Reachability(V(0, 0), V(0.21f, 0), V(0.01f, 0), DistanceKind::kL2, 1e-6f, 0.1f), 2.0f,
              1e-5);
  // A subgoal at the start: drift / floor, where the unfloored R is 0 by the guard.
  EXPECT_NEAR(Reachability(V(1, 1), V(1, 1.05f), V(1, 1), DistanceKind::kL2, 1e-6f, 0.1f), 0.5f,
              1e-5);
}

TEST(ReachabilityTilde, FloorValueAndGradient) {
  Eigen::VectorXf grad(2), unfloored(2);
  const Eigen::VectorXf p = V(0.3f, -0.2f), p2 = V(0.35f, -0.1f);
  // Above the floor: value and gradient are the paper's.
  const Eigen::VectorXf far = V(0.4f, 0.3f);
  const float paper = ReachabilityTilde(p, p2, far, DistanceKind::kL2, 1e-6f, unfloored);
  EXPECT_FLOAT_EQ(ReachabilityTilde(p, p2, far, DistanceKind::kL2, 1e-6f, grad, 0.1f), paper);
  EXPECT_TRUE(grad.isApprox(unfloored));
  // Below it: ||p' - p - g|| / floor, and its gradient -(p' - p - g) / (||.|| floor), which
  // points the subgoal at what the low level reached (no outward push from the denominator).
  const Eigen::VectorXf g = V(0.02f, -0.01f);
  const Eigen::VectorXf diff = p2 - p - g;
  EXPECT_NEAR(ReachabilityTilde(p, p2, g, DistanceKind::kL2, 1e-6f, grad, 0.1f), diff.norm() / 0.1f,
              1e-5);
  const Eigen::VectorXf expected = -diff / (diff.norm() * 0.1f);
  EXPECT_NEAR((grad - expected).norm(), 0.0f, 1e-4);
  // Finite differences of the floored value, both sides of the floor.
  for (const Eigen::VectorXf& at : {g, far}) {
    ReachabilityTilde(p, p2, at, DistanceKind::kL2, 1e-6f, grad, 0.1f);
    for (int i = 0; i < 2; ++i) {
      const float h = 1e-3f;
      Eigen::VectorXf gp = at, gm = at, unused(2);
      gp[i] += h;
      gm[i] -= h;
      const double fd = (ReachabilityTilde(p, p2, gp, DistanceKind::kL2, 1e-6f, unused, 0.1f) -
                         ReachabilityTilde(p, p2, gm, DistanceKind::kL2, 1e-6f, unused, 0.1f)) /
                        (2.0 * h);
      EXPECT_NEAR(grad[i], fd, 2e-2 * std::max(1.0, std::abs(fd))) << "coord " << i;
    }
  }
  // The unfloored R~ grows without bound as g -> 0; the floored one stays bounded.
  EXPECT_GT(ReachabilityTilde(p, p2, V(1e-3f, 0), DistanceKind::kL2, 1e-6f, grad), 50.0f);
  EXPECT_LT(ReachabilityTilde(p, p2, V(1e-3f, 0), DistanceKind::kL2, 1e-6f, grad, 0.1f), 1.2f);
}

// The actor term of Eq. 7 over a batch, in env units and in the normalized units of a high
// level that acts in [-1, 1] (g~ = center + half * u): its value is the mean R~ times lambda1,
// and its gradient with respect to the actions matches central differences of that value.
TEST(ReachabilityTerm, BatchValueAndGradientMatchFiniteDifferences) {
  Rng rng(8);
  const int d = 2, n = 6;
  Batch batch(1, d, d, 2 * d, n);
  Eigen::MatrixXf u(d, n);
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < d; ++i) {
      batch.extra(i, b) = static_cast<float>(rng.Uniform(-4, 4));      // psi(s)
      batch.extra(d + i, b) = static_cast<float>(rng.Uniform(-4, 4));  // psi(s')
      u(i, b) = static_cast<float>(rng.Uniform(-0.9, 0.9));
    }
  }
  const Eigen::VectorXf center = Eigen::Vector2f(1.0f, -0.5f), half = Eigen::Vector2f(3.0f, 5.0f);
  for (bool normalized : {false, true}) {
    ReachabilityTerm term(2.0f, DistanceKind::kL2, 1e-6f, d,
                          normalized ? center : Eigen::VectorXf(),
                          normalized ? half : Eigen::VectorXf());
    Eigen::MatrixXf grad(d, n);
    const float value = term.Evaluate(u, batch, &grad);
    // The value from the definition.
    double expected = 0;
    for (int b = 0; b < n; ++b) {
      const Eigen::VectorXf g = normalized ? Eigen::VectorXf(center + half.cwiseProduct(u.col(b)))
                                           : Eigen::VectorXf(u.col(b));
      Eigen::VectorXf unused(d);
      expected += ReachabilityTilde(batch.extra.col(b).head(d), batch.extra.col(b).tail(d), g,
                                    DistanceKind::kL2, 1e-6f, unused);
    }
    EXPECT_NEAR(value, 2.0 * expected / n, 1e-5);
    for (int b = 0; b < n; ++b) {
      for (int i = 0; i < d; ++i) {
        const float h = 1e-3f;
        Eigen::MatrixXf up = u, um = u, scratch(d, n);
        up(i, b) += h;
        um(i, b) -= h;
        const double fd =
            (term.Evaluate(up, batch, &scratch) - term.Evaluate(um, batch, &scratch)) / (2.0 * h);
        EXPECT_NEAR(grad(i, b), fd, 2e-3 * std::max(1.0, std::abs(fd)))
            << (normalized ? "normalized" : "env units") << " sample " << b << " dim " << i;
      }
    }
  }
}

}  // namespace
}  // namespace brhpo
