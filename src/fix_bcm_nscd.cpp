/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// fix bcm/nscd: the keywords, the order of a step, the solve, bond failure, outputs and
// restart (doc/fix_bcm_nscd.rst; the model in doc/Howto_bcm.rst). The point set of a step is
// built in fix_bcm_nscd_points.cpp.

#include "fix_bcm_nscd.h"

#include "atom.h"
#include "atom_vec_body.h"
#include "bcm_allgather.h"
#include "bcm_grain_bonds.h"
#include "bcm_rank_cuts.h"
#include "bcm_rank_exchange.h"
#include "bcm_walls.h"
#include "body_bcm_cell.h"
#include "bond_bcm.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_bcm_contact_history.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include "core/delassus.h"
#include "core/theta_scheme.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>

using namespace LAMMPS_NS;
using namespace FixConst;
using bcm::Mat3;
using bcm::Quat;
using bcm::Vec3;

namespace {
constexpr int NVECTOR_BASE = 8;            // outputs before the walls'
constexpr int NENERGY = 9;                 // outputs after the walls': the energy account

Quat quat_of(const double *q) { return Quat(q[0], q[1], q[2], q[3]); }
Vec3 vec_of(const double *v) { return Vec3(v[0], v[1], v[2]); }
}    // namespace

/* ---------------------------------------------------------------------- */

FixBCMNSCD::FixBCMNSCD(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), walls(new BCMWalls(lmp, "bcm/nscd")), history(nullptr), cells(nullptr), bond(nullptr),
    list(nullptr), cutoff(0.0), last_sweeps(0), last_contacts(0), last_points(0), last_residual(0.0),
    last_min_gap(0.0), last_energy_tol(0.0), nonconverged(0), own_nonconverged(0), stalled(0), nsteps(0), total_sweeps(0),
    total_point_sweeps(0), total_swept_sweeps(0), last_swept(0), total_cells(0), time_detect(0.0), time_solve(0.0),
    time_sweeps(0.0), warnings(0)
{
  Settings &s = settings;
  const int nt = atom->ntypes;
  std::vector<std::tuple<int, int, int, int, double>> mu_pairs;

  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto value = [&](int k = 1) -> const char * {
      if (iarg + k >= narg) utils::missing_cmd_args(FLERR, "fix bcm/nscd " + key, error);
      return arg[iarg + k];
    };
    if (key == "theta") {
      s.theta = utils::numeric(FLERR, value(), false, lmp);
      if (!(s.theta >= 0.5 && s.theta <= 1.0)) error->all(FLERR, "Fix bcm/nscd theta must be in [0.5, 1], got {}", s.theta);
    } else if (key == "alert") {
      s.alert = utils::numeric(FLERR, value(), false, lmp);
      if (!(s.alert > 0.0)) error->all(FLERR, "Fix bcm/nscd alert distance must be positive, got {}", s.alert);
    } else if (key == "regularize") {
      s.regularize = utils::numeric(FLERR, value(), false, lmp);
      if (!(s.regularize >= 0.0)) error->all(FLERR, "Fix bcm/nscd regularize must be >= 0, got {}", s.regularize);
    } else if (key == "mu") {
      s.mu = utils::numeric(FLERR, value(), false, lmp);
      if (!(s.mu >= 0.0)) error->all(FLERR, "Fix bcm/nscd mu must be >= 0, got {}", s.mu);
    } else if (key == "mu/pair") {
      int ilo, ihi, jlo, jhi;
      utils::bounds(FLERR, value(1), 1, nt, ilo, ihi, error);
      utils::bounds(FLERR, value(2), 1, nt, jlo, jhi, error);
      const double m = utils::numeric(FLERR, value(3), false, lmp);
      if (!(m >= 0.0)) error->all(FLERR, "Fix bcm/nscd mu/pair must be >= 0, got {}", m);
      mu_pairs.emplace_back(ilo, ihi, jlo, jhi, m);
      iarg += 2;
    } else if (key == "wall") {
      iarg = walls->parse(iarg, narg, arg);
      continue;
    } else if (!solver_keyword(key, [&] { return value(); })) {
      error->all(FLERR, "Unknown fix bcm/nscd keyword {}", key);
    }
    iarg += 2;
  }
  mu_type.assign(nt + 1, std::vector<double>(nt + 1, s.mu));
  for (const auto &[ilo, ihi, jlo, jhi, m] : mu_pairs)
    for (int i = ilo; i <= ihi; i++)
      for (int j = jlo; j <= jhi; j++) mu_type[i][j] = mu_type[j][i] = m;

  exchange = std::make_unique<BCMRankExchange>(lmp, this, *walls);
  grain_bonds = std::make_unique<BCMGrainBonds>(lmp, this);
  cuts = std::make_unique<BCMRankCuts>(lmp);
  time_integrate = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NVECTOR_BASE + BCMWalls::NOUTPUT * int(walls->size()) + NENERGY;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  comm_forward = BCMRankExchange::COMM_SIZE;
  comm_reverse = BCMRankExchange::COMM_SIZE;
  restart_global = 1;
}

