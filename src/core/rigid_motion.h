/* BCM core: rigid-body kinematics of the Moreau-Jean theta-method (doc/Howto_bcm.rst, "Time step"). */
#ifndef BCM_CORE_RIGID_MOTION_H
#define BCM_CORE_RIGID_MOTION_H

#include "core/polyhedron.h"

#include <cmath>

namespace bcm {

// orientation after turning at constant angular velocity w (world frame) for dt: the
// exponential map, exact for the rotation it represents
inline Quat rotated(const Quat &q, const Vec3 &w, double dt)
{
  const double angle = w.norm() * dt;
  if (angle == 0.0) return q;
  return (Quat(Eigen::AngleAxisd(angle, w.normalized())) * q).normalized();
}

// world-frame inertia tensor and its inverse from principal moments and orientation
inline Mat3 world_inertia(const Quat &q, const Vec3 &moments)
{
  const Mat3 r = q.toRotationMatrix();
  return r * moments.asDiagonal() * r.transpose();
}

inline Mat3 world_inverse_inertia(const Quat &q, const Vec3 &moments)
{
  const Mat3 r = q.toRotationMatrix();
  return r * moments.cwiseInverse().asDiagonal() * r.transpose();
}

}    // namespace bcm

#endif
