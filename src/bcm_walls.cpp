/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// The planar walls of fix bcm/nscd.

#include "bcm_walls.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>

using namespace LAMMPS_NS;
using bcm::Mat3;
using bcm::Vec3;

BCMWalls::BCMWalls(LAMMPS *lmp, const std::string &fix_style) : Pointers(lmp), style(fix_style) {}

int BCMWalls::parse(int iarg, int narg, char **arg)
{
  if (iarg + 3 >= narg) utils::missing_cmd_args(FLERR, style + " wall", error);
  Wall w{};
  const std::string face = arg[iarg + 1];
  static const char *faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  const int f = int(std::find(faces, faces + 6, face) - faces);
  if (f == 6) error->all(FLERR, "Fix {} wall face must be xlo, xhi, ylo, yhi, zlo or zhi, got {}", style, face);
  w.dim = f / 2;
  w.side = (f % 2) ? 1 : -1;
  for (const auto &o : walls)
    if (o.dim == w.dim && o.side == w.side) error->all(FLERR, "Fix {} wall {} given twice", style, face);
  const std::string kind = arg[iarg + 2];
  w.position = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
  iarg += 4;
  w.mu = 0.0;
  w.mass = -1.0;
  w.vmax = std::numeric_limits<double>::infinity();
  w.ivar = -1;
  if (kind == "fixed") {
    w.style = FIXED;
  } else if (kind == "velocity" || kind == "stress") {
    w.style = kind == "velocity" ? MOVING : STRESS;
    if (iarg >= narg) utils::missing_cmd_args(FLERR, style + " wall " + kind, error);
    if (utils::strmatch(arg[iarg], "^v_")) w.var = arg[iarg] + 2;
    else w.value = utils::numeric(FLERR, arg[iarg], false, lmp);
    if (w.var.empty() && !std::isfinite(w.value))
      error->all(FLERR, "Fix {} wall {} {} {} is not a finite number", style, face, kind, w.value);
    if (w.style == STRESS && w.var.empty() && w.value < 0.0)
      error->all(FLERR, "Fix {} wall {} stress {} is negative: a wall can only push", style, face, w.value);
    iarg++;
  } else {
    error->all(FLERR, "Fix {} wall style must be fixed, velocity or stress, got {}", style, kind);
  }
  // optional per-wall settings
  while (iarg + 1 < narg) {
    if (strcmp(arg[iarg], "mass") == 0) {
      if (w.style != STRESS) error->all(FLERR, "Fix {} wall mass applies to stress walls only", style);
      w.mass = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(w.mass > 0.0)) error->all(FLERR, "Fix {} wall mass must be positive, got {}", style, w.mass);
      iarg += 2;
    } else if (strcmp(arg[iarg], "vmax") == 0) {
      if (w.style != STRESS) error->all(FLERR, "Fix {} wall vmax applies to stress walls only", style);
      w.vmax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(w.vmax > 0.0) || !std::isfinite(w.vmax))
        error->all(FLERR, "Fix {} wall vmax must be a positive speed, got {}", style, w.vmax);
      iarg += 2;
    } else if (strcmp(arg[iarg], "wmu") == 0) {
      w.mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(w.mu >= 0.0)) error->all(FLERR, "Fix {} wall wmu must be >= 0, got {}", style, w.mu);
      iarg += 2;
    } else break;
  }
  walls.push_back(w);
  return iarg;
}

void BCMWalls::init(double default_mass)
{
  for (auto &w : walls) {
    if (!w.var.empty()) {
      w.ivar = input->variable->find(w.var.c_str());
      if (w.ivar < 0) error->all(FLERR, "Variable {} for fix {} wall does not exist", w.var, style);
      if (!input->variable->equalstyle(w.ivar))
        error->all(FLERR, "Variable {} for fix {} wall is not equal-style", w.var, style);
    }
    if (w.style == STRESS && w.mass < 0.0) w.mass = default_mass;
  }
}