// a keyword of the NLGS (tol, sweeps, check, relax, stall, groups, order, tile, ranks, inverse, seed),
// from the fix command or from fix_modify; false if `key` is none of them
bool FixBCMNSCD::solver_keyword(const std::string &key, const std::function<const char *()> &value)
{
  bcm::NlgsOptions &o = settings.nlgs;
  if (key == "tol") {
    o.tol = utils::numeric(FLERR, value(), false, lmp);
    if (!(o.tol > 0.0)) error->all(FLERR, "Fix bcm/nscd tol must be positive, got {}", o.tol);
  } else if (key == "sweeps") {
    o.max_sweeps = utils::inumeric(FLERR, value(), false, lmp);
    if (o.max_sweeps < 1) error->all(FLERR, "Fix bcm/nscd sweeps must be at least 1, got {}", o.max_sweeps);
  } else if (key == "check") {
    o.check_every = utils::inumeric(FLERR, value(), false, lmp);
    if (o.check_every < 1) error->all(FLERR, "Fix bcm/nscd check must be at least 1, got {}", o.check_every);
  } else if (key == "relax") {
    o.relax = utils::numeric(FLERR, value(), false, lmp);
    if (!(o.relax > 0.0 && o.relax <= 1.0)) error->all(FLERR, "Fix bcm/nscd relax must be in (0, 1], got {}", o.relax);
  } else if (key == "stall") {
    o.stall_sweeps = utils::inumeric(FLERR, value(), false, lmp);
    if (o.stall_sweeps < 0)
      error->all(FLERR, "Fix bcm/nscd stall must be 0 (off) or a number of sweeps, got {}", o.stall_sweeps);
  } else if (key == "groups") {
    o.group_inner = utils::inumeric(FLERR, value(), false, lmp);
    if (o.group_inner < 0)
      error->all(FLERR, "Fix bcm/nscd groups must be 0 (off) or a number of iterations, got {}", o.group_inner);
  } else if (key == "order") {
    const std::string v = value();
    if (v == "forward") o.order = bcm::SweepOrder::forward;
    else if (v == "alternate") o.order = bcm::SweepOrder::alternate;
    else if (v == "random") o.order = bcm::SweepOrder::random;
    else if (v == "random/cell") o.order = bcm::SweepOrder::random_cells;
    else if (v == "random/tile") o.order = bcm::SweepOrder::random_tiles;
    else
      error->all(FLERR, "Fix bcm/nscd order must be forward, alternate, random, random/cell or random/tile, got {}", v);
  } else if (key == "tile") {
    settings.tile = utils::numeric(FLERR, value(), false, lmp);
    if (!(settings.tile > 0.0)) error->all(FLERR, "Fix bcm/nscd tile must be a positive distance, got {}", settings.tile);
  } else if (key == "ranks") {
    const std::string v = value();
    if (v == "gauss-seidel") settings.gauss_seidel = true;
    else if (v == "jacobi") settings.gauss_seidel = false;
    else error->all(FLERR, "Fix bcm/nscd ranks must be gauss-seidel or jacobi, got {}", v);
  } else if (key == "inverse") {
    const std::string v = value();
    if (v == "auto") settings.inverse = bcm::BodyBlocks::Storage::by_size;
    else if (v == "float") settings.inverse = bcm::BodyBlocks::Storage::in_float;
    else if (v == "double") settings.inverse = bcm::BodyBlocks::Storage::in_double;
    else error->all(FLERR, "Fix bcm/nscd inverse must be auto, float or double, got {}", v);
  } else if (key == "seed") {
    settings.seed = utils::inumeric(FLERR, value(), false, lmp);
    if (settings.seed <= 0) error->all(FLERR, "Fix bcm/nscd seed must be positive, got {}", settings.seed);
  } else {
    return false;
  }
  return true;
}

