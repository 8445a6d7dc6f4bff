/* BCM core: the one-point problem of an intact bond point (doc/Howto_bcm.rst, "Bonds").
   Cohesive Tresca: the point is glued (U = 0) while its impulse stays inside
   K = {R_n >= -a} x {|R_t| <= c}, a = C_t s h, c = C_s s h; on the boundary of K the impulse is
   capped and the point may open or slip: R = argmin_{R in K} 1/2 R.W R + b.R (exact, by active
   sets), which is -U in the normal cone of K at R. Local coordinates (t, s, n) as in
   local_solver.h. */
#ifndef BCM_CORE_COHESIVE_LAW_H
#define BCM_CORE_COHESIVE_LAW_H

#include "core/polyhedron.h"

namespace bcm {

enum class BondStatus { glued, tension_capped, shear_capped, both_capped };

BondStatus cohesive_tresca(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double a, double c, Vec3 &r);

// Mohr-Coulomb variant of LMGC90 (IQS_MOHR_DS_CLB): Signorini-Coulomb on the
// shifted impulse R + (0, 0, a) with friction c / a. Returns true while the point sticks.
bool cohesive_mohr_coulomb(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double a, double c, Vec3 &r);

}    // namespace bcm

#endif
