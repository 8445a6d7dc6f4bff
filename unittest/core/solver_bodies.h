// Bodies and contact points for the solver tests of the core.
#ifndef BCM_TEST_SOLVER_BODIES_H
#define BCM_TEST_SOLVER_BODIES_H

#include "core/delassus.h"
#include "core/nlgs.h"

namespace bcm_test {

// a box of mass m and sides (a, b, c) (its position only sets lever arms)
inline bcm::SolverBody box(double m, double a, double b, double c)
{
  bcm::SolverBody s;
  s.inv_mass = bcm::Mat3::Identity() / m;
  s.inv_inertia =
      bcm::Vec3(12.0 / (m * (b * b + c * c)), 12.0 / (m * (a * a + c * c)), 12.0 / (m * (a * a + b * b))).asDiagonal();
  return s;
}

// a Coulomb point (mu 0.5) between bodies a and b at lever arms ra, rb, normal n from a to b
inline bcm::SolverContact point(int a, int b, const bcm::Vec3 &ra, const bcm::Vec3 &rb, const bcm::Vec3 &n)
{
  bcm::SolverContact c;
  c.a = a, c.b = b, c.ra = ra, c.rb = rb, c.frame = bcm::contact_frame(n), c.mu = 0.5;
  return c;
}

}    // namespace bcm_test

#endif