// fix_modify ID keyword value ...: the solver's keywords, changed between runs without losing
// the walls' state or the contact history
int FixBCMNSCD::modify_param(int narg, char **arg)
{
  const std::string key = arg[0];
  auto value = [&]() -> const char * {
    if (narg < 2) utils::missing_cmd_args(FLERR, "fix_modify " + std::string(id) + " " + key, error);
    return arg[1];
  };
  return solver_keyword(key, value) ? 2 : 0;
}

FixBCMNSCD::~FixBCMNSCD()
{
  if (modify->get_fix_by_id(std::string(id) + "_HISTORY")) modify->delete_fix(std::string(id) + "_HISTORY");
}

// the contact history is an internal fix: it gets the per-atom callbacks and restart data
void FixBCMNSCD::post_constructor()
{
  history = dynamic_cast<FixBCMContactHistory *>(
      modify->add_fix(std::string(id) + "_HISTORY " + group->names[igroup] + " BCM_CONTACT_HISTORY"));
}

int FixBCMNSCD::setmask()
{
  return PRE_EXCHANGE | POST_FORCE | FINAL_INTEGRATE | POST_RUN;
}

/* ---------------------------------------------------------------------- */

void FixBCMNSCD::init()
{
  cells = BodyBCMCell::of(atom);
  if (!cells) error->all(FLERR, "Fix bcm/nscd requires atom_style hybrid body bcm/cell ... bond");
  if (domain->dimension != 3) error->all(FLERR, "Fix bcm/nscd requires a 3d simulation");
  if (!comm->ghost_velocity) error->all(FLERR, "Fix bcm/nscd requires ghost velocities: use comm_modify vel yes");
  if (utils::strmatch(update->integrate_style, "^respa")) error->all(FLERR, "Fix bcm/nscd does not support run_style respa");
  if (!(update->dt > 0.0) || !std::isfinite(update->dt))
    error->all(FLERR, "Fix bcm/nscd needs a positive time step, got timestep {}", update->dt);

  bond = dynamic_cast<BondBCM *>(force->bond_match("bcm"));
  if (force->bond && !bond) error->all(FLERR, "Fix bcm/nscd works with bond_style bcm only");

  // time integration is ours alone; forces must be in f before our post_force
  bool after = false;
  for (const auto &fix : modify->get_fix_list()) {
    if (fix == this) {
      after = true;
      continue;
    }
    // before ours, fix balance rebalances from LAMMPS's regular grid at the start of the run and
    // rounds the positions, before the restart file's cuts are put back
    if (!after && cuts->restorable() && utils::strmatch(fix->style, "^balance"))
      error->warning(FLERR, "Fix {} (balance) is defined before fix bcm/nscd: the run does not go on from the restart "
                     "file bit for bit; define it after", fix->id);
    if (fix->time_integrate && (fix->groupbit & groupbit))
      error->all(FLERR, "Fix bcm/nscd and fix {} ({}) both integrate the same atoms", fix->id, fix->style);
    if (after && (fix->setmask() & POST_FORCE))
      error->all(FLERR, "Fix {} ({}) adds forces after fix bcm/nscd has solved the step: define it before",
                 fix->id, fix->style);
  }

  // largest cell and total mass: the neighbour cutoff, the default alert distance and wall mass
  double rmax = 0.0;
  std::vector<double> masses;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->body[i] >= 0) {
      rmax = std::max(rmax, atom->radius[i]);
      masses.push_back(atom->rmass[i]);
    }
  double rmax_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double mass_all = bcm_sum_all(masses, world);
  if (rmax_all <= 0.0) error->all(FLERR, "Fix bcm/nscd group has no cells");
  if (settings.alert < 0.0) settings.alert = 0.02 * rmax_all;
  walls->init(mass_all);
  cutoff = 2.0 * rmax_all + settings.alert;
  auto *req = neighbor->add_request(this, NeighConst::REQ_NEWTON_OFF);
  req->set_cutoff(cutoff);
  // ghosts must reach every neighbour's cell, and every cell of a grain one of them belongs to
  // (each rank holds whole blocks)
  const double need = cutoff + neighbor->skin + (bond ? grain_bonds->largest_grain() : 0.0);
  if (comm->cutghostuser < need) comm->cutghostuser = need;
  comm_forward = std::max(BCMRankExchange::COMM_SIZE, bond ? grain_bonds->comm_size() : 0);
}

