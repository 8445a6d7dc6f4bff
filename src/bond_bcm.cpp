/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "bond_bcm.h"

#include "bcm_allgather.h"

#include "atom.h"
#include "body_bcm_cell.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include "core/convex_body.h"

#include <algorithm>
#include <cmath>

#include <cstring>

using namespace LAMMPS_NS;

namespace {
// every rank's values, concatenated in rank order, on every rank
template <typename T> std::vector<T> gather_all(const std::vector<T> &mine, MPI_Datatype type, MPI_Comm comm)
{
  int nprocs, n = int(mine.size());
  MPI_Comm_size(comm, &nprocs);
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<T> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, type, all.data(), counts.data(), displs.data(), type, comm);
  return all;
}
}    // namespace

BondBCM::BondBCM(LAMMPS *lmp) :
    Bond(lmp), ct(nullptr), cs(nullptr), kn(nullptr), kt(nullptr), law(nullptr), breakable(nullptr), nb0(-1), lost_tension(0),
    lost_shear(0), length(0.0), fp(nullptr)
{
  born_matrix_enable = 0;
  writedata = 1;
}

BondBCM::~BondBCM()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(ct);
    memory->destroy(cs);
    memory->destroy(kn);
    memory->destroy(kt);
    memory->destroy(law);
    memory->destroy(breakable);
  }
  if (fp) fclose(fp);
}

void BondBCM::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes + 1;
  memory->create(ct, n, "bond:ct");
  memory->create(cs, n, "bond:cs");
  memory->create(kn, n, "bond:kn");
  memory->create(kt, n, "bond:kt");

  memory->create(law, n, "bond:law");
  memory->create(breakable, n, "bond:breakable");
  memory->create(setflag, n, "bond:setflag");
  for (int i = 1; i < n; i++) setflag[i] = 0;
}

// bond_style bcm [log file]
void BondBCM::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "log") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "bond_style bcm log", error);
      logfile = arg[iarg + 1];
      iarg += 2;
    } else error->all(FLERR, "Unknown bond_style bcm keyword {}", arg[iarg]);
  }
  if (!logfile.empty() && comm->me == 0) {
    if (fp) fclose(fp);
    fp = fopen(logfile.c_str(), "w");
    if (!fp) error->one(FLERR, "Cannot open bond_style bcm log file {}: {}", logfile, utils::getsyserror());
    fputs("# broken bonds: step atom-ID atom-ID grain mode(1=tension,2=shear) F_n F_t S F/(C*S) x y z\n", fp);
  }
}

// bond_coeff T C_t C_s [law elastic|tresca|mohr] [stiffness k_n k_t] [unbreakable]
void BondBCM::coeff(int narg, char **arg)
{
  if (narg < 3) error->all(FLERR, "Incorrect args for bond_style bcm coefficients: expected T C_t C_s [keywords]");
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const double ct_one = utils::numeric(FLERR, arg[1], false, lmp);
  const double cs_one = utils::numeric(FLERR, arg[2], false, lmp);
  if (!(ct_one > 0.0) || !(cs_one > 0.0) || !std::isfinite(ct_one) || !std::isfinite(cs_one))
    error->all(FLERR, "Bond_style bcm strengths must be positive, got C_t = {}, C_s = {}", ct_one, cs_one);
  int law_one = ELASTIC, breakable_one = 1;
  double kn_one = 0.0, kt_one = 0.0;
  for (int iarg = 3; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "law") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "bond_coeff law", error);
      const std::string l = arg[++iarg];
      if (l == "elastic") law_one = ELASTIC;
      else if (l == "tresca") law_one = TRESCA;
      else if (l == "mohr") law_one = MOHR;
      else error->all(FLERR, "Bond_style bcm law must be elastic, tresca or mohr, got {}", l);
    } else if (strcmp(arg[iarg], "stiffness") == 0) {
      if (iarg + 2 >= narg) utils::missing_cmd_args(FLERR, "bond_coeff stiffness", error);
      kn_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      kt_one = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      iarg += 2;
      if (!(kn_one > 0.0) || !(kt_one > 0.0) || !std::isfinite(kn_one) || !std::isfinite(kt_one))
        error->all(FLERR, "Bond_style bcm stiffness must be positive, got k_n = {}, k_t = {}", kn_one, kt_one);
    } else if (strcmp(arg[iarg], "unbreakable") == 0) {
      breakable_one = 0;
    } else error->all(FLERR, "Unknown bond_style bcm coefficient keyword {}", arg[iarg]);
  }
  for (int i = ilo; i <= ihi; i++) {
    ct[i] = ct_one;
    cs[i] = cs_one;
    kn[i] = kn_one;
    kt[i] = kt_one;
    law[i] = law_one;
    breakable[i] = breakable_one;
    setflag[i] = 1;
  }
}

