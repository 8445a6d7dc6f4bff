/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "dump_bcm_vtk.h"

#include "atom.h"
#include "body_bcm_cell.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

DumpBCMVTK::DumpBCMVTK(LAMMPS *lmp, int narg, char **arg) :
    Dump(lmp, narg, arg), cells(nullptr), fragments(nullptr)
{
  if (narg != 5 && narg != 7)
    error->all(FLERR, "Illegal dump bcm/vtk command: expected dump ID group bcm/vtk N file [fragment c_ID]");
  if (narg == 7) {
    if (strcmp(arg[5], "fragment") != 0) error->all(FLERR, "Unknown dump bcm/vtk keyword {}", arg[5]);
    if (strncmp(arg[6], "c_", 2) != 0) error->all(FLERR, "Dump bcm/vtk fragment needs c_ID, got {}", arg[6]);
    fragment_id = arg[6] + 2;
  }
  sort_flag = 0;
}

void DumpBCMVTK::init_style()
{
  cells = BodyBCMCell::of(atom);
  if (!cells) error->all(FLERR, "Dump bcm/vtk requires atom_style hybrid body bcm/cell");
  fragments = nullptr;
  if (!fragment_id.empty()) {
    fragments = modify->get_compute_by_id(fragment_id);
    if (!fragments || strcmp(fragments->style, "bcm/fragments") != 0)
      error->all(FLERR, "Dump bcm/vtk fragment: no compute bcm/fragments with ID {}", fragment_id);
  }
}

/* ----------------------------------------------------------------------
   every rank packs its cells, rank 0 writes: per cell  id mol type fragment nv nf  nfv... ids... nbr... broken... xyz...
------------------------------------------------------------------------- */

void DumpBCMVTK::write()
{
  std::vector<double> buf;
  if (fragments) fragments->compute_peratom();

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
    const bcm::Polyhedron p = cells->lab_shape(atom->body[i]);
    const std::vector<int> nbr = cells->face_neighbors(atom->body[i]);
    buf.push_back(double(atom->tag[i]));
    buf.push_back(atom->molecule ? double(atom->molecule[i]) : 0.0);
    buf.push_back(double(atom->type[i]));
    buf.push_back(fragments ? fragments->vector_atom[i] : 0.0);
    buf.push_back(double(p.vertices.size()));
    buf.push_back(double(p.faces.size()));
    for (const auto &f : p.faces) buf.push_back(double(f.size()));
    for (const auto &f : p.faces)
      for (int v : f) buf.push_back(double(v));
    for (int t : nbr) buf.push_back(double(t));
    // a face is broken if it has a neighbour in the grain but no bond to it (the special list
    // holds every bond partner of the cell)
    const tagint *partner = atom->special ? atom->special[i] : nullptr;
    const tagint *end = partner ? partner + atom->nspecial[i][0] : nullptr;
    for (int t : nbr) buf.push_back(t > 0 && partner && std::find(partner, end, tagint(t)) == end ? 1.0 : 0.0);
    for (const auto &v : p.vertices)
      for (int d = 0; d < 3; d++) buf.push_back(v[d]);
  }
  int n = int(buf.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (comm->me == 0) {
    for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
    all.resize(displs.back() + counts.back());
  }
  MPI_Gatherv(buf.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;

  // decode
  struct Cell {
    double id, mol, type, fragment;
    std::vector<std::vector<int>> faces;
    std::vector<int> nbr, broken;
    std::vector<double> xyz;
  };
  std::vector<Cell> list;
  for (std::size_t m = 0; m < all.size();) {
    Cell c;
    c.id = all[m++], c.mol = all[m++], c.type = all[m++], c.fragment = all[m++];
    const int nv = int(all[m++]), nf = int(all[m++]);
    c.faces.resize(nf);
    for (auto &f : c.faces) f.resize(int(all[m++]));
    for (auto &f : c.faces)
      for (int &v : f) v = int(all[m++]);
    c.nbr.resize(nf);
    for (int &t : c.nbr) t = int(all[m++]);
    c.broken.resize(nf);
    for (int &b : c.broken) b = int(all[m++]);
    c.xyz.assign(all.begin() + m, all.begin() + m + 3 * nv);
    m += 3 * nv;
    list.push_back(std::move(c));
  }

  std::string name = filename;
  const auto star = name.find('*');
  if (star != std::string::npos) name.replace(star, 1, std::to_string(update->ntimestep));
  FILE *out = fopen(name.c_str(), "w");
  if (!out) error->one(FLERR, "Cannot open dump bcm/vtk file {}: {}", name, utils::getsyserror());
  std::size_t npoints = 0, npolys = 0, nints = 0;
  for (const auto &c : list) {
    npoints += c.xyz.size() / 3;
    npolys += c.faces.size();
    for (const auto &f : c.faces) nints += 1 + f.size();
  }
  utils::print(out, "# vtk DataFile Version 3.0\nBCM cells, timestep {}\nASCII\nDATASET POLYDATA\n", update->ntimestep);
  utils::print(out, "POINTS {} double\n", npoints);
  for (const auto &c : list)
    for (std::size_t k = 0; k < c.xyz.size(); k += 3)
      utils::print(out, "{} {} {}\n", c.xyz[k], c.xyz[k + 1], c.xyz[k + 2]);
  utils::print(out, "POLYGONS {} {}\n", npolys, nints);
  std::size_t offset = 0;
  for (const auto &c : list) {
    for (const auto &f : c.faces) {
      std::string line = std::to_string(f.size());
      for (int v : f) line += " " + std::to_string(offset + v);
      utils::print(out, "{}\n", line);
    }
    offset += c.xyz.size() / 3;
  }
  // per polygon: the cell's atom ID, grain (molecule) ID, type, the cell across the face, whether
  // the face's bond is lost, and the cell's fragment
  utils::print(out, "CELL_DATA {}\n", npolys);
  const char *names[6] = {"id", "grain", "type", "neighbor", "broken", "fragment"};
  for (int field = 0; field < (fragments ? 6 : 5); field++) {
    utils::print(out, "SCALARS {} int 1\nLOOKUP_TABLE default\n", names[field]);
    for (const auto &c : list)
      for (std::size_t f = 0; f < c.faces.size(); f++) {
        const double v = field == 0 ? c.id
            : field == 1            ? c.mol
            : field == 2            ? c.type
            : field == 3            ? double(c.nbr[f])
            : field == 4            ? double(c.broken[f])
                                    : c.fragment;
        utils::print(out, "{}\n", (long long) v);
      }
  }
  fclose(out);
}
