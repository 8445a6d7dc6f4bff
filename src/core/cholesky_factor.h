/* BCM core: the Cholesky factor K = L L^T of a symmetric positive definite matrix, its lower
   triangle packed row by row (n (n + 1) / 2 numbers), to solve K x = b exactly in double where
   a block's sweeps read a float copy of K^-1 (core/body_blocks.h): two triangular substitutions,
   n^2 multiply-adds, each reading rows of L in order. */
#ifndef BCM_CORE_CHOLESKY_FACTOR_H
#define BCM_CORE_CHOLESKY_FACTOR_H

#include <Eigen/Dense>

#include <vector>

namespace bcm {

class CholeskyFactor {
 public:
  // the factor of K from Eigen's (successful) decomposition of it
  void assign(const Eigen::LLT<Eigen::MatrixXd> &llt);
  // x = K^-1 x, in place; x has size()
  void solve(double *x) const;
  int size() const { return n; }
  double memory_bytes() const { return double(l.capacity() * sizeof(double)); }

 private:
  int n = 0;
  std::vector<double> l;    // row i: L(i, 0..i), from offset i (i + 1) / 2
};

}    // namespace bcm

#endif
