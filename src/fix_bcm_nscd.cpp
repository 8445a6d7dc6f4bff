/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "fix_bcm_nscd.h"

#include "atom.h"
#include "atom_vec_body.h"
#include "body_bcm_cell.h"
#include "bond_bcm.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

#include "core/delassus.h"
#include "core/polyhedron_contact.h"
#include "core/random.h"
#include "core/rigid_motion.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

using namespace LAMMPS_NS;
using namespace FixConst;
using bcm::Mat3;
using bcm::Quat;
using bcm::Vec3;

namespace {
enum { FIXED, VELOCITY_WALL, STRESS };
enum { FORWARD, ALTERNATE, RANDOM };
constexpr int NHIST = 7;    // doubles per history entry
constexpr double BOND_DRIFT_GAIN = 0.2;    // signed-gap correction of bond points (physics.md O11)
constexpr int NVECTOR_BASE = 8;

Quat quat_of(const double *q) { return Quat(q[0], q[1], q[2], q[3]); }
Vec3 vec_of(const double *v) { return Vec3(v[0], v[1], v[2]); }
}    // namespace

/* ---------------------------------------------------------------------- */

FixBCMNSCD::FixBCMNSCD(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), cells(nullptr), bond(nullptr), list(nullptr), cutoff(0.0), comm_mode(VELOCITY), last_sweeps(0),
    last_contacts(0), last_points(0), last_residual(0.0), last_min_gap(0.0), du_ext(0.0), m_min(0.0), nonconverged(0), nsteps(0), total_sweeps(0),
    total_point_sweeps(0), total_cells(0), time_detect(0.0), time_solve(0.0), warnings(0)
{
  theta = 0.5;
  tol = 1.0e-4;
  relax = 1.0;
  alert = -1.0;
  max_sweeps = 1000;
  check_every = 10;
  order_style = ALTERNATE;
  seed = 12345;
  mu_default = 0.4;
  regularize = 0.05;
  const int nt = atom->ntypes;
  std::vector<std::tuple<int, int, int, int, double>> mu_pairs;

  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto need = [&](int n) {
      if (iarg + n >= narg) utils::missing_cmd_args(FLERR, "fix bcm/nscd " + key, error);
    };
    if (key == "theta") {
      need(1);
      theta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (theta < 0.5 || theta > 1.0) error->all(FLERR, "Fix bcm/nscd theta must be in [0.5, 1], got {}", theta);
      iarg += 2;
    } else if (key == "tol") {
      need(1);
      tol = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(tol > 0.0)) error->all(FLERR, "Fix bcm/nscd tol must be positive, got {}", tol);
      iarg += 2;
    } else if (key == "sweeps") {
      need(1);
      max_sweeps = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (max_sweeps < 1) error->all(FLERR, "Fix bcm/nscd sweeps must be at least 1, got {}", max_sweeps);
      iarg += 2;
    } else if (key == "check") {
      need(1);
      check_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (check_every < 1) error->all(FLERR, "Fix bcm/nscd check must be at least 1, got {}", check_every);
      iarg += 2;
    } else if (key == "relax") {
      need(1);
      relax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(relax > 0.0 && relax <= 1.0)) error->all(FLERR, "Fix bcm/nscd relax must be in (0, 1], got {}", relax);
      iarg += 2;
    } else if (key == "order") {
      need(1);
      const std::string o = arg[iarg + 1];
      if (o == "forward") order_style = FORWARD;
      else if (o == "alternate") order_style = ALTERNATE;
      else if (o == "random") order_style = RANDOM;
      else error->all(FLERR, "Fix bcm/nscd order must be forward, alternate or random, got {}", o);
      iarg += 2;
    } else if (key == "seed") {
      need(1);
      seed = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (seed <= 0) error->all(FLERR, "Fix bcm/nscd seed must be positive, got {}", seed);
      iarg += 2;
    } else if (key == "alert") {
      need(1);
      alert = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(alert > 0.0)) error->all(FLERR, "Fix bcm/nscd alert distance must be positive, got {}", alert);
      iarg += 2;
    } else if (key == "regularize") {
      need(1);
      regularize = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(regularize >= 0.0)) error->all(FLERR, "Fix bcm/nscd regularize must be >= 0, got {}", regularize);
      iarg += 2;
    } else if (key == "mu") {
      need(1);
      mu_default = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(mu_default >= 0.0)) error->all(FLERR, "Fix bcm/nscd mu must be >= 0, got {}", mu_default);
      iarg += 2;
    } else if (key == "mu/pair") {
      need(3);
      int ilo, ihi, jlo, jhi;
      utils::bounds(FLERR, arg[iarg + 1], 1, nt, ilo, ihi, error);
      utils::bounds(FLERR, arg[iarg + 2], 1, nt, jlo, jhi, error);
      const double m = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      if (!(m >= 0.0)) error->all(FLERR, "Fix bcm/nscd mu/pair must be >= 0, got {}", m);
      mu_pairs.emplace_back(ilo, ihi, jlo, jhi, m);
      iarg += 4;
    } else if (key == "wall") {
      need(3);
      Wall w{};
      const std::string face = arg[iarg + 1];
      static const char *faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
      const int f = int(std::find(faces, faces + 6, face) - faces);
      if (f == 6) error->all(FLERR, "Fix bcm/nscd wall face must be xlo, xhi, ylo, yhi, zlo or zhi, got {}", face);
      w.dim = f / 2;
      w.side = (f % 2) ? 1 : -1;
      for (const auto &o : walls)
        if (o.dim == w.dim && o.side == w.side) error->all(FLERR, "Fix bcm/nscd wall {} given twice", face);
      const std::string style = arg[iarg + 2];
      w.position = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      iarg += 4;
      w.mu = 0.0;
      w.mass = -1.0;
      w.ivar = -1;
      if (style == "fixed") {
        w.style = FIXED;
      } else if (style == "velocity" || style == "stress") {
        w.style = style == "velocity" ? VELOCITY_WALL : STRESS;
        if (iarg >= narg) utils::missing_cmd_args(FLERR, "fix bcm/nscd wall " + style, error);
        if (utils::strmatch(arg[iarg], "^v_")) w.var = arg[iarg] + 2;
        else w.value = utils::numeric(FLERR, arg[iarg], false, lmp);
        if (w.style == STRESS && w.var.empty() && !(w.value >= 0.0))
          error->all(FLERR, "Fix bcm/nscd wall {} stress {} is negative: a wall can only push", face, w.value);
        iarg++;
      } else {
        error->all(FLERR, "Fix bcm/nscd wall style must be fixed, velocity or stress, got {}", style);
      }
      // optional per-wall settings
      while (iarg + 1 < narg) {
        if (strcmp(arg[iarg], "mass") == 0) {
          if (w.style != STRESS) error->all(FLERR, "Fix bcm/nscd wall mass applies to stress walls only");
          w.mass = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
          if (!(w.mass > 0.0)) error->all(FLERR, "Fix bcm/nscd wall mass must be positive, got {}", w.mass);
          iarg += 2;
        } else if (strcmp(arg[iarg], "wmu") == 0) {
          w.mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
          if (!(w.mu >= 0.0)) error->all(FLERR, "Fix bcm/nscd wall wmu must be >= 0, got {}", w.mu);
          iarg += 2;
        } else break;
      }
      walls.push_back(w);
    } else {
      error->all(FLERR, "Unknown fix bcm/nscd keyword {}", key);
    }
  }
  mu_type.assign(nt + 1, std::vector<double>(nt + 1, mu_default));
  for (const auto &[ilo, ihi, jlo, jhi, m] : mu_pairs)
    for (int i = ilo; i <= ihi; i++)
      for (int j = jlo; j <= jhi; j++) mu_type[i][j] = mu_type[j][i] = m;

  time_integrate = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NVECTOR_BASE + 3 * int(walls.size());
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  comm_forward = 6;
  comm_reverse = 6;
  restart_global = 1;
  restart_peratom = 1;
  maxexchange_dynamic = 1;
  maxexchange = 1;

  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  grow_arrays(atom->nmax);
}