void BondBCM::init_style()
{
  if (!BodyBCMCell::of(atom))
    error->all(FLERR, "Bond_style bcm requires atom_style hybrid body bcm/cell ... bond: a bond is a face of two cells");
  if (!force->newton_bond)
    error->all(FLERR, "Bond_style bcm requires newton_bond on: each bond is decided by one rank");
  if (nb0 < 0) nb0 = atom->nbonds;    // the bonds of the sample when it is first run
  // a bond's partner must be a ghost wherever the bond is: the bonded cells' centroids are
  // at most two cell radii apart (no pair style sets the ghost cutoff otherwise)
  double rmax = 0.0, rmax_all;
  for (int i = 0; i < atom->nlocal; i++) rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double need = 2.0 * rmax_all + neighbor->skin;
  if (comm->cutghostuser < need) comm->cutghostuser = need;
  // the mean cell diameter sets the default stiffness (the cell's bounding radius as its size)
  std::vector<double> diameters;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->body[i] >= 0) diameters.push_back(2.0 * atom->radius[i]);
  std::size_t n_all = 0;
  const double sum = bcm_sum_all(diameters, world, &n_all);
  if (n_all > 0) length = sum / double(n_all);
}

double BondBCM::normal_stiffness(int type) const
{
  return kn[type] > 0.0 ? kn[type] : DEFAULT_STIFFNESS * ct[type] / length;
}

double BondBCM::tangential_stiffness(int type) const
{
  return kt[type] > 0.0 ? kt[type] : DEFAULT_STIFFNESS * cs[type] / length;
}

// forces come from fix bcm/nscd
void BondBCM::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
}

double BondBCM::single(int, double, int, int, double &fforce)
{
  fforce = 0.0;
  return 0.0;
}

BondBCM::PointLaw BondBCM::point_law(int type, double area, int npoints, double h) const
{
  PointLaw p;
  if (elastic(type)) p.law = bcm::SolverContact::ELASTIC;
  else if (!breakable[type]) p.law = bcm::SolverContact::GLUED;
  else p.law = law[type] == TRESCA ? bcm::SolverContact::TRESCA : bcm::SolverContact::MOHR;
  p.cap_n = ct[type] * area / npoints * h;
  p.cap_t = cs[type] * area / npoints * h;
  const double s = area / npoints;
  const double tangential = 1.0 / (tangential_stiffness(type) * s * h * h);
  p.compliance = bcm::Vec3(tangential, tangential, 1.0 / (normal_stiffness(type) * s * h * h));
  return p;
}

int BondBCM::failure(int type, double area, double fn, double ft, bool capped) const
{
  if (!breakable[type]) return INTACT;
  constexpr double EPS = 1.0e-6;    // a force at its cap reaches it to the solver's rounding
  const double rt = -fn / (ct[type] * area), rs = ft / (cs[type] * area);
  const bool lost = law[type] == MOHR ? capped : (rt >= 1.0 - EPS || rs >= 1.0 - EPS);
  if (!lost) return INTACT;
  return rt >= rs ? TENSION : SHEAR;
}

double BondBCM::load_ratio(int type, double area, double fn, double ft) const
{
  return std::max(-fn / (ct[type] * area), ft / (cs[type] * area));
}

