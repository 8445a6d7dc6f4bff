/* BCM core: the 3x3 Delassus block of one contact point (doc/Howto_bcm.rst, "Contact law"):
   W = P [ iM_a + iM_b - [r_a]x iI_a [r_a]x - [r_b]x iI_b [r_b]x ] P^T, P = rows (t, s, n). */
#ifndef BCM_CORE_DELASSUS_H
#define BCM_CORE_DELASSUS_H

#include "core/polyhedron.h"

namespace bcm {

inline Mat3 cross_matrix(const Vec3 &r)
{
  Mat3 m;
  m << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return m;
}

// world-frame response of one body to a unit impulse at lever arm r: iM - [r]x iI [r]x
inline Mat3 body_response(const Mat3 &inv_mass, const Mat3 &inv_inertia, const Vec3 &r)
{
  const Mat3 rx = cross_matrix(r);
  return inv_mass - rx * inv_inertia * rx;
}

inline Mat3 delassus(const Mat3 &frame, const Mat3 &response_a, const Mat3 &response_b)
{
  return frame * (response_a + response_b) * frame.transpose();
}

// an orthonormal frame with n last: rows t, s, n (world -> local)
inline Mat3 contact_frame(const Vec3 &n)
{
  const Vec3 a = std::fabs(n.x()) < 0.6 ? Vec3::UnitX() : (std::fabs(n.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  const Vec3 t = n.cross(a).normalized();
  const Vec3 s = n.cross(t);
  Mat3 f;
  f.row(0) = t;
  f.row(1) = s;
  f.row(2) = n;
  return f;
}

}    // namespace bcm

#endif