FixBCMNSCD::~FixBCMNSCD()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixBCMNSCD::setmask()
{
  return POST_FORCE | FINAL_INTEGRATE | POST_RUN;
}

/* ---------------------------------------------------------------------- */

void FixBCMNSCD::init()
{
  cells = BodyBCMCell::of(atom);
  if (!cells) error->all(FLERR, "Fix bcm/nscd requires atom_style hybrid body bcm/cell ... bond");
  if (domain->dimension != 3) error->all(FLERR, "Fix bcm/nscd requires a 3d simulation");
  if (!comm->ghost_velocity) error->all(FLERR, "Fix bcm/nscd requires ghost velocities: use comm_modify vel yes");
  if (utils::strmatch(update->integrate_style, "^respa")) error->all(FLERR, "Fix bcm/nscd does not support run_style respa");

  bond = dynamic_cast<BondBCM *>(force->bond_match("bcm"));
  if (force->bond && !bond) error->all(FLERR, "Fix bcm/nscd works with bond_style bcm only");

  // time integration is ours alone; forces must be in f before our post_force
  bool after = false;
  for (const auto &fix : modify->get_fix_list()) {
    if (fix == this) {
      after = true;
      continue;
    }
    if (fix->time_integrate && (fix->groupbit & groupbit))
      error->all(FLERR, "Fix bcm/nscd and fix {} ({}) both integrate the same atoms", fix->id, fix->style);
    if (after && (fix->setmask() & POST_FORCE))
      error->all(FLERR, "Fix {} ({}) adds forces after fix bcm/nscd has solved the step: define it before",
                 fix->id, fix->style);
  }
  for (auto &w : walls)
    if (!w.var.empty()) {
      w.ivar = input->variable->find(w.var.c_str());
      if (w.ivar < 0) error->all(FLERR, "Variable {} for fix bcm/nscd wall does not exist", w.var);
      if (!input->variable->equalstyle(w.ivar))
        error->all(FLERR, "Variable {} for fix bcm/nscd wall is not equal-style", w.var);
    }

  // largest cell and total mass: the neighbour cutoff, the default alert distance and wall mass
  double rmax = 0.0, mass = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->body[i] >= 0) rmax = std::max(rmax, atom->radius[i]), mass += atom->rmass[i];
  double rmax_all, mass_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&mass, &mass_all, 1, MPI_DOUBLE, MPI_SUM, world);
  if (rmax_all <= 0.0) error->all(FLERR, "Fix bcm/nscd group has no cells");
  if (alert < 0.0) alert = 0.02 * rmax_all;
  for (auto &w : walls)
    if (w.style == STRESS && w.mass < 0.0) w.mass = mass_all;
  cutoff = 2.0 * rmax_all + alert;
  auto *req = neighbor->add_request(this, NeighConst::REQ_NEWTON_OFF);
  req->set_cutoff(cutoff);
  // ghosts must reach every neighbour's cell
  const double need = cutoff + neighbor->skin;
  if (comm->cutghostuser < need) comm->cutghostuser = need;
}

