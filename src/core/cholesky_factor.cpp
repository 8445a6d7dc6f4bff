/* BCM core: a packed Cholesky factor and its solve. */
#include "core/cholesky_factor.h"

namespace bcm {

void CholeskyFactor::assign(const Eigen::LLT<Eigen::MatrixXd> &llt)
{
  const Eigen::MatrixXd &L = llt.matrixLLT();    // its lower triangle is L
  n = int(L.rows());
  l.resize(std::size_t(n) * (n + 1) / 2);
  for (int i = 0, o = 0; i < n; i++)
    for (int j = 0; j <= i; j++) l[o++] = L(i, j);
}

void CholeskyFactor::solve(double *x) const
{
  // L y = x, row by row
  for (int i = 0; i < n; i++) {
    const double *row = l.data() + std::size_t(i) * (i + 1) / 2;
    double s = x[i];
    for (int j = 0; j < i; j++) s -= row[j] * x[j];
    x[i] = s / row[i];
  }
  // L^T x = y from the last unknown up: once x_i is known, row i of L takes it out of the rest
  for (int i = n - 1; i >= 0; i--) {
    const double *row = l.data() + std::size_t(i) * (i + 1) / 2;
    x[i] /= row[i];
    for (int j = 0; j < i; j++) x[j] -= row[j] * x[i];
  }
}

}    // namespace bcm