void FixBCMNSCD::init_list(int, NeighList *ptr)
{
  list = ptr;
}

// the ranks' cuts of a restart file, put back before LAMMPS exchanges the atoms
void FixBCMNSCD::setup_pre_exchange()
{
  cuts->apply(id);
}

void FixBCMNSCD::setup(int)
{
  body_frame.clear();    // the cells' shapes are read again at the start of every run
  placed_from.clear();
  bond_corners.clear();
  candidates_stale = true;    // the neighbor list has just been built
  walls->setup(groupbit);
  if (bond) {
    cells->check_face_neighbors();
    bond->check_faces(settings.alert);
  }
}

/* ----------------------------------------------------------------------
   the step: predicted configuration and free velocities, detection, NLGS, bond failure
------------------------------------------------------------------------- */

void FixBCMNSCD::post_force(int)
{
  const double t0 = platform::walltime();
  setup_bodies();
  energy_begin();
  detect();
  const double t1 = platform::walltime();

  const bcm::NlgsResult res = solve();
  if (!res.converged) {
    nonconverged++;
    own_nonconverged++;
    if (comm->me == 0 && warnings++ < 10)
      error->warning(FLERR, "Fix bcm/nscd: NLGS not converged at step {} after {} sweeps (residual {:.3g}, tol {})",
                     update->ntimestep, res.sweeps, res.residual, settings.nlgs.tol);
  }
  if (res.relaxed_at > 0) stalled++;
  last_sweeps = res.sweeps;
  last_residual = res.residual;
  last_energy_tol = settings.nlgs.tol * res.energy_scale;

  store_velocities();
  walls->collect_forces(contacts, atom->nlocal + atom->nghost, bodies, update->dt);
  energy_end();
  // bonds are decided on converged steps only: an unconverged iterate's forces are not the
  // solution, and its failures would be arbitrary
  if (bond && res.converged) break_bonds();
  store_history();
  if (touching_wanted) collect_touching_grains();

  const double t2 = platform::walltime();
  time_detect += t1 - t0;
  time_solve += t2 - t1;
  nsteps++;
  gauss_seidel_steps += comm->nprocs > 1 && exchange->gauss_seidel();
  total_sweeps += res.sweeps;
  total_point_sweeps += bigint(res.sweeps) * last_points;
  total_swept_sweeps += bigint(res.sweeps) * last_swept;
  total_cells += atom->natoms;
}

