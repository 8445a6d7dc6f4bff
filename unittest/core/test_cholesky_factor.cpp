// The packed Cholesky factor of a block's K: K x = b solved to round-off at the sizes of a block
// (a cell, a grain of 10 cells, the largest block), against Eigen's own solve.
#include "core/cholesky_factor.h"

#include <gtest/gtest.h>

TEST(CholeskyFactor, SolvesBlocksOfEverySize)
{
  for (int n : {1, 2, 6, 7, 60, 384}) {
    std::srand(31u + unsigned(n));
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
    const Eigen::MatrixXd K = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    ASSERT_EQ(llt.info(), Eigen::Success);
    bcm::CholeskyFactor factor;
    factor.assign(llt);
    EXPECT_EQ(factor.size(), n);
    EXPECT_EQ(factor.memory_bytes(), double(n * (n + 1) / 2 * sizeof(double)));
    Eigen::VectorXd x = b;
    factor.solve(x.data());
    const Eigen::VectorXd ref = llt.solve(b);
    EXPECT_LT((x - ref).norm(), 1e-10 * ref.norm()) << n;
    EXPECT_LT((K * x - b).norm(), 1e-12 * n * K.norm() * x.norm()) << n;
  }
}
