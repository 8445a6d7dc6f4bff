/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "body_bcm_cell.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "my_pool_chunk.h"

#include "core/mass_properties.h"
#include "core/polyhedron_check.h"

#include <cmath>
#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

namespace {
enum { SPHERE, LINE };        // element kinds understood by dump image
constexpr int DEFAULT_NVMAX = 80;
constexpr int MAXBODYLINES = 31;      // read_data's MAXBODY (32) minus the header line
constexpr int MAXLINECHARS = 240;     // read_data's MAXLINE (256) with room to spare
constexpr double SHAPE_TOL = 1.0e-6;  // relative planarity/convexity/centroid tolerance

// face count (twice: sizes and neighbours) and face-vertex count of a convex polyhedron with nv
// vertices (Euler: F <= 2V-4, and sum of face sizes = 2E <= 6V-12)
int max_ints(int nv) { return 2 + 2 * (2 * nv - 4) + (6 * nv - 12); }
int max_doubles(int nv) { return 3 * nv + 2; }
}    // namespace

/* ---------------------------------------------------------------------- */

BodyBCMCell::BodyBCMCell(LAMMPS *lmp, int narg, char **arg) :
    Body(lmp, narg, arg), imflag(nullptr), imdata(nullptr)
{
  // atom_style hybrid body bcm/cell [Nvmax]
  if (narg > 2) error->all(FLERR, "Illegal body bcm/cell command: expected at most one argument (Nvmax)");
  nvmax = DEFAULT_NVMAX;
  if (narg == 2) nvmax = utils::inumeric(FLERR, arg[1], false, lmp);
  if (nvmax < 4) error->all(FLERR, "Body bcm/cell: Nvmax must be at least 4, got {}", nvmax);

  size_forward = 0;    // shapes are rigid: only quat (sent by AtomVecBody) changes
  size_border = max_ints(nvmax) + max_doubles(nvmax);
  icp = new MyPoolChunk<int>(max_ints(4), max_ints(nvmax));
  dcp = new MyPoolChunk<double>(max_doubles(4), max_doubles(nvmax));
  maxexchange = size_border;

  memory->create(imflag, 6 * nvmax, "body/bcm/cell:imflag");
  memory->create(imdata, 6 * nvmax, 7, "body/bcm/cell:imdata");
}

BodyBCMCell::~BodyBCMCell()
{
  delete icp;
  delete dcp;
  memory->destroy(imflag);
  memory->destroy(imdata);
}

/* ----------------------------------------------------------------------
   ghosts get the whole (constant) shape
------------------------------------------------------------------------- */

int BodyBCMCell::pack_border_body(AtomVecBody::Bonus *bonus, double *buf)
{
  int m = 0;
  for (int i = 0; i < bonus->ninteger; i++) buf[m++] = ubuf(bonus->ivalue[i]).d;
  std::memcpy(&buf[m], bonus->dvalue, bonus->ndouble * sizeof(double));
  return m + bonus->ndouble;
}

int BodyBCMCell::unpack_border_body(AtomVecBody::Bonus *bonus, double *buf)
{
  int m = 0;
  for (int i = 0; i < bonus->ninteger; i++) bonus->ivalue[i] = (int) ubuf(buf[m++]).i;
  std::memcpy(bonus->dvalue, &buf[m], bonus->ndouble * sizeof(double));
  return m + bonus->ndouble;
}

/* ----------------------------------------------------------------------
   data-file layout of one cell (Bodies section), Ndouble = 3 nv and
   Ninteger = 2 + nf + sum(nfv) [+ nf]:
     integers: nv nf, the nf face sizes, then each face's vertex ids (1-based, CCW from outside),
               then optionally per face the atom ID of the cell sharing it (0: grain surface)
     doubles:  the nv vertices as lab-frame displacements from the atom position (the centroid)
------------------------------------------------------------------------- */