void FixBCMNSCD::init_list(int, NeighList *ptr)
{
  list = ptr;
}

void FixBCMNSCD::setup(int)
{
  for (auto &w : walls) {
    const double target = wall_target(w);
    if (w.style == STRESS && !(target >= 0.0))
      error->all(FLERR, "Fix bcm/nscd wall stress {} is negative: a wall can only push", target);
    if (w.style == STRESS && !(wall_area(w) > 0.0)) error->all(FLERR, "Fix bcm/nscd stress wall has no area");
  }
}

double FixBCMNSCD::wall_target(Wall &w)
{
  if (w.var.empty()) return w.value;
  modify->clearstep_compute();
  const double v = input->variable->compute_equal(w.ivar);
  modify->addstep_compute(update->ntimestep + 1);
  return v;
}

// the wall's area: the box cross-section, or the span between opposite walls where there are
double FixBCMNSCD::wall_area(const Wall &w) const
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

/* ----------------------------------------------------------------------
   the step (physics.md §4.1): predicted configuration, free velocities, detection, NLGS
------------------------------------------------------------------------- */

void FixBCMNSCD::setup_bodies()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double h = update->dt;
  const AtomVecBody *avec = cells->avec;
  bodies.assign(nall + walls.size(), bcm::SolverBody());
  inv_mass0.assign(nall + walls.size(), Mat3::Zero());
  inv_inertia0.assign(nall + walls.size(), Mat3::Zero());
  xm.assign(nall, Vec3::Zero());
  qm.assign(nall, Quat::Identity());
  vstart.assign(nall + walls.size(), Vec3::Zero());
  wstart.assign(nall + walls.size(), Vec3::Zero());
  mult.assign(nall, 0.0);
  shapes.resize(nall);
  shaped.assign(nall, 0);

  for (int i = 0; i < nall; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const auto &bonus = avec->bonus[atom->body[i]];
    const Quat q = quat_of(bonus.quat);
    const Vec3 moments = vec_of(bonus.inertia);
    const Vec3 v = vec_of(atom->v[i]), L = vec_of(atom->angmom[i]);
    const Vec3 w = bcm::world_inverse_inertia(q, moments) * L;
    // predicted configuration q_m = q + (1 - theta) h u (physics.md §1.3)
    xm[i] = vec_of(atom->x[i]) + (1.0 - theta) * h * v;
    qm[i] = bcm::rotated(q, w, (1.0 - theta) * h);
    inv_mass0[i] = Mat3::Identity() / atom->rmass[i];
    inv_inertia0[i] = bcm::world_inverse_inertia(qm[i], moments);
    if (i < nlocal) {
      // free velocity: external forces over the step; torque changes L, I taken at q_m
      bodies[i].v = v + h * vec_of(atom->f[i]) / atom->rmass[i];
      bodies[i].w = inv_inertia0[i] * (L + h * vec_of(atom->torque[i]));
    }
  }
  // the velocity change external forces give in one step, and the lightest cell: the scale
  // below which contact impulses count as nothing for convergence
  double scale[2] = {0.0, -1e300}, scale_all[2];
  for (int i = 0; i < nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->body[i] >= 0) {
      scale[0] = std::max(scale[0], h * vec_of(atom->f[i]).norm() / atom->rmass[i]);
      scale[1] = std::max(scale[1], -atom->rmass[i]);
    }
  MPI_Allreduce(scale, scale_all, 2, MPI_DOUBLE, MPI_MAX, world);
  // ... or, with no external force at all, a velocity of 1e-9 cell radii per step
  du_ext = std::max(scale_all[0], 1.0e-9 * cutoff / h);
  m_min = -scale_all[1];

  // ghosts get the owners' free velocities
  comm_mode = VELOCITY;
  comm->forward_comm(this);

  for (std::size_t k = 0; k < walls.size(); k++) {
    Wall &w = walls[k];
    const int iw = nall + int(k);
    w.pos_m = w.position + (1.0 - theta) * h * w.velocity;
    const Vec3 axis = Vec3::Unit(w.dim);
    if (w.style == VELOCITY_WALL) w.velocity = wall_target(w);
    else if (w.style == FIXED) w.velocity = 0.0;
    else {
      // the imposed stress pushes the wall into the sample: force -side sigma A along its axis
      const double sigma = wall_target(w);
      if (!(sigma >= 0.0)) error->all(FLERR, "Fix bcm/nscd wall stress {} is negative: a wall can only push", sigma);
      inv_mass0[iw] = axis * axis.transpose() / w.mass;
      w.velocity += h * (-w.side * sigma * wall_area(w)) / w.mass;
    }
    bodies[iw].v = w.velocity * axis;
  }
}

const bcm::ConvexBody &FixBCMNSCD::shape(int i)
{
  if (!shaped[i]) {
    shapes[i] = bcm::convex_body(bcm::transformed(cells->body_shape(atom->body[i]), qm[i], xm[i]), xm[i]);
    shaped[i] = 1;
  }
  return shapes[i];
}

