// The theta-method's predictor and corrector: a step at constant velocity is exact for every
// theta, the two half-rotations compose to the rotation of the whole step.
#include "core/theta_scheme.h"

#include <gtest/gtest.h>

using namespace bcm;

TEST(ThetaScheme, ConstantMotionIsExactForEveryTheta)
{
  const Vec3 v(0.3, -1.0, 2.0), w(0.0, 0.0, 4.0);
  const Pose p{Vec3(1.0, 2.0, 3.0), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitX()))};
  const double h = 0.01;
  for (const double theta : {0.5, 0.75, 1.0}) {
    const Pose m = theta_predict(p, v, w, theta, h);
    EXPECT_NEAR((m.x - (p.x + (1.0 - theta) * h * v)).norm(), 0.0, 1e-15);
    const Pose e = theta_correct(m, v, w, theta, h);
    EXPECT_NEAR((e.x - (p.x + h * v)).norm(), 0.0, 1e-14);
    const Quat whole = Quat(Eigen::AngleAxisd(w.norm() * h, w.normalized())) * p.q;
    EXPECT_NEAR(e.q.angularDistance(whole), 0.0, 1e-12);
  }
}