void BodyBCMCell::unpack_shape(int ninteger, int ndouble, const int *ifile, const double *dfile,
                               bcm::Polyhedron &shape, std::vector<int> &neighbor, const char *where) const
{
  if (ninteger < 2) error->one(FLERR, "Cell shape {}: needs at least 2 integers (nv nf), got {}", where, ninteger);
  const int nv = ifile[0], nf = ifile[1];
  if (nv < 4 || nf < 4)
    error->one(FLERR, "Cell shape {}: {} vertices and {} faces (a polyhedron needs at least 4 of each)", where, nv,
               nf);
  if (nv > nvmax)
    error->one(FLERR, "Cell shape {}: {} vertices, more than Nvmax = {} of atom_style ... body bcm/cell Nvmax", where,
               nv, nvmax);
  if (ninteger < 2 + nf) error->one(FLERR, "Cell shape {}: {} integers cannot hold {} face sizes", where, ninteger, nf);
  int nfv_sum = 0;
  for (int f = 0; f < nf; f++) nfv_sum += ifile[2 + f];
  if (ninteger != 2 + nf + nfv_sum && ninteger != 2 + 2 * nf + nfv_sum)
    error->one(FLERR,
               "Cell shape {}: Ninteger = {} but 2 + nf + sum of face sizes = {} (or {} with the face neighbours)",
               where, ninteger, 2 + nf + nfv_sum, 2 + 2 * nf + nfv_sum);
  if (ndouble != 3 * nv)
    error->one(FLERR, "Cell shape {}: Ndouble = {} but 3 * nv = {}", where, ndouble, 3 * nv);

  shape.vertices.resize(nv);
  for (int v = 0; v < nv; v++) shape.vertices[v] = bcm::Vec3(dfile[3 * v], dfile[3 * v + 1], dfile[3 * v + 2]);
  shape.faces.assign(nf, {});
  int k = 2 + nf;
  for (int f = 0; f < nf; f++) {
    const int n = ifile[2 + f];
    if (n < 3) error->one(FLERR, "Cell shape {}: face {} has fewer than 3 vertices", where, f + 1);
    for (int j = 0; j < n; j++) {
      const int id = ifile[k++];
      if (id < 1 || id > nv)
        error->one(FLERR, "Cell shape {}: face {} names vertex {}, not in 1..{}", where, f + 1, id, nv);
      shape.faces[f].push_back(id - 1);
    }
  }
  neighbor.assign(nf, 0);
  if (ninteger == 2 + 2 * nf + nfv_sum)
    for (int f = 0; f < nf; f++) {
      neighbor[f] = ifile[k++];
      if (neighbor[f] < 0) error->one(FLERR, "Cell shape {}: face {} has neighbour ID {} < 0", where, f + 1, neighbor[f]);
    }
}

void BodyBCMCell::data_body(int ibonus, int ninteger, int ndouble, int *ifile, double *dfile)
{
  AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const int ilocal = bonus->ilocal;
  const auto where = fmt::format("of atom {}", atom->tag[ilocal]);

  bcm::Polyhedron shape;
  std::vector<int> neighbor;
  unpack_shape(ninteger, ndouble, ifile, dfile, shape, neighbor, where.c_str());
  const std::string bad = bcm::check_polyhedron(shape, SHAPE_TOL);
  if (!bad.empty()) error->one(FLERR, "Cell shape {} is invalid: {}", where, bad);
  const std::string off = store_shape(ibonus, shape, neighbor, atom->rmass[ilocal]);
  if (!off.empty()) error->one(FLERR, "Cell shape {} is invalid: {}", where, off);
}

/* ----------------------------------------------------------------------
   mass properties from the shape and the atom's mass; the body frame is the principal frame
------------------------------------------------------------------------- */

std::string BodyBCMCell::store_shape(int ibonus, const bcm::Polyhedron &rel, const std::vector<int> &neighbor,
                                     double mass)
{
  AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const bcm::MassProperties mp = bcm::mass_properties(rel);
  const double size = 2.0 * bcm::bounding_radius(rel, mp.centroid);
  if (mp.centroid.norm() > SHAPE_TOL * size)
    return fmt::format("its centroid ({}, {}, {}) is not at the atom position: vertices must be displacements "
                       "from the cell's centroid",
                       mp.centroid.x(), mp.centroid.y(), mp.centroid.z());
  if (mass <= 0.0) return fmt::format("its mass {} is not positive", mass);

  const double density = mass / mp.volume;
  const bcm::PrincipalAxes pa = bcm::principal_axes(density * mp.inertia);
  const bcm::Mat3 rt = pa.rotation.toRotationMatrix().transpose();

  const int nv = int(rel.vertices.size()), nf = int(rel.faces.size());
  int nfv_sum = 0;
  for (const auto &f : rel.faces) nfv_sum += int(f.size());
  bonus->ninteger = 2 + 2 * nf + nfv_sum;
  bonus->ndouble = 3 * nv + 2;
  bonus->ivalue = icp->get(bonus->ninteger, bonus->iindex);
  bonus->dvalue = dcp->get(bonus->ndouble, bonus->dindex);
  if (bonus->iindex < 0 || bonus->dindex < 0)
    return fmt::format("{} integers or {} doubles exceed the storage for Nvmax = {}", bonus->ninteger,
                       bonus->ndouble, nvmax);

  int *iv = bonus->ivalue;
  iv[0] = nv;
  iv[1] = nf;
  int k = 2 + nf;
  for (int f = 0; f < nf; f++) {
    iv[2 + f] = int(rel.faces[f].size());
    for (int v : rel.faces[f]) iv[k++] = v;
  }
  for (int f = 0; f < nf; f++) iv[k++] = neighbor[f];
  double *dv = bonus->dvalue;
  double r2 = 0.0;
  for (int v = 0; v < nv; v++) {
    const bcm::Vec3 b = rt * (rel.vertices[v] - mp.centroid);
    dv[3 * v] = b.x();
    dv[3 * v + 1] = b.y();
    dv[3 * v + 2] = b.z();
    r2 = std::max(r2, b.squaredNorm());
  }
  dv[3 * nv] = mp.volume;
  dv[3 * nv + 1] = std::sqrt(r2);

  bonus->quat[0] = pa.rotation.w();
  bonus->quat[1] = pa.rotation.x();
  bonus->quat[2] = pa.rotation.y();
  bonus->quat[3] = pa.rotation.z();
  for (int d = 0; d < 3; d++) bonus->inertia[d] = pa.moments[d];
  atom->radius[bonus->ilocal] = std::sqrt(r2);
  return "";
}

