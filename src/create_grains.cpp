/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "create_grains.h"

#include "atom.h"
#include "atom_vec.h"
#include "body_bcm_cell.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "irregular.h"
#include "region.h"
#include "special.h"
#include "tokenizer.h"

#include "core/convex_hull.h"
#include "core/grain_cutter.h"
#include "core/grain_shape.h"
#include "core/mass_properties.h"
#include "core/polyhedron_check.h"
#include "core/random.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
constexpr int MAX_SHAPE_ITEMS = 100000;           // vertices or faces in a grain shape file
constexpr bigint MAX_SITES_VISITED = 100000000;    // lattice sites tried before giving up
}    // namespace

namespace {
struct Grain {
  bcm::Vec3 site;
  bcm::CutGrain cut;
  double volume;
};
}    // namespace

/* ---------------------------------------------------------------------- */

void CreateGrains::command(int narg, char **arg)
{
  if (domain->box_exist == 0) error->all(FLERR, "Create_grains command before simulation box is defined");
  if (domain->dimension != 3) error->all(FLERR, "Create_grains requires a 3d simulation");
  if (domain->triclinic) error->all(FLERR, "Create_grains does not support triclinic boxes");
  if (narg < 3) utils::missing_cmd_args(FLERR, "create_grains", error);

  auto *cells = BodyBCMCell::of(atom);
  if (!cells) error->all(FLERR, "Create_grains requires atom_style hybrid body bcm/cell ... bond");
  if (!atom->molecule_flag) error->all(FLERR, "Create_grains requires an atom style with molecule IDs");

  const bigint ngrains = utils::bnumeric(FLERR, arg[0], false, lmp);
  if (ngrains < 1) error->all(FLERR, "Create_grains: number of grains must be at least 1, got {}", ngrains);
  Region *region = domain->get_region_by_id(arg[1]);
  if (!region) error->all(FLERR, "Create_grains region {} does not exist", arg[1]);
  const int seed = utils::inumeric(FLERR, arg[2], false, lmp);
  if (seed <= 0) error->all(FLERR, "Create_grains seed must be a positive integer, got {}", seed);

  bcm::CutOptions cut;
  int nvertices = 40, itype = 1, btype = 1;
  double dmin = -1.0, dmax = -1.0, density = 1.0, spacing = -1.0;
  std::string shapefile;
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto need = [&](int n) {
      if (iarg + n >= narg) utils::missing_cmd_args(FLERR, "create_grains " + key, error);
    };
    if (key == "cells") {
      need(1);
      cut.cells = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (cut.cells < 1) error->all(FLERR, "Create_grains cells must be at least 1, got {}", cut.cells);
      iarg += 2;
    } else if (key == "disorder") {
      need(1);
      cut.disorder = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(cut.disorder >= 0.0 && cut.disorder <= 1.0))
        error->all(FLERR, "Create_grains disorder must be in [0, 1], got {}", cut.disorder);
      iarg += 2;
    } else if (key == "vertices") {
      need(1);
      nvertices = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nvertices < 4) error->all(FLERR, "Create_grains vertices must be at least 4, got {}", nvertices);
      shapefile.clear();
      iarg += 2;
    } else if (key == "shape") {
      need(1);
      shapefile = arg[iarg + 1];
      iarg += 2;
    } else if (key == "diameter") {
      need(1);
      dmin = dmax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
      if (iarg < narg && utils::is_double(arg[iarg])) dmax = utils::numeric(FLERR, arg[iarg++], false, lmp);
      if (!(dmin > 0.0) || dmax < dmin)
        error->all(FLERR, "Create_grains diameter must be d > 0 or dmin dmax with 0 < dmin <= dmax");
    } else if (key == "density") {
      need(1);
      density = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(density > 0.0)) error->all(FLERR, "Create_grains density must be positive, got {}", density);
      iarg += 2;
    } else if (key == "spacing") {
      need(1);
      spacing = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (key == "atom/type") {
      need(1);
      itype = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (itype < 1 || itype > atom->ntypes)
        error->all(FLERR, "Create_grains atom/type {} is not in 1..{}", itype, atom->ntypes);
      iarg += 2;
    } else if (key == "bond/type") {
      need(1);
      btype = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown create_grains keyword {}", key);
    }
  }
  if (dmin < 0.0) error->all(FLERR, "Create_grains needs the keyword diameter");
  if (spacing < 0.0) spacing = 1.1 * dmax;
  if (spacing < dmax) error->all(FLERR, "Create_grains spacing {} is smaller than the largest diameter {}", spacing, dmax);
  if (cut.cells > 1) {
    if (!atom->avec->bonds_allow) error->all(FLERR, "Create_grains with cells > 1 requires an atom style with bonds");
    if (btype < 1 || btype > atom->nbondtypes)
      error->all(FLERR, "Create_grains bond/type {} is not in 1..{}", btype, atom->nbondtypes);
  }
  if (atom->map_style == Atom::MAP_NONE) error->all(FLERR, "Create_grains requires an atom map");

  bcm::Polyhedron fileshape;
  if (!shapefile.empty()) fileshape = read_shape(shapefile);

  MPI_Barrier(world);
  const double time0 = platform::walltime();

  // --- the grains of my sub-domain: grain k is built from its own random stream, so the
  //     sample does not depend on the number of ranks
  region->init();
  region->prematch();
  // sizes before anything is allocated: the atom IDs, then the lattice
  if (double(ngrains) * cut.cells >= double(MAXSMALLINT))
    error->all(FLERR, "Create_grains: {} grains of {} cells are more cells than 32-bit atom IDs can number", ngrains,
               cut.cells);
  const std::vector<bcm::Vec3> sites = lattice_sites(region, spacing, 0.5 * dmax, ngrains);
  if (bigint(sites.size()) < ngrains)
    error->all(FLERR,
               "Create_grains: only {} grains of diameter {} fit in region {} on a lattice of spacing {} "
               "({} requested)",
               sites.size(), dmax, region->id, spacing, ngrains);

  std::vector<Grain> mine;
  std::vector<bigint> mine_index;
  for (bigint g = 0; g < ngrains; g++) {
    const bcm::Vec3 &s = sites[g];
    bool inside = true;
    for (int d = 0; d < 3; d++) inside = inside && s[d] >= domain->sublo[d] && s[d] < domain->subhi[d];
    if (!inside) continue;
    bcm::Rng rng = bcm::stream(std::uint64_t(seed), std::uint64_t(g));
    const double d = bcm::uniform(rng, dmin, dmax);
    bcm::Polyhedron shape =
        shapefile.empty() ? bcm::random_sphere_hull(nvertices, d, rng) : bcm::scaled_to_diameter(fileshape, d);
    shape = bcm::transformed(shape, bcm::random_rotation(rng), s);
    bcm::CutGrain cells_of_grain;
    try {
      cells_of_grain = bcm::cut_grain(shape, cut, rng);
    } catch (const std::exception &e) {
      error->one(FLERR, "Create_grains could not cut grain {}: {}", g + 1, e.what());
    }
    Grain grain{s, std::move(cells_of_grain), bcm::mass_properties(shape).volume};
    if (!grain.cut.cells.error.empty())
      error->one(FLERR, "Create_grains could not cut grain {}: {}", g + 1, grain.cut.cells.error);
    mine.push_back(std::move(grain));
    mine_index.push_back(g);
  }

  // --- check the storage before creating anything
  int maxv = 0, maxb = 0;
  for (const Grain &grain : mine)
    for (const auto &c : grain.cut.cells.cells) {
      maxv = std::max(maxv, int(c.shape.vertices.size()));
      int nb = 0;
      for (int n : c.neighbor) nb += (n >= 0);
      maxb = std::max(maxb, nb);
    }
  int all[2] = {maxv, maxb}, allmax[2];
  MPI_Allreduce(all, allmax, 2, MPI_INT, MPI_MAX, world);
  if (allmax[0] > cells->max_vertices())
    error->all(FLERR, "Create_grains made a cell of {} vertices, more than Nvmax = {}: use atom_style hybrid body "
               "bcm/cell {} bond", allmax[0], cells->max_vertices(), std::max(80, 2 * allmax[0]));
  if (cut.cells > 1 && allmax[1] > atom->bond_per_atom)
    error->all(FLERR, "Create_grains made a cell with {} bonded faces, more than the {} bonds per atom: use "
               "create_box ... extra/bond/per/atom {}", allmax[1], atom->bond_per_atom, allmax[1]);

  // --- one atom per cell; IDs follow the grain index, so they too are independent of the ranks
  tagint maxid[2] = {0, 0}, maxid_all[2];    // largest atom and molecule ID so far
  for (int i = 0; i < atom->nlocal; i++)
    maxid[0] = std::max(maxid[0], atom->tag[i]), maxid[1] = std::max(maxid[1], atom->molecule[i]);
  MPI_Allreduce(maxid, maxid_all, 2, MPI_LMP_TAGINT, MPI_MAX, world);
  const tagint tag0 = maxid_all[0], mol0_all = maxid_all[1];
  const tagint ncl = cut.cells;
  if (tag0 + ngrains * ncl >= MAXSMALLINT) error->all(FLERR, "Create_grains: too many cells for 32-bit IDs");

  if (atom->map_style != Atom::MAP_NONE) atom->map_clear();
  atom->nghost = 0;
  atom->avec->clear_bonus();
  const int nlocal_previous = atom->nlocal;
  bigint nbonds_mine = 0;
  const bool both_ends = !force->newton_bond;
  for (std::size_t m = 0; m < mine.size(); m++) {
    const auto &tess = mine[m].cut.cells;
    const tagint first = tag0 + tagint(mine_index[m]) * ncl + 1;
    for (tagint k = 0; k < ncl; k++) {
      const auto &c = tess.cells[k];
      double xone[3] = {mine[m].site.x(), mine[m].site.y(), mine[m].site.z()};
      atom->avec->create_atom(itype, xone);
      const int i = atom->nlocal - 1;
      atom->tag[i] = first + k;
      atom->molecule[i] = mol0_all + tagint(mine_index[m]) + 1;
      std::vector<tagint> nbr;
      for (int n : c.neighbor) nbr.push_back(n >= 0 ? first + n : 0);
      cells->assign_shape(i, c.shape, nbr, density);
      for (int n : c.neighbor) {
        if (n < 0 || (n < k && !both_ends)) continue;
        atom->bond_type[i][atom->num_bond[i]] = btype;
        atom->bond_atom[i][atom->num_bond[i]] = first + n;
        atom->num_bond[i]++;
        if (n > k) nbonds_mine++;
      }
    }
  }
  atom->data_fix_compute_variable(nlocal_previous, atom->nlocal);

  bigint nblocal = atom->nlocal;
  MPI_Allreduce(&nblocal, &atom->natoms, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  bigint nbonds_new;
  MPI_Allreduce(&nbonds_mine, &nbonds_new, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->nbonds += nbonds_new;
  atom->nbodies += ngrains * ncl;
  atom->tag_check();
  atom->map_init();
  atom->map_set();

  // cells whose centroid lies in another sub-domain move there
  auto *irregular = new Irregular(lmp);
  irregular->migrate_atoms(1);
  delete irregular;
  if (nbonds_new > 0) {
    Special special(lmp);
    special.build();
  }

  // --- report: cell-volume spread, redraws
  double stat[4] = {0.0, 0.0, 0.0, 0.0}, stat_all[4];    // sum v/v0, sum (v/v0)^2, redraws, Lloyd iterations
  for (const Grain &grain : mine) {
    const double v0 = grain.volume / ncl;
    for (const auto &c : grain.cut.cells.cells) {
      const double v = bcm::mass_properties(c.shape).volume / v0;
      stat[0] += v;
      stat[1] += v * v;
    }
    stat[2] += grain.cut.attempts;
    stat[3] += grain.cut.lloyd_iterations;
  }
  MPI_Allreduce(stat, stat_all, 4, MPI_DOUBLE, MPI_SUM, world);
  MPI_Barrier(world);
  if (comm->me == 0) {
    const double n = double(ngrains * ncl);
    const double mean = stat_all[0] / n;
    const double cv = std::sqrt(std::max(0.0, stat_all[1] / n - mean * mean)) / mean;
    utils::logmesg(lmp,
                   "Created {} grains: {} cells (atom IDs {} to {}), {} bonds, new total = {}\n"
                   "  cell volume / (grain volume / {}): mean {:.6f}, coefficient of variation {:.4f}\n"
                   "  tessellations redrawn: {}, mean Lloyd iterations: {:.1f}\n"
                   "  create_grains CPU = {:.3f} seconds\n",
                   ngrains, ngrains * ncl, tag0 + 1, tag0 + ngrains * ncl, nbonds_new, atom->nbonds, ncl, mean, cv,
                   bigint(stat_all[2]), stat_all[3] / double(ngrains), platform::walltime() - time0);
  }
}

/* ----------------------------------------------------------------------
   simple cubic lattice of the given pitch over the region's bounding box (or the box), in
   z-y-x order so a tall region fills from the bottom; a site is kept when the grain's
   bounding sphere is inside the region and the box
------------------------------------------------------------------------- */

std::vector<bcm::Vec3> CreateGrains::lattice_sites(Region *region, double pitch, double radius, bigint wanted)
{
  double lo[3], hi[3];
  for (int d = 0; d < 3; d++) lo[d] = domain->boxlo[d], hi[d] = domain->boxhi[d];
  if (region->bboxflag) {
    lo[0] = std::max(lo[0], region->extent_xlo), hi[0] = std::min(hi[0], region->extent_xhi);
    lo[1] = std::max(lo[1], region->extent_ylo), hi[1] = std::min(hi[1], region->extent_yhi);
    lo[2] = std::max(lo[2], region->extent_zlo), hi[2] = std::min(hi[2], region->extent_zhi);
  }
  // sites per axis, capped: only the first `wanted` sites are kept
  bigint n[3];
  for (int d = 0; d < 3; d++) n[d] = bigint(std::min(std::max(0.0, std::floor((hi[d] - lo[d]) / pitch)), 1.0e15));
  // directions probing the sphere: the 6 axes, 12 edge and 8 corner diagonals
  std::vector<bcm::Vec3> probe;
  for (int a = -1; a <= 1; a++)
    for (int b = -1; b <= 1; b++)
      for (int c = -1; c <= 1; c++)
        if (a || b || c) probe.push_back(bcm::Vec3(a, b, c).normalized() * radius);
  std::vector<bcm::Vec3> sites;
  bigint visited = 0;
  for (bigint k = 0; k < n[2] && bigint(sites.size()) < wanted; k++)
    for (bigint j = 0; j < n[1] && bigint(sites.size()) < wanted; j++)
      for (bigint i = 0; i < n[0] && bigint(sites.size()) < wanted; i++) {
        if (++visited > MAX_SITES_VISITED)
          error->all(FLERR, "Create_grains: {} of the {} grains found a place in region {} after {} lattice sites "
                     "(spacing {}): use a larger diameter or a region that fills its bounding box", sites.size(),
                     wanted, region->id, MAX_SITES_VISITED, pitch);
        const bcm::Vec3 x(lo[0] + (i + 0.5) * pitch, lo[1] + (j + 0.5) * pitch, lo[2] + (k + 0.5) * pitch);
        bool ok = region->match(x[0], x[1], x[2]);
        for (int d = 0; d < 3; d++) ok = ok && x[d] - radius >= domain->boxlo[d] && x[d] + radius <= domain->boxhi[d];
        for (const auto &p : probe) ok = ok && region->match(x[0] + p[0], x[1] + p[1], x[2] + p[2]);
        if (ok) sites.push_back(x);
      }
  return sites;
}

/* ----------------------------------------------------------------------
   grain shape file (searched like a potential file, see potentials/):
     # comments
     vertices N      then N lines "x y z"
     faces M         then M lines "n i1 ... in" (1-based, counter-clockwise seen from outside)
------------------------------------------------------------------------- */

bcm::Polyhedron CreateGrains::read_shape(const std::string &file)
{
  bcm::Polyhedron p;
  std::vector<double> xyz;
  std::vector<int> faces;    // n i1 .. in, repeated
  int nv = 0, nf = 0;
  if (comm->me == 0) {
    FILE *fp = utils::open_potential(file, lmp, nullptr);
    if (!fp) error->one(FLERR, "Cannot open create_grains shape file {}: {}", file, utils::getsyserror());
    char line[1024];
    int lineno = 0;
    auto next = [&]() -> std::string {
      while (fgets(line, sizeof(line), fp)) {
        lineno++;
        std::string s = utils::trim(utils::trim_comment(line));
        if (!s.empty()) return s;
      }
      return "";
    };
    auto count = [&](ValueTokenizer &t, const char *what) {
      const int n = t.next_int();
      if (n < 4 || n > MAX_SHAPE_ITEMS)
        throw TokenizerException(fmt::format("{} {} is not in 4..{}", what, n, MAX_SHAPE_ITEMS), "");
      return n;
    };
    try {
      ValueTokenizer head(next());
      if (head.next_string() != "vertices") throw TokenizerException("expected 'vertices N'", "");
      nv = count(head, "vertices");
      for (int v = 0; v < nv; v++) {
        ValueTokenizer t(next());
        for (int d = 0; d < 3; d++) {
          const double x = t.next_double();
          if (!std::isfinite(x)) throw TokenizerException(fmt::format("{} is not a finite number", x), "");
          xyz.push_back(x);
        }
      }
      ValueTokenizer fhead(next());
      if (fhead.next_string() != "faces") throw TokenizerException("expected 'faces M'", "");
      nf = count(fhead, "faces");
      for (int f = 0; f < nf; f++) {
        ValueTokenizer t(next());
        const int n = t.next_int();
        if (n < 3 || n > nv) throw TokenizerException(fmt::format("a face of {} vertices (3..{})", n, nv), "");
        faces.push_back(n);
        for (int k = 0; k < n; k++) faces.push_back(t.next_int());
      }
    } catch (TokenizerException &e) {
      error->one(FLERR, "Create_grains shape file {} line {}: {}", file, lineno, e.what());
    }
    fclose(fp);
  }
  int sizes[3] = {nv, nf, int(faces.size())};
  MPI_Bcast(sizes, 3, MPI_INT, 0, world);
  xyz.resize(3 * sizes[0]);
  faces.resize(sizes[2]);
  MPI_Bcast(xyz.data(), 3 * sizes[0], MPI_DOUBLE, 0, world);
  MPI_Bcast(faces.data(), sizes[2], MPI_INT, 0, world);
  for (int v = 0; v < sizes[0]; v++) p.vertices.emplace_back(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
  for (std::size_t k = 0; k < faces.size();) {
    const int n = faces[k++];
    std::vector<int> f;
    for (int j = 0; j < n; j++, k++) {
      if (faces[k] < 1 || faces[k] > sizes[0])
        error->all(FLERR, "Create_grains shape file {}: face {} names vertex {}, not in 1..{}", file, p.faces.size() + 1,
                   faces[k], sizes[0]);
      f.push_back(faces[k] - 1);
    }
    p.faces.push_back(f);
  }
  const std::string bad = bcm::check_polyhedron(p);
  if (!bad.empty()) error->all(FLERR, "Create_grains shape file {} is not a convex polyhedron: {}", file, bad);
  // coplanar faces (a square given as two triangles) merged: one plane per face for the cutter
  return bcm::convex_hull(p.vertices);
}