void FixBCMNSCD::setup_bodies()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int nbodies = nall + int(walls->size());
  const double h = update->dt, theta = settings.theta;
  const AtomVecBody *avec = cells->avec;
  bodies.assign(nbodies, bcm::SolverBody());
  inv_mass0.assign(nbodies, Mat3::Zero());
  inv_inertia0.assign(nbodies, Mat3::Zero());
  xm.assign(nall, Vec3::Zero());
  qm.assign(nall, Quat::Identity());
  shapes.resize(nall);
  placed_from.resize(nall);
  shaped.assign(nall, 0);
  exchange->attach(&bodies, &inv_mass0, &inv_inertia0);

  for (int i = 0; i < nall; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const auto &bonus = avec->bonus[atom->body[i]];
    const Vec3 moments = vec_of(bonus.inertia);
    const Vec3 v = vec_of(atom->v[i]), L = vec_of(atom->angmom[i]);
    const Quat q = quat_of(bonus.quat);
    const Vec3 w = bcm::world_inverse_inertia(q, moments) * L;
    const bcm::Pose pm = bcm::theta_predict({vec_of(atom->x[i]), q}, v, w, theta, h);
    xm[i] = pm.x;
    qm[i] = pm.q;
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
  // ... or, with no external force at all, a velocity of 1e-9 cell radii per step; the floors
  // are a thousandth of that: they only matter when the contacts carry (almost) nothing
  const double du_ext = std::max(scale_all[0], 1.0e-9 * cutoff / h), m_min = -scale_all[1];
  settings.nlgs.wr_floor = 1e-3 * du_ext;
  settings.nlgs.wrr_floor = settings.nlgs.wr_floor * settings.nlgs.wr_floor * m_min;

  exchange->share_velocities();
  walls->predict(h, theta, nall, bodies, inv_mass0);
}

bcm::NlgsResult FixBCMNSCD::solve()
{
  const int nall = atom->nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  exchange->prefer_gauss_seidel(settings.gauss_seidel);
  exchange->split_masses(contacts);
  // Jacobi between ranks: a block's copy on each of k ranks has 1/k of its stiffness as of its mass
  if (!exchange->gauss_seidel())
    for (auto &c : contacts)
      if (c.law == bcm::SolverContact::ELASTIC) c.compliance *= exchange->multiplicity(c.b);

  blocks.build(contacts, bodies, settings.inverse);
  exchange->set_blocks(blocks);
  bcm::prepare_points(contacts, bodies, &blocks, settings.regularize);

  // the order of points is that of their (tag, tag) pairs, not of local indices: the same
  // physics whatever the atom order (sorting, restarts)
  std::vector<std::pair<tagint, tagint>> keys(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); k++) {
    const auto &c = contacts[k];
    keys[k] = {c.a < nall ? tag[c.a] : -tagint(c.a - nall + 1), tag[c.b]};
  }
  std::vector<int> order;
  order.reserve(contacts.size());
  for (int k = 0; k < int(contacts.size()); k++)
    if (copy_share(contacts[k]) > 0.0) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return keys[x] < keys[y]; });

  bcm::apply_warm_start(contacts, bodies, *exchange, &blocks);

  double gmin = 0.0;    // deepest interpenetration at the detection configuration
  for (const auto &p : point_info) gmin = std::min(gmin, p.gap);
  MPI_Allreduce(&gmin, &last_min_gap, 1, MPI_DOUBLE, MPI_MIN, world);
  // all points, the swept ones, and those on cells that several ranks touch
  bigint npoints[3] = {bigint(contacts.size()), 0, 0}, npoints_all[3];
  for (const auto &c : contacts) npoints[1] += !blocks.solves(c), npoints[2] += exchange->shared(c);
  MPI_Allreduce(npoints, npoints_all, 3, MPI_LMP_BIGINT, MPI_SUM, world);
  last_points = int(npoints_all[0]);
  last_swept = npoints_all[1];
  total_shared_points += npoints_all[2];
  total_all_points += npoints_all[0];

  bcm::NlgsOptions opt = settings.nlgs;
  opt.seed = std::uint64_t(settings.seed) * 1000003ULL + std::uint64_t(comm->me);
  opt.phase_seed = std::uint64_t(settings.seed);
  opt.stream_index = update->ntimestep;
  std::vector<int> tiles;
  if (opt.order == bcm::SweepOrder::random_tiles) tiles = point_tiles();
  const double t0 = platform::walltime();
  const bcm::NlgsResult res =
      bcm::nlgs_solve(contacts, order, bodies, opt, *exchange, npoints_all[0], &blocks, &tiles);
  time_sweeps += platform::walltime() - t0;
  return res;
}