void BodyBCMCell::assign_shape(int ilocal, const bcm::Polyhedron &lab, const std::vector<tagint> &neighbor,
                               double rho)
{
  if (neighbor.size() != lab.faces.size())
    error->one(FLERR, "Cell {}: {} face neighbours for {} faces", atom->tag[ilocal], neighbor.size(),
               lab.faces.size());
  if (atom->body[ilocal] >= 0) error->one(FLERR, "Atom {} already has a cell shape", atom->tag[ilocal]);
  if (!(rho > 0.0)) error->one(FLERR, "Cell density {} is not positive", rho);
  const bcm::MassProperties mp = bcm::mass_properties(lab);
  double *x = atom->x[ilocal];
  for (int d = 0; d < 3; d++) x[d] = mp.centroid[d];
  atom->rmass[ilocal] = rho * mp.volume;

  // one way for a cell to get its shape: the data-file layout through AtomVecBody::data_body()
  std::vector<int> ifile = {int(lab.vertices.size()), int(lab.faces.size())};
  for (const auto &f : lab.faces) ifile.push_back(int(f.size()));
  for (const auto &f : lab.faces)
    for (int v : f) ifile.push_back(v + 1);
  for (tagint t : neighbor) {
    if (t < 0 || t > MAXSMALLINT) error->one(FLERR, "Cell face neighbour ID {} is out of range", t);
    ifile.push_back(int(t));
  }
  std::vector<double> dfile;
  for (const auto &v : lab.vertices)
    for (int d = 0; d < 3; d++) dfile.push_back(v[d] - mp.centroid[d]);
  atom->body[ilocal] = 0;
  avec->data_body(ilocal, int(ifile.size()), int(dfile.size()), ifile.data(), dfile.data());
}

/* ----------------------------------------------------------------------
   write_data: the layout read by data_body(), packed into whole items (a face's id list, a
   vertex's 3 coordinates) per line so that a cell fits read_data's limits (32 lines of at most
   256 characters per body); doubles are printed in the shortest form that reads back exactly
------------------------------------------------------------------------- */

namespace {
std::vector<std::string> body_lines(const bcm::Polyhedron &rel, const std::vector<int> &neighbor)
{
  std::vector<std::string> lines;
  std::string line;
  auto add = [&](const std::string &item) {
    if (!line.empty() && line.size() + 1 + item.size() > MAXLINECHARS) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + item;
  };
  auto flush = [&]() {
    if (!line.empty()) lines.push_back(line);
    line.clear();
  };
  add(fmt::format("{} {}", rel.vertices.size(), rel.faces.size()));
  for (const auto &f : rel.faces) add(std::to_string(f.size()));
  for (const auto &f : rel.faces) {
    std::string ids;
    for (int v : f) ids += (ids.empty() ? "" : " ") + std::to_string(v + 1);
    add(ids);
  }
  std::string nbr;
  for (int t : neighbor) nbr += (nbr.empty() ? "" : " ") + std::to_string(t);
  add(nbr);
  flush();    // integers and doubles must not share a line
  for (const auto &v : rel.vertices) add(fmt::format("{} {} {}", v.x(), v.y(), v.z()));
  flush();
  return lines;
}

int count_ints(const bcm::Polyhedron &p)
{
  int n = 2 + 2 * int(p.faces.size());
  for (const auto &f : p.faces) n += int(f.size());
  return n;
}
}    // namespace