void FixBCMNSCD::add_contacts(int a, int b, const bcm::ContactManifold &m, int own, tagint other, double mu,
                              const BondPoints *bp)
{
  const double h = update->dt;
  const Mat3 frame = bcm::contact_frame(m.normal);
  for (int k = 0; k < m.npoints; k++) {
    bcm::SolverContact c;
    c.a = a;
    c.b = b;
    c.frame = frame;
    // lever arms to the surface point of each body, not to the midpoint: with an
    // interpenetration g < 0 a midpoint arm would let a turning cell sink further each step
    const Vec3 half = 0.5 * m.points[k].gap * m.normal;
    c.ra = a < int(xm.size()) ? Vec3(m.points[k].x - half - xm[a]) : Vec3::Zero();
    c.rb = m.points[k].x + half - xm[b];
    c.mu = mu;
    c.shift = std::max(0.0, m.points[k].gap) / h;
    if (bp) {
      // an intact bond point: cohesive law, signed gap correction (physics.md O11)
      c.law = bp->law;
      c.cap_n = bp->cap_n;
      c.cap_t = bp->cap_t;
      c.bond = bp->index;
      // an opened face closes by a fifth of its gap per step; an overlap is not pushed apart
      // (the full signed g/h, fed back through unconverged steps, blew glued grains apart)
      c.shift = BOND_DRIFT_GAIN * std::max(0.0, m.points[k].gap) / h;
    }
    c.W.setZero();
    // warm start from the owner's history: same partner, point within a tenth of the cell size
    const Vec3 body_point = qm[own].conjugate() * (xm[b] + c.rb - xm[own]);
    const auto &hist = history[own];
    double best = 0.01 * atom->radius[own] * atom->radius[own];
    for (std::size_t e = 0; e + NHIST <= hist.size(); e += NHIST) {
      if (tagint(hist[e]) != other) continue;
      const double d2 = (Vec3(hist[e + 1], hist[e + 2], hist[e + 3]) - body_point).squaredNorm();
      if (d2 < best) best = d2, c.r = frame * (h * Vec3(hist[e + 4], hist[e + 5], hist[e + 6]));
    }
    contacts.push_back(c);
    point_gaps.push_back(m.points[k].gap);
    owner.push_back(own);
    partner.push_back(other);
  }
}

void FixBCMNSCD::detect()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  contacts.clear();
  point_gaps.clear();
  owner.clear();
  partner.clear();
  int npairs = 0;
  bcm::ContactManifold m;
  // cell-cell: each pair once, on the rank owning its lower-tag cell, which keeps its history
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(atom->mask[j] & groupbit) || atom->body[j] < 0 || tag[j] == tag[i]) continue;
      if (j >= nlocal && tag[j] < tag[i]) continue;
      const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
      if (bonded(a, tag[b])) continue;    // an intact bond carries this face
      if ((xm[b] - xm[a]).norm() > atom->radius[a] + atom->radius[b] + alert) continue;
      if (!bcm::collide(shape(a), shape(b), alert, m)) continue;
      npairs++;
      add_contacts(a, b, m, a, tag[b], mu_of(type[a], type[b]));
    }
  }
  if (bond) detect_bonds();

  // cell-wall
  for (std::size_t k = 0; k < walls.size(); k++) {
    const Wall &w = walls[k];
    const Vec3 n = -w.side * Vec3::Unit(w.dim);    // toward the cells
    const double offset = n.dot(w.pos_m * Vec3::Unit(w.dim));
    for (int i = 0; i < nlocal; i++) {
      if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
      if (n.dot(xm[i]) - offset > atom->radius[i] + alert) continue;
      if (!bcm::plane_contact(n, offset, shape(i), alert, m)) continue;
      npairs++;
      add_contacts(nall + int(k), i, m, i, -tagint(k + 1), w.mu);
    }
  }
  last_contacts = npairs;
}

// an intact bond joins owned cell i and the cell with ID t: t is among i's 1-2 special partners
bool FixBCMNSCD::bonded(int i, tagint t) const
{
  if (!bond || !atom->nspecial) return false;
  if (i >= atom->nlocal) return false;
  const tagint *sp = atom->special[i];
  for (int k = 0; k < atom->nspecial[i][0]; k++)
    if (sp[k] == t) return true;
  return false;
}

// every intact bond of this rank: points at the corners of the shared face (at most 4), each
// carrying S / n of the face's strength (physics.md §3)
void FixBCMNSCD::detect_bonds()
{
  const double h = update->dt;
  const tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  bond_info.clear();
  for (int e = 0; e < neighbor->nbondlist; e++) {
    const int type = bondlist[e][2];
    if (type <= 0) continue;
    const int i1 = bondlist[e][0], i2 = bondlist[e][1];
    if (atom->body[i1] < 0 || atom->body[i2] < 0) continue;
    const int a = tag[i1] < tag[i2] ? i1 : i2, b = tag[i1] < tag[i2] ? i2 : i1;
    const std::vector<int> na = cells->face_neighbors(atom->body[a]), nb = cells->face_neighbors(atom->body[b]);
    const int fa = int(std::find(na.begin(), na.end(), int(tag[b])) - na.begin());
    const int fb = int(std::find(nb.begin(), nb.end(), int(tag[a])) - nb.begin());
    if (fa == int(na.size()) || fb == int(nb.size()))
      error->one(FLERR, "Bond {}-{}: the cells share no face (their shapes need face neighbour IDs, as "
                 "create_grains writes them)", tag[a], tag[b]);
    const bcm::ConvexBody &A = shape(a), &B = shape(b);
    const Vec3 n = A.normal[fa];
    bcm::ContactManifold m;
    m.normal = n;
    m.kind = bcm::ContactManifold::FACE_A;
    std::vector<bcm::ContactPoint> pts;
    for (int v : A.faces[fa]) {
      const Vec3 &x = A.vertices[v];
      const double g = B.normal[fb].dot(x) - B.offset[fb];    // distance to b's face plane
      pts.push_back({x + 0.5 * g * n, g});
    }
    const int np = bcm::reduce_to_four(pts.data(), int(pts.size()), n);
    m.npoints = np;
    for (int k = 0; k < np; k++) m.points[k] = pts[k];
    const double area = A.area[fa];
    BondInfo info;
    info.a = a, info.b = b, info.type = type, info.area = area, info.n = n;
    info.center = Vec3::Zero();
    for (int k = 0; k < np; k++) info.center += pts[k].x / np;
    BondPoints bp;
    bp.index = int(bond_info.size());
    bp.law = bond->law[type] == BondBCM::TRESCA ? bcm::SolverContact::TRESCA : bcm::SolverContact::MOHR;
    const double big = bond->breakable[type] ? 1.0 : 1e30;    // unbreakable: caps out of reach
    bp.cap_n = big * bond->ct[type] * area / np * h;
    bp.cap_t = big * bond->cs[type] * area / np * h;
    bond_info.push_back(info);
    // history is kept by the cell that stores the bond (owned here)
    const int own = i1 < atom->nlocal ? i1 : i2;
    add_contacts(a, b, m, own, own == a ? tag[b] : tag[a], 0.0, &bp);
  }
}