void BCMWalls::setup(int groupbit)
{
  for (const auto &w : walls) {
    const int d = w.dim;
    if (domain->periodicity[d])
      error->all(FLERR, "Fix {} wall {} is on a periodic axis: use a non-periodic boundary there", style, name(w));
    // boundary 'f': the box does not move, a wall outside it touches nothing
    const double lo = domain->boxlo[d], hi = domain->boxhi[d], eps = 1e-12 * (hi - lo);
    if (domain->boundary[d][w.side < 0 ? 0 : 1] == 1 && (w.position < lo - eps || w.position > hi + eps))
      error->all(FLERR, "Fix {} wall {} at {} is outside the box [{}, {}]", style, name(w), w.position, lo, hi);
    for (const auto &o : walls)
      if (o.dim == d && w.side < 0 && o.side > 0 && !(w.position < o.position))
        error->all(FLERR, "Fix {} walls {} at {} and {} at {} are crossed: lo must be below hi", style, name(w),
                   w.position, name(o), o.position);
    check_target(w, target(w));
    if (w.style == STRESS && !(area(w) > 0.0)) error->all(FLERR, "Fix {} stress wall has no area", style);
  }
  // every cell starts on the side of each wall where the cells belong
  check_sides(groupbit, -1);
}

void BCMWalls::check_sides(int groupbit, bigint step) const
{
  if (walls.empty()) return;
  std::vector<tagint> bad(walls.size(), MAXTAGINT), bad_all(walls.size());
  for (std::size_t k = 0; k < walls.size(); k++) {
    const Wall &w = walls[k];
    const Vec3 n = -w.side * Vec3::Unit(w.dim);
    const double offset = n.dot(w.position * Vec3::Unit(w.dim));
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & groupbit) && n.dot(Vec3(atom->x[i][0], atom->x[i][1], atom->x[i][2])) < offset)
        bad[k] = std::min(bad[k], atom->tag[i]);
  }
  MPI_Allreduce(bad.data(), bad_all.data(), int(walls.size()), MPI_LMP_TAGINT, MPI_MIN, world);
  for (std::size_t k = 0; k < walls.size(); k++) {
    if (bad_all[k] == MAXTAGINT) continue;
    const Wall &w = walls[k];
    if (step < 0)
      error->all(FLERR, "Fix {} wall {} at {}: cell {} starts on the wrong side of it", style, name(w), w.position,
                 bad_all[k]);
    error->all(FLERR,
               "Fix {} wall {} at {}: the centre of cell {} passed through it at step {} (it moved more than the "
               "alert distance in one step): lower the time step, raise alert, or slow the wall",
               style, name(w), w.position, bad_all[k], step);
  }
}

std::string BCMWalls::name(const Wall &w)
{
  return std::string(1, "xyz"[w.dim]) + (w.side < 0 ? "lo" : "hi");
}

void BCMWalls::check_target(const Wall &w, double value) const
{
  if (w.style == FIXED) return;
  const char *what = w.style == STRESS ? "stress" : "velocity";
  if (!std::isfinite(value))
    error->all(FLERR, "Fix {} wall {} {} {} is not a finite number", style, name(w), what, value);
  if (w.style == STRESS && value < 0.0)
    error->all(FLERR, "Fix {} wall stress {} is negative: a wall can only push", style, value);
}

double BCMWalls::target(const Wall &w) const
{
  if (w.var.empty()) return w.value;
  modify->clearstep_compute();
  const double v = input->variable->compute_equal(w.ivar);
  modify->addstep_compute(update->ntimestep + 1);
  return v;
}

// the wall's area: the box cross-section, or the span between opposite walls where there are
double BCMWalls::area(const Wall &w) const
{
  double a = 1.0;
  for (int d = 0; d < 3; d++) {
    if (d == w.dim) continue;
    double lo = domain->boxlo[d], hi = domain->boxhi[d];
    for (const auto &o : walls)
      if (o.dim == d) (o.side < 0 ? lo : hi) = o.position;
    a *= hi - lo;
  }
  return a;
}

void BCMWalls::predict(double h, double theta, int first, std::vector<bcm::SolverBody> &bodies,
                       std::vector<Mat3> &inv_mass)
{
  for (std::size_t k = 0; k < walls.size(); k++) {
    Wall &w = walls[k];
    const int iw = first + int(k);
    w.pos_m = w.position + (1.0 - theta) * h * w.velocity;
    w.v_start = w.velocity;
    w.push = 0.0;
    const Vec3 axis = Vec3::Unit(w.dim);
    if (w.style == MOVING) {
      w.velocity = target(w);
      check_target(w, w.velocity);
    } else if (w.style == FIXED) {
      w.velocity = 0.0;
    } else {
      // the imposed stress pushes the wall into the sample: force -side sigma A along its axis
      const double sigma = target(w);
      check_target(w, sigma);
      inv_mass[iw] = axis * axis.transpose() / w.mass;
      w.push = -w.side * sigma * area(w);
      w.v_free = w.velocity + h * w.push / w.mass;
      w.velocity = limited(w, w.v_free);
    }
    bodies[iw].v = w.velocity * axis;
  }
}