// order random/tile: each point's tile, a cube of the box's grid of edge settings.tile; a point
// lies at its cell b's predicted centre plus its lever arm (b is never a wall)
std::vector<int> FixBCMNSCD::point_tiles() const
{
  // at most 1000 cubes along an axis, so that a tile's index fits an int
  double edge = settings.tile > 0.0 ? settings.tile : 4.0 * cutoff;
  for (int d = 0; d < 3; d++) edge = std::max(edge, domain->prd[d] / 1000.0);
  int n[3];
  for (int d = 0; d < 3; d++) n[d] = std::max(1, int(std::ceil(domain->prd[d] / edge)));
  std::vector<int> tile(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); k++) {
    const auto &c = contacts[k];
    int t = 0;
    for (int d = 0; d < 3; d++) {
      const double p = xm[c.b][d] + c.rb[d] - domain->boxlo[d];
      t = t * n[d] + std::max(0, std::min(n[d] - 1, int(std::floor(p / edge))));
    }
    tile[k] = t;
  }
  return tile;
}

// the new velocities; L = I_m w
void FixBCMNSCD::store_velocities()
{
  const AtomVecBody *avec = cells->avec;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const auto &bonus = avec->bonus[atom->body[i]];
    const Vec3 L = bcm::world_inertia(qm[i], vec_of(bonus.inertia)) * bodies[i].w;
    for (int d = 0; d < 3; d++) atom->v[i][d] = bodies[i].v[d], atom->angmom[i][d] = L[d];
  }
}

// after the solve: the bond style decides from each face's force; the broken faces enter the
// contact detection at the next step
void FixBCMNSCD::break_bonds()
{
  const double h = update->dt;
  const tagint *tag = atom->tag;
  std::vector<Vec3> force(bond_info.size(), Vec3::Zero());
  std::vector<double> stored(bond_info.size(), 0.0);
  std::vector<char> capped(bond_info.size(), 0);
  for (const auto &c : contacts) {
    if (c.bond < 0) continue;
    // Jacobi between ranks: an elastic point's copy on k ranks carries 1/k of the force
    const double k = c.law == bcm::SolverContact::ELASTIC && !exchange->gauss_seidel() ? exchange->multiplicity(c.b) : 1.0;
    force[c.bond] += k * c.frame.transpose() * c.r / h;
    capped[c.bond] |= c.capped;
    stored[c.bond] += k * bcm::stored_energy(c);
  }
  std::vector<BondBCM::Broken> mine;
  double released = 0.0, released_all;
  for (std::size_t k = 0; k < bond_info.size(); k++) {
    const BondInfo &bi = bond_info[k];
    if (!bi.decided) continue;
    const double fn = force[k].dot(bi.n);    // > 0 compression
    const double ft = (force[k] - fn * bi.n).norm();
    const int mode = bond->failure(bi.type, bi.area, fn, ft, capped[k]);
    if (mode == BondBCM::INTACT) continue;
    const tagint grain = atom->molecule ? atom->molecule[bi.a] : 0;
    mine.push_back({tag[bi.a], tag[bi.b], grain, bi.type, mode, fn, ft, bi.area,
                    {bi.center.x(), bi.center.y(), bi.center.z()}});
    released += stored[k];
  }
  if (bond->process_broken(mine) > 0) {
    // a broken bond's cells are a pair of the neighbor list already, unless special_bonds keeps
    // bonded pairs out of it (lj and coul 0)
    if (neighbor->special_flag[1] == 0) next_reneighbor = update->ntimestep + 1;
    MPI_Allreduce(&released, &released_all, 1, MPI_DOUBLE, MPI_SUM, world);
    // what the broken bonds stored leaves the account as released, not as dissipated
    energy.released += released_all;
    energy.elastic -= released_all;
  }
}

// Jacobi between ranks, each copy of an elastic point carries its share of the force (1/k of
// the stiffness); Gauss-Seidel, every copy in a block has the whole force (the k copies' sum
// counts it k times), and of a point outside a block only the copy of the rank that decides
// the bond is swept (two would apply it twice)
double FixBCMNSCD::copy_share(const bcm::SolverContact &c) const
{
  if (c.law != bcm::SolverContact::ELASTIC || !exchange->gauss_seidel()) return 1.0;
  if (blocks.solves(c)) return 1.0 / exchange->multiplicity(c.b);
  return bond_info[c.bond].decided ? 1.0 : 0.0;
}

