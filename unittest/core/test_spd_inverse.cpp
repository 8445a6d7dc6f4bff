// The inverse of a symmetric positive definite matrix from its Cholesky factor: K K^-1 = I to
// round-off at the sizes of a block (a cell, a grain of 10 cells, the largest block, sizes that
// are not a multiple of the four columns computed together), exactly symmetric, and a matrix
// that is not positive definite refused.
#include "core/spd_inverse.h"

#include <gtest/gtest.h>

namespace {

Eigen::MatrixXd random_spd(int n, unsigned seed)
{
  std::srand(seed);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  return A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

}    // namespace

TEST(SpdInverse, InvertsBlocksOfEverySize)
{
  for (int n : {1, 2, 3, 5, 6, 7, 60, 61, 384}) {
    const Eigen::MatrixXd K = random_spd(n, 17u + unsigned(n));
    Eigen::MatrixXd inv;
    ASSERT_TRUE(bcm::spd_inverse(K, inv)) << n;
    const Eigen::MatrixXd ref = K.llt().solve(Eigen::MatrixXd::Identity(n, n));
    const double scale = ref.cwiseAbs().maxCoeff();
    EXPECT_LT((inv - ref).cwiseAbs().maxCoeff(), 1e-9 * scale) << n;
    // the residual of K X = I, relative to the condition
    const double cond = K.cwiseAbs().maxCoeff() * scale;
    EXPECT_LT((K * inv - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-13 * n * cond) << n;
    EXPECT_EQ((inv - inv.transpose()).cwiseAbs().maxCoeff(), 0.0) << n;
  }
}

TEST(SpdInverse, KnownTwoByTwoInverse)
{
  Eigen::MatrixXd K(2, 2), inv;
  K << 4.0, 2.0, 2.0, 3.0;    // det 8: inverse (3 -2; -2 4) / 8
  ASSERT_TRUE(bcm::spd_inverse(K, inv));
  EXPECT_NEAR(inv(0, 0), 3.0 / 8.0, 1e-15);
  EXPECT_NEAR(inv(0, 1), -2.0 / 8.0, 1e-15);
  EXPECT_NEAR(inv(1, 1), 4.0 / 8.0, 1e-15);
}

TEST(SpdInverse, RefusesAnIndefiniteMatrix)
{
  Eigen::MatrixXd K(3, 3), inv;
  K << 1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0;    // eigenvalues 3, -1, 1
  EXPECT_FALSE(bcm::spd_inverse(K, inv));
}
