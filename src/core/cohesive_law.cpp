/* BCM core: intact bond points, cohesive Tresca and Mohr-Coulomb laws. */
#include "core/cohesive_law.h"

#include "core/local_solver.h"

#include <cmath>

namespace bcm {
namespace {

// min over |x| <= c of 1/2 x.A x + g.x for a 2x2 SPD A: x = -(A + nu I)^-1 g with the
// smallest nu >= 0 giving |x| <= c (the secular equation |x(nu)| = c is monotone in nu)
Eigen::Vector2d disk_qp(const Eigen::Matrix2d &A, const Eigen::Vector2d &g, double c)
{
  auto x_of = [&](double nu) -> Eigen::Vector2d {
    return -(A + nu * Eigen::Matrix2d::Identity()).inverse() * g;
  };
  Eigen::Vector2d x = x_of(0.0);
  if (x.norm() <= c) return x;
  if (c <= 0.0) return Eigen::Vector2d::Zero();
  double lo = 0.0, hi = g.norm() / c;    // at nu = |g|/c, |x| <= |g|/nu = c
  for (int it = 0; it < 100 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (x_of(mid).norm() > c ? lo : hi) = mid;
  }
  x = x_of(hi);
  return x * (c / std::max(x.norm(), 1e-300));
}

}    // namespace

BondStatus cohesive_tresca(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double a, double c, Vec3 &r)
{
  // 1. glued: U = 0
  r = -(Winv * b);
  if (r.z() >= -a && std::hypot(r.x(), r.y()) <= c) return BondStatus::glued;

  const Eigen::Matrix2d Wtt = W.topLeftCorner<2, 2>();
  const Eigen::Vector2d Wtn = W.topRightCorner<2, 1>();
  const Eigen::Vector2d bt = b.head<2>();
  // 2. normal cap alone: R_n = -a, U_t = 0, and the bound active: U_n >= 0
  {
    const Eigen::Vector2d rt = -Wtt.inverse() * (bt - a * Wtn);
    const double un = b.z() + Wtn.dot(rt) - a * W(2, 2);
    if (rt.norm() <= c && un >= 0.0) {
      r = Vec3(rt.x(), rt.y(), -a);
      return BondStatus::tension_capped;
    }
  }
  // 3. shear cap alone: U_n = 0 eliminates R_n (Schur complement), |R_t| = c
  {
    const Eigen::Matrix2d S = Wtt - Wtn * Wtn.transpose() / W(2, 2);
    const Eigen::Vector2d g = bt - Wtn * b.z() / W(2, 2);
    const Eigen::Vector2d rt = disk_qp(S, g, c);
    const double rn = -(b.z() + Wtn.dot(rt)) / W(2, 2);
    if (rn >= -a) {
      r = Vec3(rt.x(), rt.y(), rn);
      return BondStatus::shear_capped;
    }
  }
  // 4. both caps
  const Eigen::Vector2d rt = disk_qp(Wtt, bt - a * Wtn, c);
  r = Vec3(rt.x(), rt.y(), -a);
  return BondStatus::both_capped;
}

bool cohesive_mohr_coulomb(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double a, double c, Vec3 &r)
{
  // R~ = R + a e_n satisfies Signorini-Coulomb for b~ = b - a W e_n, mu = c / a
  const Vec3 bs = b - a * W.col(2);
  Vec3 rs;
  const ContactStatus st = signorini_coulomb(W, Winv, bs, a > 0.0 ? c / a : 0.0, rs);
  r = rs - Vec3(0.0, 0.0, a);
  return st == ContactStatus::stick;
}

}    // namespace bcm