// after the solve (physics.md §4.4): a face whose normal force reaches C_t S (tension) or whose
// tangential force reaches C_s S (shear) is lost; Mohr: a face any of whose points slipped or
// opened. All ranks learn of every break, drop the pair from their special lists and the bond
// from their atoms; the broken face is a frictional contact from the next step on
void FixBCMNSCD::break_bonds()
{
  const double h = update->dt;
  const tagint *tag = atom->tag;
  std::vector<Vec3> force(bond_info.size(), Vec3::Zero());
  std::vector<char> capped(bond_info.size(), 0);
  for (const auto &c : contacts)
    if (c.bond >= 0) force[c.bond] += c.frame.transpose() * c.r / h, capped[c.bond] |= c.capped;
  constexpr double EPS = 1.0e-6;
  std::vector<double> mine;    // per broken bond: tag a, tag b, grain, mode, F_n, F_t, x y z
  for (std::size_t k = 0; k < bond_info.size(); k++) {
    const BondInfo &bi = bond_info[k];
    if (!bond->breakable[bi.type]) continue;
    const double fn = force[k].dot(bi.n);                       // > 0 compression
    const double ft = (force[k] - fn * bi.n).norm();
    const double rt = -fn / (bond->ct[bi.type] * bi.area), rs = ft / (bond->cs[bi.type] * bi.area);
    bool lost = rt >= 1.0 - EPS || rs >= 1.0 - EPS;
    if (bond->law[bi.type] == BondBCM::MOHR) lost = capped[k];
    if (!lost) continue;
    const int mode = rt >= rs ? BondBCM::TENSION : BondBCM::SHEAR;
    const tagint grain = atom->molecule ? atom->molecule[bi.a] : 0;
    mine.insert(mine.end(), {double(tag[bi.a]), double(tag[bi.b]), double(grain), double(mode), fn, ft,
                             bi.center.x(), bi.center.y(), bi.center.z()});
  }
  int n = int(mine.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  const int total = displs.back() + counts.back();
  if (total == 0) return;
  std::vector<double> all(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);

  for (int m = 0; m < total; m += 9) {
    const tagint ta = tagint(all[m]), tb = tagint(all[m + 1]);
    const int mode = int(all[m + 3]);
    (mode == BondBCM::TENSION ? bond->lost_tension : bond->lost_shear)++;
    if (comm->me == 0) bond->log_broken(update->ntimestep, ta, tb, tagint(all[m + 2]), mode, all[m + 4], all[m + 5], &all[m + 6]);
    for (const tagint t : {ta, tb}) {
      const int i = atom->map(t);
      if (i < 0 || i >= atom->nlocal) continue;
      const tagint other = t == ta ? tb : ta;
      // the bond itself leaves the topology (a broken bond kept with type 0 would still need
      // its partner as a ghost when the fragments fly apart)
      for (int k = 0; k < atom->num_bond[i];) {
        if (atom->bond_atom[i][k] != other) {
          k++;
          continue;
        }
        const int last = --atom->num_bond[i];
        atom->bond_atom[i][k] = atom->bond_atom[i][last];
        atom->bond_type[i][k] = atom->bond_type[i][last];
      }
      // the 1-2 special partner
      tagint *sp = atom->special[i];
      int &n12 = atom->nspecial[i][0];
      for (int k = 0; k < n12; k++)
        if (sp[k] == other) {
          const int ntot = atom->nspecial[i][2];
          for (int q = k; q + 1 < ntot; q++) sp[q] = sp[q + 1];
          n12--, atom->nspecial[i][1]--, atom->nspecial[i][2]--;
          break;
        }
    }
  }
  for (int nb = 0; nb < neighbor->nbondlist; nb++) {
    const int i1 = neighbor->bondlist[nb][0], i2 = neighbor->bondlist[nb][1];
    for (int m = 0; m < total; m += 9) {
      const tagint ta = tagint(all[m]), tb = tagint(all[m + 1]);
      if ((tag[i1] == ta && tag[i2] == tb) || (tag[i1] == tb && tag[i2] == ta)) neighbor->bondlist[nb][2] = 0;
    }
  }
  atom->nbonds -= total / 9;
  if (comm->me == 0) bond->flush_log();
  next_reneighbor = update->ntimestep + 1;    // the broken faces enter the contact detection
}

// the order of points is that of their (tag, tag) pairs, not of local indices: the same
// physics whatever the atom order (sorting, restarts)
namespace {
struct ContactKey {
  tagint lo, hi;
};
}    // namespace

void FixBCMNSCD::begin_sync()
{
  for (std::size_t i = 0; i < bodies.size(); i++) {
    vstart[i] = bodies[i].v;
    wstart[i] = bodies[i].w;
    bodies[i].dp.setZero();
    bodies[i].dl.setZero();
  }
}

// Jacobi between ranks: impulses applied to ghost copies go back to the owners, owners add
// them all with the true inverse mass, ghosts get the result (algorithms.md §5.3)
void FixBCMNSCD::end_sync()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  comm_mode = IMPULSE;
  comm->reverse_comm(this);
  for (int i = 0; i < nlocal; i++) {
    if (mult[i] == 0.0) continue;    // in no contact anywhere
    bodies[i].v = vstart[i] + inv_mass0[i] * bodies[i].dp;
    bodies[i].w = wstart[i] + inv_inertia0[i] * bodies[i].dl;
  }
  comm_mode = VELOCITY;
  comm->forward_comm(this);
  // walls couple all ranks: sum their impulses
  if (!walls.empty()) {
    std::vector<double> dp(walls.size()), all(walls.size());
    for (std::size_t k = 0; k < walls.size(); k++) dp[k] = bodies[nall + k].dp.dot(Vec3::Unit(walls[k].dim));
    MPI_Allreduce(dp.data(), all.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
    for (std::size_t k = 0; k < walls.size(); k++) {
      const int iw = nall + int(k);
      if (walls[k].style != STRESS) continue;
      bodies[iw].v = vstart[iw] + inv_mass0[iw] * (all[k] * Vec3::Unit(walls[k].dim));
    }
  }
}

void FixBCMNSCD::post_force(int)
{
  const double t0 = platform::walltime();
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  const double h = update->dt;

  setup_bodies();
  detect();
  const double t1 = platform::walltime();

  // multiplicity: how many ranks' contacts touch a cell (mass splitting, algorithms.md §5.3)
  for (const auto &c : contacts) {
    if (c.a < nall) mult[c.a] = 1.0;
    mult[c.b] = 1.0;
  }
  for (int i = nlocal; i < nall; i++) bodies[i].dp.x() = mult[i];
  for (int i = 0; i < nlocal; i++) bodies[i].dp.x() = 0.0;
  comm_mode = MULTIPLICITY;
  comm->reverse_comm(this);
  for (int i = 0; i < nlocal; i++) mult[i] += bodies[i].dp.x();
  comm->forward_comm(this);
  std::vector<double> wall_users(walls.size(), 0.0), wall_mult(walls.size(), 1.0);
  for (const auto &c : contacts)
    if (c.a >= nall) wall_users[c.a - nall] = 1.0;
  if (!walls.empty())
    MPI_Allreduce(wall_users.data(), wall_mult.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
  for (int i = 0; i < nall + int(walls.size()); i++) {
    const double m = i < nall ? std::max(1.0, mult[i]) : std::max(1.0, wall_mult[i - nall]);
    bodies[i].inv_mass = m * inv_mass0[i];
    bodies[i].inv_inertia = m * inv_inertia0[i];
  }

  // Delassus blocks and the order of the sweep
  std::vector<ContactKey> keys(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); k++) {
    auto &c = contacts[k];
    const bcm::SolverBody &a = bodies[c.a], &b = bodies[c.b];
    c.W = bcm::delassus(c.frame, bcm::body_response(a.inv_mass, a.inv_inertia, c.ra),
                        bcm::body_response(b.inv_mass, b.inv_inertia, c.rb));
    // a bond point is slightly compliant (LMGC90's "regul", algorithms.md §3.3): 4 glued points
    // per face and ~28 faces per grain are hyperstatic, and unconverged sweeps of the rigid
    // problem fed energy into dense packings of grains
    if (c.law != bcm::SolverContact::COULOMB) c.W += regularize * (c.W.trace() / 3.0) * Mat3::Identity();
    c.Winv = c.W.inverse();
    const tagint ta = c.a < nall ? tag[c.a] : -tagint(c.a - nall + 1);
    keys[k] = {ta, tag[c.b]};
  }
  std::vector<int> order(contacts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return keys[x].lo < keys[y].lo || (keys[x].lo == keys[y].lo && keys[x].hi < keys[y].hi);
  });

  // warm start: apply the remembered impulses
  begin_sync();
  for (auto &c : contacts)
    if (c.r.squaredNorm() > 0.0) bcm::apply_impulse(c, c.r, bodies);
  end_sync();

  double gmin = 0.0, gmin_all;    // deepest interpenetration at the detection configuration
  for (const auto &g : point_gaps) gmin = std::min(gmin, g);
  MPI_Allreduce(&gmin, &gmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  last_min_gap = gmin_all;

  bigint npoints_local = contacts.size(), npoints_all;
  MPI_Allreduce(&npoints_local, &npoints_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  last_points = int(npoints_all);
  int npairs_all, npairs = last_contacts;
  MPI_Allreduce(&npairs, &npairs_all, 1, MPI_INT, MPI_SUM, world);
  last_contacts = npairs_all;

  // NLGS
  int sweeps = 0;
  bool converged = npoints_all == 0;
  double residual = 0.0;
  bcm::Rng rng = bcm::stream(std::uint64_t(seed) * 1000003ULL + std::uint64_t(comm->me), update->ntimestep);
  std::vector<int> forward = order, backward(order.rbegin(), order.rend());
  while (!converged && sweeps < max_sweeps) {
    const std::vector<int> *ord = &forward;
    if (order_style == ALTERNATE && (sweeps % 2)) ord = &backward;
    if (order_style == RANDOM) {
      for (int k = int(order.size()) - 1; k > 0; k--)
        std::swap(order[k], order[int(bcm::uniform01(rng) * (k + 1))]);
      ord = &order;
    }
    begin_sync();
    const bcm::QuadSums q = bcm::sweep(contacts, *ord, bodies, relax);
    end_sync();
    sweeps++;
    if (sweeps % check_every == 0 || sweeps == max_sweeps) {
      double s[6] = {q.n, q.wr2, q.du2, q.du2r2, q.wrr, q.dur}, sa[6];
      MPI_Allreduce(s, sa, 6, MPI_DOUBLE, MPI_SUM, world);
      bcm::QuadSums qa;
      qa.n = sa[0], qa.wr2 = sa[1], qa.du2 = sa[2], qa.du2r2 = sa[3], qa.wrr = sa[4], qa.dur = sa[5];
      // floors a thousandth of what the external forces give in a step: they only matter
      // when the contacts carry (almost) nothing
      const double uf = 1e-3 * du_ext;
      const bcm::QuadNorm norm = bcm::quad_norm(qa, tol, uf, uf * uf * m_min);
      residual = norm.residual(tol);
      converged = norm.converged;
    }
  }
  if (!converged) {
    nonconverged++;
    if (comm->me == 0 && warnings++ < 10)
      error->warning(FLERR, "Fix bcm/nscd: NLGS not converged at step {} after {} sweeps (residual {:.3g}, tol {})",
                     update->ntimestep, sweeps, residual, tol);
  }
  last_sweeps = sweeps;
  last_residual = residual;

  // the new velocities; L = I_m w
  const AtomVecBody *avec = cells->avec;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const auto &bonus = avec->bonus[atom->body[i]];
    const Vec3 L = bcm::world_inertia(qm[i], vec_of(bonus.inertia)) * bodies[i].w;
    for (int d = 0; d < 3; d++) atom->v[i][d] = bodies[i].v[d], atom->angmom[i][d] = L[d];
  }
  // wall forces (compressive > 0) and velocities
  std::vector<double> wf(walls.size(), 0.0), wfa(walls.size(), 0.0);
  for (const auto &c : contacts)
    if (c.a >= nall) {
      const Wall &w = walls[c.a - nall];
      // the cells push the wall outward, along side * e_d: compressive > 0
      wf[c.a - nall] += -w.side * (c.frame.transpose() * c.r).dot(Vec3::Unit(w.dim)) / h;
    }
  if (!walls.empty()) MPI_Allreduce(wf.data(), wfa.data(), int(walls.size()), MPI_DOUBLE, MPI_SUM, world);
  for (std::size_t k = 0; k < walls.size(); k++) {
    walls[k].force = wfa[k];
    walls[k].velocity = bodies[nall + k].v.dot(Vec3::Unit(walls[k].dim));
  }

  if (bond) break_bonds();

  // history: the force of every point, kept by the cell owning the contact
  for (int i = 0; i < nlocal; i++) history[i].clear();
  for (std::size_t k = 0; k < contacts.size(); k++) {
    const auto &c = contacts[k];
    if (c.r.squaredNorm() == 0.0) continue;
    const int own = owner[k];
    const Vec3 x = xm[c.b] + c.rb;
    const Vec3 bp = qm[own].conjugate() * (x - xm[own]);
    const Vec3 f = c.frame.transpose() * c.r / h;
    auto &hist = history[own];
    hist.insert(hist.end(), {double(partner[k]), bp.x(), bp.y(), bp.z(), f.x(), f.y(), f.z()});
  }
  std::size_t maxh = 0;
  for (int i = 0; i < nlocal; i++) maxh = std::max(maxh, history[i].size());
  maxexchange = int(maxh) + 1;

  const double t2 = platform::walltime();
  time_detect += t1 - t0;
  time_solve += t2 - t1;
  nsteps++;
  total_sweeps += sweeps;
  total_point_sweeps += bigint(sweeps) * npoints_all;
  total_cells += atom->natoms;
}

void FixBCMNSCD::final_integrate()
{
  const double h = update->dt;
  AtomVecBody *avec = cells->avec;
  // q^{k+1} = q_m + h theta u^{k+1}
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    for (int d = 0; d < 3; d++) atom->x[i][d] = xm[i][d] + theta * h * atom->v[i][d];
    auto &bonus = avec->bonus[atom->body[i]];
    const Quat q = bcm::rotated(qm[i], bodies[i].w, theta * h);
    bonus.quat[0] = q.w(), bonus.quat[1] = q.x(), bonus.quat[2] = q.y(), bonus.quat[3] = q.z();
  }
  for (auto &w : walls) w.position = w.pos_m + theta * h * w.velocity;
}