bigint BondBCM::process_broken(const std::vector<Broken> &mine)
{
  constexpr int NB = 11;    // doubles per broken bond
  std::vector<double> buf;
  for (const auto &b : mine)
    buf.insert(buf.end(), {double(b.a), double(b.b), double(b.grain), double(b.mode), b.fn, b.ft, b.area,
                           load_ratio(b.type, b.area, b.fn, b.ft), b.x[0], b.x[1], b.x[2]});
  const std::vector<double> all = gather_all(buf, MPI_DOUBLE, world);
  const int total = int(all.size());
  if (total == 0) return 0;

  const tagint *tag = atom->tag;
  for (int m = 0; m < total; m += NB) {
    const tagint ta = tagint(all[m]), tb = tagint(all[m + 1]);
    const int mode = int(all[m + 3]);
    (mode == TENSION ? lost_tension : lost_shear)++;
    if (fp)
      utils::print(fp, "{} {} {} {} {} {:.8g} {:.8g} {:.8g} {:.8g} {:.10g} {:.10g} {:.10g}\n", update->ntimestep, ta,
                   tb, tagint(all[m + 2]), mode, all[m + 4], all[m + 5], all[m + 6], all[m + 7], all[m + 8], all[m + 9],
                   all[m + 10]);
    for (const tagint t : {ta, tb}) {
      const int i = atom->map(t);
      if (i >= 0 && i < atom->nlocal) remove_bond(i, t == ta ? tb : ta);
    }
  }
  // this step's bond list: the broken bonds take type 0 until the next reneighbouring
  for (int nb = 0; nb < neighbor->nbondlist; nb++) {
    const int i1 = neighbor->bondlist[nb][0], i2 = neighbor->bondlist[nb][1];
    for (int m = 0; m < total; m += NB) {
      const tagint ta = tagint(all[m]), tb = tagint(all[m + 1]);
      if ((tag[i1] == ta && tag[i2] == tb) || (tag[i1] == tb && tag[i2] == ta)) neighbor->bondlist[nb][2] = 0;
    }
  }
  atom->nbonds -= total / NB;
  if (fp) fflush(fp);
  return total / NB;
}

