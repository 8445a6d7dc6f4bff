/* BCM core: the inverse of a symmetric positive definite matrix. */
#include "core/spd_inverse.h"

#include <algorithm>

namespace bcm {

bool spd_inverse(const Eigen::MatrixXd &K, Eigen::MatrixXd &inv)
{
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return false;
  spd_inverse(llt, inv);
  return true;
}

void spd_inverse(const Eigen::LLT<Eigen::MatrixXd> &llt, Eigen::MatrixXd &inv)
{
  using Index = Eigen::Index;
  const Eigen::MatrixXd &L = llt.matrixLLT();    // its lower triangle is L
  const Index n = L.rows();
  const Eigen::VectorXd d = L.diagonal().cwiseInverse();
  // X = L^-1, lower triangular: forward substitution of e_j from row j on, each step an update
  // of the rows below by a contiguous column of L. Four columns go together, so that four
  // independent chains of updates overlap.
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, n);
  for (Index j0 = 0; j0 < n; j0 += 4) {
    const Index j1 = std::min(j0 + 4, n);
    for (Index j = j0; j < j1; j++) X(j, j) = 1.0;
    for (Index k = j0; k < n; k++)
      for (Index j = j0; j < std::min(j1, k + 1); j++) {
        const double xk = X(k, j) *= d(k);
        X.col(j).tail(n - k - 1).noalias() -= xk * L.col(k).tail(n - k - 1);
      }
  }
  // K^-1 = X^T X: entry (i, j), i >= j, is the product of columns i and j of X from row i on
  inv.resize(n, n);
  for (Index j = 0; j < n; j++)
    for (Index i = j; i < n; i++) inv(j, i) = inv(i, j) = X.col(i).tail(n - i).dot(X.col(j).tail(n - i));
}

}    // namespace bcm