void FixBCMNSCD::post_run()
{
  if (comm->me != 0 || nsteps == 0) return;
  const double per_point = total_point_sweeps > 0 ? 1e9 * time_solve / double(total_point_sweeps) : 0.0;
  const double per_cell = total_cells > 0 ? 1e6 * time_detect / double(total_cells) : 0.0;
  utils::logmesg(lmp,
                 "Fix bcm/nscd {}: {} steps, {:.1f} sweeps per step, {} not converged; time per step {:.4g} s "
                 "(detection {:.3g} us per cell, solve {:.3g} ns per contact point per sweep)\n",
                 id, nsteps, double(total_sweeps) / nsteps, nonconverged, (time_detect + time_solve) / nsteps,
                 per_cell, per_point);
}

/* ---------------------------------------------------------------------- */

double FixBCMNSCD::compute_scalar()
{
  return last_sweeps;
}

double FixBCMNSCD::compute_vector(int n)
{
  switch (n) {
    case 0: return last_sweeps;
    case 1: return last_residual;
    case 2: return last_contacts;
    case 3: return last_points;
    case 4: return double(nonconverged);
    case 5: return nsteps ? time_detect / nsteps : 0.0;
    case 6: return nsteps ? time_solve / nsteps : 0.0;
    case 7: return last_min_gap;
    default: break;
  }
  const int k = (n - NVECTOR_BASE) / 3, which = (n - NVECTOR_BASE) % 3;
  if (k < 0 || k >= int(walls.size())) return 0.0;
  return which == 0 ? walls[k].position : which == 1 ? walls[k].velocity : walls[k].force;
}