int BodyBCMCell::pack_data_body(tagint atomID, int ibonus, double *buf)
{
  const double *quat = avec->bonus[ibonus].quat;
  // lab-frame displacements from the centroid, without a round trip through x
  const bcm::Polyhedron rel =
      bcm::transformed(body_shape(ibonus), bcm::Quat(quat[0], quat[1], quat[2], quat[3]), bcm::Vec3::Zero());
  const int nint = count_ints(rel), ndbl = 3 * int(rel.vertices.size());
  const std::vector<int> neighbor = face_neighbors(ibonus);
  if (!buf) {
    const int nlines = int(body_lines(rel, neighbor).size());
    if (nlines > MAXBODYLINES)
      error->one(FLERR,
                 "Cell {} has too many vertices/faces for a data file ({} lines, read_data reads at most {} per "
                 "body): use write_restart",
                 atomID, nlines, MAXBODYLINES);
    return 3 + nint + ndbl;
  }
  int m = 0;
  buf[m++] = ubuf(atomID).d;
  buf[m++] = ubuf(nint).d;
  buf[m++] = ubuf(ndbl).d;
  buf[m++] = ubuf(int(rel.vertices.size())).d;
  buf[m++] = ubuf(int(rel.faces.size())).d;
  for (const auto &f : rel.faces) buf[m++] = ubuf(int(f.size())).d;
  for (const auto &f : rel.faces)
    for (int v : f) buf[m++] = ubuf(v).d;
  for (int t : neighbor) buf[m++] = ubuf(t).d;
  for (const auto &v : rel.vertices)
    for (int d = 0; d < 3; d++) buf[m++] = v[d];
  return m;
}

int BodyBCMCell::write_data_body(FILE *fp, double *buf)
{
  int m = 0;
  const tagint id = (tagint) ubuf(buf[m++]).i;
  const int nint = (int) ubuf(buf[m++]).i;
  const int ndbl = (int) ubuf(buf[m++]).i;
  bcm::Polyhedron rel;
  const int nv = (int) ubuf(buf[m++]).i;
  const int nf = (int) ubuf(buf[m++]).i;
  rel.faces.resize(nf);
  for (int f = 0; f < nf; f++) rel.faces[f].resize((int) ubuf(buf[m++]).i);
  for (auto &f : rel.faces)
    for (int &v : f) v = (int) ubuf(buf[m++]).i;
  std::vector<int> neighbor(nf);
  for (int &t : neighbor) t = (int) ubuf(buf[m++]).i;
  rel.vertices.resize(nv);
  for (auto &v : rel.vertices)
    for (int d = 0; d < 3; d++) v[d] = buf[m++];
  utils::print(fp, "{} {} {}\n", id, nint, ndbl);
  for (const auto &line : body_lines(rel, neighbor)) utils::print(fp, "{}\n", line);
  return m;
}

double BodyBCMCell::radius_body(int ninteger, int ndouble, int *ifile, double *dfile)
{
  bcm::Polyhedron shape;
  std::vector<int> neighbor;
  unpack_shape(ninteger, ndouble, ifile, dfile, shape, neighbor, "in molecule file");
  return bcm::bounding_radius(shape, bcm::mass_properties(shape).centroid);
}

/* ----------------------------------------------------------------------
   compute body/local: one row per vertex, its lab-frame position
------------------------------------------------------------------------- */

int BodyBCMCell::noutrow(int ibonus)
{
  return avec->bonus[ibonus].ivalue[0];
}

int BodyBCMCell::noutcol()
{
  return 3;
}

void BodyBCMCell::output(int ibonus, int m, double *values)
{
  const AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const bcm::Quat q(bonus->quat[0], bonus->quat[1], bonus->quat[2], bonus->quat[3]);
  const double *dv = bonus->dvalue;
  const bcm::Vec3 v = q.normalized() * bcm::Vec3(dv[3 * m], dv[3 * m + 1], dv[3 * m + 2]);
  const double *x = atom->x[bonus->ilocal];
  for (int d = 0; d < 3; d++) values[d] = x[d] + v[d];
}

/* ----------------------------------------------------------------------
   dump image ... body: the cell's edges as cylinders of diameter flag1
   (flag1 <= 0: 2% of the cell's diameter)
------------------------------------------------------------------------- */

