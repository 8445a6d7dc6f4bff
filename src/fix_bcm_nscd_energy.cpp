/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// fix bcm/nscd: the energy account of a step (doc/Howto_bcm.rst, "Energy account"): kinetic
// energy of the cells and stress walls, work of the external forces, of the moving walls and of
// the point impulses, the elastic energy stored in the bonds, and the residual of the balance.

#include "fix_bcm_nscd.h"

#include "atom.h"
#include "bcm_walls.h"
#include "comm.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using bcm::Vec3;

namespace {
Vec3 vec_of(const double *v) { return Vec3(v[0], v[1], v[2]); }
}    // namespace

// before the solve: every body's velocity at the start of the step (ghosts too); the angular
// velocity is that of the inertia at the predicted configuration
void FixBCMNSCD::energy_begin()
{
  const int nall = atom->nlocal + atom->nghost;
  v_start.assign(bodies.size(), Vec3::Zero());
  w_start.assign(bodies.size(), Vec3::Zero());
  for (int i = 0; i < nall; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    v_start[i] = vec_of(atom->v[i]);
    w_start[i] = inv_inertia0[i] * vec_of(atom->angmom[i]);
  }
  for (std::size_t k = 0; k < walls->size(); k++)
    v_start[nall + k] = (*walls)[k].v_start * Vec3::Unit((*walls)[k].dim);
}

// after the solve: the terms of the step, summed over ranks
void FixBCMNSCD::energy_end()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double h = update->dt;
  // ke0, ke1, work of external forces, of moving walls, of the point impulses, the elastic
  // energy stored in the bonds at the end of the step, the same at this step's predicted
  // openings, and the external forces' term -h f . (u^(k+1) - u^k) / 2
  double e[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const double m = atom->rmass[i];
    const Vec3 &v0 = v_start[i], &w0 = w_start[i], &v1 = bodies[i].v, &w1 = bodies[i].w;
    const bcm::Mat3 I = inv_inertia0[i].inverse();
    e[0] += 0.5 * m * v0.squaredNorm() + 0.5 * w0.dot(I * w0);
    e[1] += 0.5 * m * v1.squaredNorm() + 0.5 * w1.dot(I * w1);
    e[2] += h * (vec_of(atom->f[i]).dot(0.5 * (v0 + v1)) + vec_of(atom->torque[i]).dot(0.5 * (w0 + w1)));
    e[7] -= 0.5 * h * (vec_of(atom->f[i]).dot(v1 - v0) + vec_of(atom->torque[i]).dot(w1 - w0));
  }
  if (comm->me == 0)
    for (std::size_t k = 0; k < walls->size(); k++) {
      const auto &w = (*walls)[k];
      if (w.style != BCMWalls::STRESS) continue;
      e[0] += 0.5 * w.mass * w.v_start * w.v_start;
      e[1] += 0.5 * w.mass * w.velocity * w.velocity;
      e[2] += h * w.push * 0.5 * (w.v_start + w.velocity);
      e[3] += walls->brake(k) * 0.5 * (w.v_start + w.velocity);    // the speed limit works like a driven wall
      e[7] -= 0.5 * (h * w.push + walls->brake(k)) * (w.velocity - w.v_start);
    }
  for (const auto &c : contacts) {
    const bool wall = c.a >= nall;
    const Vec3 va = 0.5 * (v_start[c.a] + bodies[c.a].v), wa = 0.5 * (w_start[c.a] + bodies[c.a].w);
    const Vec3 vb = 0.5 * (v_start[c.b] + bodies[c.b].v), wb = 0.5 * (w_start[c.b] + bodies[c.b].w);
    const Vec3 u = c.frame * ((vb + wb.cross(c.rb)) - (va + wa.cross(c.ra)));
    const double share = copy_share(c);    // of an elastic point held by several ranks
    e[4] += share * c.r.dot(u);
    e[5] += share * bcm::stored_energy(c);
    if (c.law == bcm::SolverContact::ELASTIC) e[6] += share * 0.5 * c.bias.dot(c.bias.cwiseQuotient(c.compliance));
    // a wall that moves by its prescribed velocity works on the cell it pushes
    if (wall && (*walls)[c.a - nall].style != BCMWalls::STRESS) e[3] += va.dot(c.frame.transpose() * c.r);
  }
  double all[8];
  MPI_Allreduce(e, all, 8, MPI_DOUBLE, MPI_SUM, world);
  energy.kinetic = all[1];
  energy.external += all[2];
  energy.walls += all[3];
  // the points' work that the bonds do not store is dissipated
  energy.dissipated -= all[4] + (all[5] - energy.elastic);
  // of that, what the discretisation adds, of either sign: the bonds' stored energy changing
  // from the end of the last step to the openings predicted for this one, and the external
  // forces' term (doc/Howto_bcm.rst, "Energy account")
  energy.remainder = all[7] - (all[6] - energy.elastic);
  energy.elastic = all[5];
  energy.residual = (all[1] - all[0]) - all[2] - all[3] - all[4];
}