// the force of every point, kept by the cell owning the contact
void FixBCMNSCD::store_history()
{
  const double h = update->dt;
  history->clear();
  for (std::size_t k = 0; k < contacts.size(); k++) {
    const auto &c = contacts[k];
    // an elastic bond point needs no history: its spring's state is the faces' opening
    if (c.r.squaredNorm() == 0.0 || c.law == bcm::SolverContact::ELASTIC) continue;
    const int own = point_info[k].owner;
    history->add(own, point_info[k].partner, body_point(own, c), c.frame.transpose() * c.r / h);
  }
}

// contact points (not bond points) between cells of two grains that carry a compressive
// impulse; cells of one grain pressed together do not count
void FixBCMNSCD::collect_touching_grains()
{
  touching.clear();
  const tagint *molecule = atom->molecule;
  if (!molecule) return;
  for (std::size_t k = 0; k < contacts.size(); k++) {
    const auto &c = contacts[k];
    if (c.law != bcm::SolverContact::COULOMB || c.r[2] <= 0.0 || point_info[k].partner <= 0) continue;
    const int other = atom->map(point_info[k].partner);
    if (other < 0) continue;
    tagint g1 = molecule[point_info[k].owner], g2 = molecule[other];
    if (g1 == g2) continue;
    if (g1 > g2) std::swap(g1, g2);
    touching.emplace_back(g1, g2);
  }
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
}

void FixBCMNSCD::final_integrate()
{
  const double h = update->dt, theta = settings.theta;
  AtomVecBody *avec = cells->avec;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    auto &bonus = avec->bonus[atom->body[i]];
    const bcm::Pose p = bcm::theta_correct({xm[i], qm[i]}, vec_of(atom->v[i]), bodies[i].w, theta, h);
    for (int d = 0; d < 3; d++) atom->x[i][d] = p.x[d];
    bonus.quat[0] = p.q.w(), bonus.quat[1] = p.q.x(), bonus.quat[2] = p.q.y(), bonus.quat[3] = p.q.z();
  }
  walls->correct(h, theta);
  // a cell behind a wall is a step the detection missed: stop rather than go on with it
  walls->check_sides(groupbit, update->ntimestep);
}

void FixBCMNSCD::post_run()
{
  if (nsteps == 0) return;
  // what this fix and its contact history hold, over all ranks, per cell
  double mine[4] = {memory_usage() + history->memory_usage(), double(atom->nlocal), double(total_edges_bounded),
                    double(total_faces_bounded)};
  double all[4];
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  // the cost of a sweep: the time inside the Gauss-Seidel loop; the rest of the solve (blocks,
  // Delassus blocks, warm start, bonds, history) is a cost per step
  const double per_point = total_point_sweeps > 0 ? 1e9 * time_sweeps / double(total_point_sweeps) : 0.0;
  const double per_swept = total_swept_sweeps > 0 ? 1e9 * time_sweeps / double(total_swept_sweeps) : 0.0;
  const double per_cell = total_cells > 0 ? 1e6 * time_detect / double(total_cells) : 0.0;
  utils::logmesg(lmp,
                 "Fix bcm/nscd {}: {} steps, {:.1f} sweeps per step, {} not converged, {} relaxed after a stall; "
                 "{}time per step {:.4g} s "
                 "(detection {:.3g} us per cell, {:.0f} edge and {:.0f} face searches a step left out by separation bounds, solve set-up {:.3g} s per step, sweeps {:.3g} ns per contact point per sweep, "
                 "{:.3g} per swept point); memory {:.0f} bytes per cell\n",
                 id, nsteps, double(total_sweeps) / nsteps, own_nonconverged, stalled,
                 comm->nprocs > 1 ? fmt::format("{} Gauss-Seidel between ranks, {:.1f}% of the points on cells several ranks touch; ",
                                                gauss_seidel_steps, total_all_points > 0 ? 100.0 * double(total_shared_points) / double(total_all_points) : 0.0)
                                  : "",
                 (time_detect + time_solve) / nsteps,
                 per_cell, all[2] / nsteps, all[3] / nsteps, (time_solve - time_sweeps) / nsteps, per_point, per_swept, all[1] > 0.0 ? all[0] / all[1] : 0.0);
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
  const int nw = BCMWalls::NOUTPUT * int(walls->size());
  if (n < NVECTOR_BASE + nw) return walls->output(n - NVECTOR_BASE);
  switch (n - NVECTOR_BASE - nw) {
    case 0: return energy.kinetic;
    case 1: return energy.external;
    case 2: return energy.walls;
    case 3: return energy.dissipated;
    case 4: return energy.residual;
    case 5: return energy.elastic;
    case 6: return energy.released;
    case 7: return last_energy_tol;
    case 8: return energy.remainder;
    default: return 0.0;
  }
}