void BCMWalls::plane(std::size_t k, Vec3 &normal, double &offset) const
{
  const Wall &w = walls[k];
  normal = -w.side * Vec3::Unit(w.dim);    // toward the cells
  offset = normal.dot(w.pos_m * Vec3::Unit(w.dim));
}

void BCMWalls::sum_impulses(int first, std::vector<bcm::SolverBody> &bodies, const std::vector<Mat3> &inv_mass)
{
  if (walls.empty()) return;
  std::vector<double> dp(walls.size()), all(walls.size());
  for (std::size_t k = 0; k < walls.size(); k++) dp[k] = bodies[first + k].dp.dot(Vec3::Unit(walls[k].dim));
  MPI_Allreduce(dp.data(), all.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
  for (std::size_t k = 0; k < walls.size(); k++) {
    const int iw = first + int(k);
    Wall &w = walls[k];
    if (w.style != STRESS) continue;
    // the limit applies to the velocity all the impulses so far give, not to each sweep's change
    w.v_free += (inv_mass[iw] * (all[k] * Vec3::Unit(w.dim)))[w.dim];
    bodies[iw].v = limited(w, w.v_free) * Vec3::Unit(w.dim);
  }
}

std::vector<double> BCMWalls::multiplicity(const std::vector<bcm::SolverContact> &contacts, int first) const
{
  std::vector<double> users(walls.size(), 0.0), mult(walls.size(), 1.0);
  for (const auto &c : contacts)
    if (c.a >= first) users[c.a - first] = 1.0;
  if (!walls.empty()) MPI_Allreduce(users.data(), mult.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
  return mult;
}

void BCMWalls::collect_forces(const std::vector<bcm::SolverContact> &contacts, int first,
                      const std::vector<bcm::SolverBody> &bodies, double h)
{
  if (walls.empty()) return;
  std::vector<double> wf(walls.size(), 0.0), wfa(walls.size(), 0.0);
  for (const auto &c : contacts)
    if (c.a >= first) {
      const Wall &w = walls[c.a - first];
      // the cells push the wall outward, along side * e_d: compressive > 0
      wf[c.a - first] += -w.side * (c.frame.transpose() * c.r).dot(Vec3::Unit(w.dim)) / h;
    }
  MPI_Allreduce(wf.data(), wfa.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
  for (std::size_t k = 0; k < walls.size(); k++) {
    walls[k].force = wfa[k];
    walls[k].velocity = bodies[first + k].v.dot(Vec3::Unit(walls[k].dim));
  }
}

double BCMWalls::limited(const Wall &w, double velocity)
{
  // the wall moves into the sample along -side
  return -w.side * velocity > w.vmax ? -w.side * w.vmax : velocity;
}

void BCMWalls::correct(double h, double theta)
{
  for (auto &w : walls) w.position = w.pos_m + theta * h * w.velocity;
}

double BCMWalls::output(int index) const
{
  const int k = index / NOUTPUT, which = index % NOUTPUT;
  if (k < 0 || k >= int(walls.size())) return 0.0;
  return which == 0 ? walls[k].position : which == 1 ? walls[k].velocity : walls[k].force;
}

void BCMWalls::pack_restart(std::vector<double> &buf) const
{
  buf.push_back(double(walls.size()));
  for (const auto &w : walls) buf.insert(buf.end(), {w.position, w.velocity, w.force});
}

int BCMWalls::unpack_restart(const double *d)
{
  const int n = int(d[0]);
  if (n != int(walls.size()))
    error->all(FLERR, "Fix {}: the restart file has {} walls, the fix command {}", style, n, walls.size());
  for (int k = 0; k < n; k++) {
    walls[k].position = d[1 + 3 * k];
    walls[k].velocity = d[2 + 3 * k];
    walls[k].force = d[3 + 3 * k];
  }
  return 1 + 3 * n;
}