int BodyBCMCell::image(int ibonus, double flag1, double /*flag2*/, int *&ivec, double **&darray)
{
  const bcm::Polyhedron lab = lab_shape(ibonus);
  const double width = flag1 > 0.0 ? flag1 : 0.04 * avec->bonus[ibonus].dvalue[3 * lab.vertices.size() + 1];
  int n = 0;
  for (const auto &f : lab.faces)
    for (std::size_t k = 0; k < f.size(); k++) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      if (a > b) continue;    // each edge once: it runs a->b in one face and b->a in the other
      imflag[n] = LINE;
      for (int d = 0; d < 3; d++) {
        imdata[n][d] = lab.vertices[a][d];
        imdata[n][3 + d] = lab.vertices[b][d];
      }
      imdata[n][6] = width;
      n++;
    }
  ivec = imflag;
  darray = imdata;
  return n;
}

/* ----------------------------------------------------------------------
   shape access for the BCM styles
------------------------------------------------------------------------- */

bcm::Polyhedron BodyBCMCell::body_shape(int ibonus) const
{
  const AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const int *iv = bonus->ivalue;
  const double *dv = bonus->dvalue;
  const int nv = iv[0], nf = iv[1];
  bcm::Polyhedron p;
  p.vertices.resize(nv);
  for (int v = 0; v < nv; v++) p.vertices[v] = bcm::Vec3(dv[3 * v], dv[3 * v + 1], dv[3 * v + 2]);
  p.faces.resize(nf);
  int k = 2 + nf;
  for (int f = 0; f < nf; f++) p.faces[f].assign(iv + k, iv + k + iv[2 + f]), k += iv[2 + f];
  return p;
}

bcm::Polyhedron BodyBCMCell::lab_shape(int ibonus) const
{
  const AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const bcm::Quat q(bonus->quat[0], bonus->quat[1], bonus->quat[2], bonus->quat[3]);
  const double *x = atom->x[bonus->ilocal];
  return bcm::transformed(body_shape(ibonus), q, bcm::Vec3(x[0], x[1], x[2]));
}

double BodyBCMCell::volume(int ibonus) const
{
  const AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  return bonus->dvalue[3 * bonus->ivalue[0]];
}

std::vector<int> BodyBCMCell::face_neighbors(int ibonus) const
{
  const AtomVecBody::Bonus *bonus = &avec->bonus[ibonus];
  const int *iv = bonus->ivalue;
  const int nf = iv[1];
  int k = 2 + nf;
  for (int f = 0; f < nf; f++) k += iv[2 + f];
  return std::vector<int>(iv + k, iv + k + nf);
}

BodyBCMCell *BodyBCMCell::of(Atom *atom)
{
  auto *avec = dynamic_cast<AtomVecBody *>(atom->style_match("body"));
  return avec ? dynamic_cast<BodyBCMCell *>(avec->bptr) : nullptr;
}

void BodyBCMCell::check_face_neighbors() const
{
  for (int i = 0; i < atom->nlocal; i++) {
    if (atom->body[i] < 0) continue;
    const tagint me = atom->tag[i];
    const std::vector<int> nb = face_neighbors(atom->body[i]);
    for (std::size_t f = 0; f < nb.size(); f++) {
      const tagint t = nb[f];
      if (t == 0) continue;
      if (t == me) error->one(FLERR, "Cell {}: face {} names the cell itself as its neighbour", me, f + 1);
      if (t > atom->map_tag_max)
        error->one(FLERR, "Cell {}: face {} names neighbour {}, which is no atom (the largest ID is {})", me, f + 1, t,
                   atom->map_tag_max);
      const int j = atom->map(t);
      if (j < 0 || atom->body[j] < 0) continue;    // out of reach: a fragment gone
      const std::vector<int> back = face_neighbors(atom->body[j]);
      if (std::find(back.begin(), back.end(), int(me)) == back.end())
        error->one(FLERR, "Cell {}: face {} names cell {} as its neighbour, but no face of cell {} names cell {}", me,
                   f + 1, t, t, me);
    }
  }
}

void BodyBCMCell::shared_face(int i, int j, int &fi, int &fj) const
{
  // the face of cell `me` whose neighbour ID is `other`, read in place (this runs per bond per step)
  auto face_toward = [this](int me, tagint other) {
    const int *iv = avec->bonus[atom->body[me]].ivalue;
    const int nf = iv[1];
    int k = 2 + nf;
    for (int f = 0; f < nf; f++) k += iv[2 + f];
    for (int f = 0; f < nf; f++)
      if (iv[k + f] == other) return f;
    return -1;
  };
  fi = face_toward(i, atom->tag[j]);
  fj = face_toward(j, atom->tag[i]);
  if (fi < 0 || fj < 0)
    error->one(FLERR, "Bond {}-{}: the cells share no face (their shapes need face neighbour IDs, as "
               "create_grains writes them)", atom->tag[i], atom->tag[j]);
}
