/* BCM core: one-contact Signorini-Coulomb solver. */
#include "core/local_solver.h"

#include <cmath>

namespace bcm {
namespace {

using Vec2 = Eigen::Vector2d;

// on the cone surface, r = r_n (mu cos phi, mu sin phi, 1): r_n from U_n = 0, and the residual
// of "U_t antiparallel to r_t": g = U_t x e(phi) (zero when parallel), h = U_t . e(phi) (< 0)
struct SlideTrial {
  double rn, g, h;
  Vec3 r;
};

SlideTrial slide_trial(const Mat3 &W, const Vec3 &b, double mu, double phi)
{
  const Vec3 d(mu * std::cos(phi), mu * std::sin(phi), 1.0);
  const Vec3 wd = W * d;
  SlideTrial s;
  s.rn = wd.z() > 0.0 ? -b.z() / wd.z() : -1.0;
  s.r = s.rn * d;
  const Vec3 u = b + s.rn * wd;    // W r = r_n W d
  s.g = u.x() * std::sin(phi) - u.y() * std::cos(phi);
  s.h = u.x() * std::cos(phi) + u.y() * std::sin(phi);
  return s;
}

// the trial along the unit tangent direction e; the same quantities as slide_trial without
// trigonometry
SlideTrial slide_trial(const Mat3 &W, const Vec3 &b, double mu, const Vec2 &e)
{
  const Vec3 d(mu * e.x(), mu * e.y(), 1.0);
  const Vec3 wd = W * d;
  SlideTrial s;
  s.rn = wd.z() > 0.0 ? -b.z() / wd.z() : -1.0;
  s.r = s.rn * d;
  const Vec3 u = b + s.rn * wd;
  s.g = u.x() * e.y() - u.y() * e.x();
  s.h = u.x() * e.x() + u.y() * e.y();
  return s;
}

// secant steps on t, the direction e(t) = (e0 + t e0_perp) / |.| (the half circle around e0): the
// slide direction is next to the stick trial's, and the map from t to the angle is monotone, so
// this is the secant on the angle without its sines and cosines
bool slide_near(const Mat3 &W, const Vec3 &b, double mu, const Vec2 &e0, Vec3 &r)
{
  const Vec2 p0(-e0.y(), e0.x());
  auto along = [&](double t) { return Vec2((e0 + t * p0) / std::sqrt(1.0 + t * t)); };
  double t0 = 0.0, t1 = 1e-3;
  SlideTrial s0 = slide_trial(W, b, mu, e0), s1 = slide_trial(W, b, mu, along(t1));
  for (int it = 0; it < 12 && std::fabs(s1.g - s0.g) > 0.0; ++it) {
    const double t2 = t1 - s1.g * (t1 - t0) / (s1.g - s0.g);
    t0 = t1, s0 = s1, t1 = t2, s1 = slide_trial(W, b, mu, along(t1));
    if (std::fabs(s1.g) <= 1e-14 * (std::fabs(s1.h) + std::fabs(b.z()) + 1e-300)) {
      if (s1.rn >= 0.0 && s1.h <= 0.0) {
        r = s1.r;
        return true;
      }
      return false;
    }
  }
  return false;
}

bool refine(const Mat3 &W, const Vec3 &b, double mu, double lo, double hi, SlideTrial glo, Vec3 &r)
{
  // bisection on the sign change of g in [lo, hi]
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const SlideTrial gm = slide_trial(W, b, mu, mid);
    if ((gm.g < 0.0) == (glo.g < 0.0)) lo = mid, glo = gm;
    else hi = mid;
    if (hi - lo < 1e-13) break;
  }
  const SlideTrial s = slide_trial(W, b, mu, 0.5 * (lo + hi));
  if (!(s.rn >= 0.0) || s.h > 0.0) return false;
  r = s.r;
  return true;
}

}    // namespace

ContactStatus signorini_coulomb(const Mat3 &W, const Vec3 &b, double mu, Vec3 &r)
{
  return signorini_coulomb(W, W.inverse(), b, mu, r);
}

ContactStatus signorini_coulomb(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double mu, Vec3 &r)
{
  // open: the contact separates without any impulse
  if (b.z() >= 0.0) {
    r.setZero();
    return ContactStatus::open;
  }
  if (mu <= 0.0) {
    r = Vec3(0.0, 0.0, -b.z() / W(2, 2));
    return ContactStatus::slide;
  }
  // stick: U = 0
  const Vec3 rs = -(Winv * b);
  if (rs.z() > 0.0 && rs.x() * rs.x() + rs.y() * rs.y() <= mu * mu * rs.z() * rs.z()) {
    r = rs;
    return ContactStatus::stick;
  }
  // slide: first a few secant steps on the direction from the stick trial's, then a bracketed
  // search over the whole circle of directions
  const double rst = std::sqrt(rs.x() * rs.x() + rs.y() * rs.y());
  if (rst > 0.0) {
    const Vec2 e0(rs.x() / rst, rs.y() / rst);
    if (slide_near(W, b, mu, e0, r)) return ContactStatus::slide;
  }
  const double phi0 = std::atan2(rs.y(), rs.x());
  constexpr int NSAMPLE = 36;
  SlideTrial prev = slide_trial(W, b, mu, phi0);
  for (int k = 1; k <= NSAMPLE; ++k) {
    const double lo = phi0 + 2.0 * M_PI * (k - 1) / NSAMPLE, hi = phi0 + 2.0 * M_PI * k / NSAMPLE;
    const SlideTrial cur = slide_trial(W, b, mu, hi);
    if ((prev.g < 0.0) != (cur.g < 0.0) && (prev.h < 0.0 || cur.h < 0.0))
      if (refine(W, b, mu, lo, hi, prev, r)) return ContactStatus::slide;
    prev = cur;
  }
  // no slide solution found (W far from isotropic with large mu): the projection of the stick
  // trial onto the cone, a consistent approximation the sweep keeps improving
  const double rn = std::max(0.0, rs.z());
  const double rt = std::hypot(rs.x(), rs.y());
  r = Vec3(rt > 0.0 ? rs.x() * mu * rn / rt : 0.0, rt > 0.0 ? rs.y() * mu * rn / rt : 0.0, rn);
  return ContactStatus::slide;
}

}    // namespace bcm
