/* BCM core: the Moreau-Jean theta-method's predictor and corrector for one rigid cell
   (doc/Howto_bcm.rst, "Time step"): contacts are found at q_m = q + (1 - theta) h u^k and the
   step ends at q^{k+1} = q_m + theta h u^{k+1}. */
#ifndef BCM_CORE_THETA_SCHEME_H
#define BCM_CORE_THETA_SCHEME_H

#include "core/rigid_motion.h"

namespace bcm {

struct Pose {
  Vec3 x;    // centre of mass
  Quat q;    // orientation (body to world)
};

// the predicted configuration from velocity v and angular velocity w (world frame)
inline Pose theta_predict(const Pose &p, const Vec3 &v, const Vec3 &w, double theta, double h)
{
  return {p.x + (1.0 - theta) * h * v, rotated(p.q, w, (1.0 - theta) * h)};
}

// the end of the step from the predicted configuration and the new velocities
inline Pose theta_correct(const Pose &m, const Vec3 &v, const Vec3 &w, double theta, double h)
{
  return {m.x + theta * h * v, rotated(m.q, w, theta * h)};
}

}    // namespace bcm

#endif
