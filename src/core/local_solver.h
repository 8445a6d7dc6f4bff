/* BCM core: the one-contact problems solved inside a Gauss-Seidel sweep (doc/Howto_bcm.rst, "Contact law").
   Local coordinates are (t, s, n): two tangents, then the normal pointing from body A to body B.
   U = b + W r is the relative velocity of B with respect to A, r the impulse on B. */
#ifndef BCM_CORE_LOCAL_SOLVER_H
#define BCM_CORE_LOCAL_SOLVER_H

#include "core/polyhedron.h"

namespace bcm {

enum class ContactStatus { open, stick, slide };

// Signorini + Coulomb (doc/Howto_bcm.rst, "Contact law"): r_n >= 0, U_n >= 0, r_n U_n = 0; |r_t| <= mu r_n,
// U_t = 0 when |r_t| < mu r_n, U_t = -lambda r_t (lambda >= 0) when sliding. The exact solution
// for a symmetric positive definite W: enumeration of open / stick / slide, the slide case by a
// 1D root search on the direction of r_t on the cone (no box approximation of the cone).
ContactStatus signorini_coulomb(const Mat3 &W, const Vec3 &b, double mu, Vec3 &r);

// the same with W's inverse given (it is fixed over a time step)
ContactStatus signorini_coulomb(const Mat3 &W, const Mat3 &Winv, const Vec3 &b, double mu, Vec3 &r);

}    // namespace bcm

#endif
