/* BCM core: the inverse of a symmetric positive definite matrix (a block's K, core/body_blocks.h)
   from its Cholesky factor, K^-1 = L^-T L^-1, with the triangular structure of both steps used:
   about 2 n^3 / 3 multiply-adds in all, half of what solving K X = I for X costs. */
#ifndef BCM_CORE_SPD_INVERSE_H
#define BCM_CORE_SPD_INVERSE_H

#include <Eigen/Dense>

namespace bcm {

// K^-1 of a symmetric positive definite K (its lower triangle is read); false, and inv left
// unspecified, if K is not positive definite
bool spd_inverse(const Eigen::MatrixXd &K, Eigen::MatrixXd &inv);
// the same from Eigen's (successful) Cholesky decomposition of K
void spd_inverse(const Eigen::LLT<Eigen::MatrixXd> &llt, Eigen::MatrixXd &inv);

}    // namespace bcm

#endif