/* ----------------------------------------------------------------------
   communication: velocities (forward), impulses (reverse, summed), multiplicities
------------------------------------------------------------------------- */

int FixBCMNSCD::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list_[k];
    if (comm_mode == MULTIPLICITY) {
      buf[m++] = mult[j];
      continue;
    }
    for (int d = 0; d < 3; d++) buf[m++] = bodies[j].v[d];
    for (int d = 0; d < 3; d++) buf[m++] = bodies[j].w[d];
  }
  return m;
}

void FixBCMNSCD::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (comm_mode == MULTIPLICITY) {
      mult[i] = buf[m++];
      continue;
    }
    for (int d = 0; d < 3; d++) bodies[i].v[d] = buf[m++];
    for (int d = 0; d < 3; d++) bodies[i].w[d] = buf[m++];
  }
}

int FixBCMNSCD::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (comm_mode == MULTIPLICITY) {
      buf[m++] = bodies[i].dp.x();
      continue;
    }
    for (int d = 0; d < 3; d++) buf[m++] = bodies[i].dp[d];
    for (int d = 0; d < 3; d++) buf[m++] = bodies[i].dl[d];
  }
  return m;
}

void FixBCMNSCD::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list_[k];
    if (comm_mode == MULTIPLICITY) {
      bodies[j].dp.x() += buf[m++];
      continue;
    }
    for (int d = 0; d < 3; d++) bodies[j].dp[d] += buf[m++];
    for (int d = 0; d < 3; d++) bodies[j].dl[d] += buf[m++];
  }
}