// the bond of owned atom i with `other` leaves the topology (a broken bond kept with type 0
// would still need its partner as a ghost when the fragments fly apart), and the pair its 1-2
// special list
void BondBCM::remove_bond(int i, tagint other)
{
  for (int k = 0; k < atom->num_bond[i];) {
    if (atom->bond_atom[i][k] != other) {
      k++;
      continue;
    }
    const int last = --atom->num_bond[i];
    atom->bond_atom[i][k] = atom->bond_atom[i][last];
    atom->bond_type[i][k] = atom->bond_type[i][last];
  }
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

void BondBCM::write_restart(FILE *fpr)
{
  const int n = atom->nbondtypes;
  fwrite(&ct[1], sizeof(double), n, fpr);
  fwrite(&cs[1], sizeof(double), n, fpr);
  fwrite(&kn[1], sizeof(double), n, fpr);
  fwrite(&kt[1], sizeof(double), n, fpr);
  fwrite(&law[1], sizeof(int), n, fpr);
  fwrite(&breakable[1], sizeof(int), n, fpr);
  bigint counts[3] = {nb0, lost_tension, lost_shear};
  fwrite(counts, sizeof(bigint), 3, fpr);
}

void BondBCM::read_restart(FILE *fpr)
{
  allocate();
  const int n = atom->nbondtypes;
  bigint counts[3];
  if (comm->me == 0) {
    utils::sfread(FLERR, &ct[1], sizeof(double), n, fpr, nullptr, error);
    utils::sfread(FLERR, &cs[1], sizeof(double), n, fpr, nullptr, error);
    utils::sfread(FLERR, &kn[1], sizeof(double), n, fpr, nullptr, error);
    utils::sfread(FLERR, &kt[1], sizeof(double), n, fpr, nullptr, error);
    utils::sfread(FLERR, &law[1], sizeof(int), n, fpr, nullptr, error);
    utils::sfread(FLERR, &breakable[1], sizeof(int), n, fpr, nullptr, error);
    utils::sfread(FLERR, counts, sizeof(bigint), 3, fpr, nullptr, error);
  }
  MPI_Bcast(&ct[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&cs[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&kn[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&kt[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law[1], n, MPI_INT, 0, world);
  MPI_Bcast(&breakable[1], n, MPI_INT, 0, world);
  MPI_Bcast(counts, 3, MPI_LMP_BIGINT, 0, world);
  nb0 = counts[0], lost_tension = counts[1], lost_shear = counts[2];
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

void BondBCM::write_data(FILE *fpd)
{
  for (int i = 1; i <= atom->nbondtypes; i++) {
    const std::string stiffness = kn[i] > 0.0 ? fmt::format(" stiffness {:.10g} {:.10g}", kn[i], kt[i]) : "";
    utils::print(fpd, "{} {:.10g} {:.10g} law {}{}{}\n", i, ct[i], cs[i],
                 law[i] == ELASTIC ? "elastic" : (law[i] == TRESCA ? "tresca" : "mohr"), stiffness,
                 breakable[i] ? "" : " unbreakable");
  }
}

void *BondBCM::extract(const char *str, int &dim)
{
  dim = 1;
  if (strcmp(str, "ct") == 0) return (void *) ct;
  if (strcmp(str, "cs") == 0) return (void *) cs;
  return nullptr;
}

void BondBCM::check_faces(double alert) const
{
  const double COS_MAX_ANGLE = std::cos(10.0 * M_PI / 180.0);
  const double MAX_OPENING = 0.1;    // of the smaller cell's radius
  const BodyBCMCell *cells = BodyBCMCell::of(atom);
  const tagint *tag = atom->tag;
  // no bond twice: the pairs of every rank, gathered once per run
  std::vector<tagint> mine;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < atom->num_bond[i]; k++)
      if (atom->bond_type[i][k] > 0)
        mine.insert(mine.end(), {std::min(tag[i], atom->bond_atom[i][k]), std::max(tag[i], atom->bond_atom[i][k])});
  const std::vector<tagint> all = gather_all(mine, MPI_LMP_TAGINT, world);
  std::vector<std::pair<tagint, tagint>> pairs;
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) pairs.emplace_back(all[k], all[k + 1]);
  std::sort(pairs.begin(), pairs.end());
  for (std::size_t k = 1; k < pairs.size(); k++)
    if (pairs[k] == pairs[k - 1])
      error->all(FLERR, "Bond {}-{} is listed twice: a face carries one bond", pairs[k].first, pairs[k].second);

  // the faces the neighbour IDs name coincide
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < atom->num_bond[i]; k++) {
      if (atom->bond_type[i][k] <= 0) continue;
      const tagint ta = tag[i], tb = atom->bond_atom[i][k];
      const int j = atom->map(tb);
      if (j < 0) error->one(FLERR, "Bond {}-{}: atom {} is missing", ta, tb, tb);
      if (atom->body[i] < 0 || atom->body[j] < 0) error->one(FLERR, "Bond {}-{}: both atoms must be cells", ta, tb);
      int fa, fb;
      cells->shared_face(i, j, fa, fb);
      const double *xa = atom->x[i], *xb = atom->x[j];
      const bcm::ConvexBody A = bcm::convex_body(cells->lab_shape(atom->body[i]), bcm::Vec3(xa[0], xa[1], xa[2]));
      const bcm::ConvexBody B = bcm::convex_body(cells->lab_shape(atom->body[j]), bcm::Vec3(xb[0], xb[1], xb[2]));
      double dmax = 0.0;
      for (int v : A.faces[fa]) dmax = std::max(dmax, std::fabs(B.normal[fb].dot(A.vertices[v]) - B.offset[fb]));
      // loose bounds: an intact face may have opened on one side (capped points) in a run before,
      // by more than the alert distance in a loaded packing; a misnamed face is a cell size away
      const double apart = std::max(alert, MAX_OPENING * std::min(atom->radius[i], atom->radius[j]));
      if (A.normal[fa].dot(B.normal[fb]) > -COS_MAX_ANGLE || dmax > apart ||
          std::fabs(A.area[fa] - B.area[fb]) > 1e-3 * A.area[fa])
        error->one(FLERR,
                   "Bond {}-{}: face {} of cell {} and face {} of cell {}, named by their neighbour IDs, do not "
                   "coincide (a vertex {:.3g} from the other plane, at most {:.3g}; areas {:.6g} and {:.6g})",
                   ta, tb, fa + 1, ta, fb + 1, tb, dmax, apart, A.area[fa], B.area[fb]);
    }
}