int FixBCMNSCD::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  if (grain_bonds->sharing()) return grain_bonds->pack_forward(n, list_, buf);
  return exchange->pack_forward(n, list_, buf);
}

void FixBCMNSCD::unpack_forward_comm(int n, int first, double *buf)
{
  if (grain_bonds->sharing()) return grain_bonds->unpack_forward(n, first, buf);
  exchange->unpack_forward(n, first, buf);
}

int FixBCMNSCD::pack_reverse_comm(int n, int first, double *buf)
{
  return exchange->pack_reverse(n, first, buf);
}

void FixBCMNSCD::unpack_reverse_comm(int n, int *list_, double *buf)
{
  exchange->unpack_reverse(n, list_, buf);
}

// global state: the non-converged count, the energy account, the walls and the ranks' cuts. The
// leading -2 names this layout; files without it (the first number a count >= 0) hold no cuts
void FixBCMNSCD::write_restart(FILE *fp)
{
  // a bond's corners pair each corner of a's face with b's nearest vertex in the pose they are
  // first needed in; a run that goes on from this file finds them at its first step, so this
  // one finds them again then too (near-coincident vertices can tip the pairing)
  bond_corners.clear();
  std::vector<double> buf = {-2.0, double(nonconverged), energy.external, energy.walls, energy.dissipated,
                             energy.elastic, energy.released};
  walls->pack_restart(buf);
  cuts->pack(buf);
  if (comm->me == 0) {
    const int size = int(buf.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(buf.data(), sizeof(double), buf.size(), fp);
  }
}

void FixBCMNSCD::restart(char *buf)
{
  auto *d = reinterpret_cast<double *>(buf);
  const bool with_cuts = d[0] < 0.0;
  if (with_cuts) d++;
  nonconverged = bigint(d[0]);
  energy.external = d[1], energy.walls = d[2], energy.dissipated = d[3];
  energy.elastic = d[4], energy.released = d[5];
  const int n = walls->unpack_restart(d + 6);
  if (with_cuts) cuts->unpack(d + 6 + n);
}

double FixBCMNSCD::memory_usage()
{
  double bytes = double(bodies.capacity() * sizeof(bcm::SolverBody));
  bytes += double((inv_mass0.capacity() + inv_inertia0.capacity()) * sizeof(bcm::Mat3));
  bytes += double((xm.capacity() + v_start.capacity() + w_start.capacity()) * sizeof(bcm::Vec3));
  bytes += double(qm.capacity() * sizeof(bcm::Quat) + shaped.capacity() + placed_from.capacity() * sizeof(PlacedFrom));
  bytes += double((shapes.capacity() - shapes.size()) * sizeof(bcm::ConvexBody));
  for (const auto &b : shapes) bytes += bcm::memory_bytes(b);
  for (const auto &kv : body_frame) bytes += bcm::memory_bytes(kv.second);
  bytes += double(bond_corners.size() * (sizeof(bcm::BondCorners) + 2 * sizeof(tagint) + 2 * sizeof(void *)));
  bytes += double(candidates.capacity() * sizeof(CandidatePair) + pair_motion.capacity() * sizeof(PairMotion));
  bytes += double(contacts.capacity() * sizeof(bcm::SolverContact));
  bytes += double(point_info.capacity() * sizeof(PointInfo) + bond_info.capacity() * sizeof(BondInfo));
  return bytes + blocks.memory_bytes();
}