/* ----------------------------------------------------------------------
   per-atom contact history: migrates with its cell, goes to restart files
------------------------------------------------------------------------- */

void FixBCMNSCD::grow_arrays(int nmax)
{
  history.resize(nmax);
}

void FixBCMNSCD::copy_arrays(int i, int j, int)
{
  history[j] = history[i];
}

int FixBCMNSCD::pack_exchange(int i, double *buf)
{
  buf[0] = double(history[i].size());
  std::copy(history[i].begin(), history[i].end(), buf + 1);
  return int(history[i].size()) + 1;
}

int FixBCMNSCD::unpack_exchange(int nlocal, double *buf)
{
  const int n = int(buf[0]);
  history[nlocal].assign(buf + 1, buf + 1 + n);
  return n + 1;
}

int FixBCMNSCD::pack_restart(int i, double *buf)
{
  // first value: the count of values including itself (LAMMPS convention)
  buf[0] = double(history[i].size() + 1);
  std::copy(history[i].begin(), history[i].end(), buf + 1);
  return int(history[i].size()) + 1;
}

void FixBCMNSCD::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m]) - 1;
  history[nlocal].assign(&extra[nlocal][m + 1], &extra[nlocal][m + 1] + n);
}

int FixBCMNSCD::size_restart(int i)
{
  return int(history[i].size()) + 1;
}

int FixBCMNSCD::maxsize_restart()
{
  int n = 1;
  for (int i = 0; i < atom->nlocal; i++) n = std::max(n, int(history[i].size()) + 1);
  int all;
  MPI_Allreduce(&n, &all, 1, MPI_INT, MPI_MAX, world);
  return all;
}

// global state: the walls and the counters
void FixBCMNSCD::write_restart(FILE *fp)
{
  std::vector<double> buf = {double(walls.size()), double(nonconverged)};
  for (const auto &w : walls) buf.insert(buf.end(), {w.position, w.velocity, w.force});
  if (comm->me == 0) {
    const int size = int(buf.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(buf.data(), sizeof(double), buf.size(), fp);
  }
}

void FixBCMNSCD::restart(char *buf)
{
  auto *d = reinterpret_cast<double *>(buf);
  const int n = int(d[0]);
  if (n != int(walls.size()))
    error->all(FLERR, "Fix bcm/nscd: the restart file has {} walls, the fix command {}", n, walls.size());
  nonconverged = bigint(d[1]);
  for (int k = 0; k < n; k++) {
    walls[k].position = d[2 + 3 * k];
    walls[k].velocity = d[3 + 3 * k];
    walls[k].force = d[4 + 3 * k];
  }
}

double FixBCMNSCD::memory_usage()
{
  double bytes = 0.0;
  for (const auto &h : history) bytes += double(h.capacity() * sizeof(double));
  bytes += double(bodies.capacity() * sizeof(bcm::SolverBody));
  bytes += double(contacts.capacity() * sizeof(bcm::SolverContact));
  return bytes;
}
