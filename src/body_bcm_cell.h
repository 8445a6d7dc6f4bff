/* -*- c++ -*- ----------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef BODY_CLASS
// clang-format off
BodyStyle(bcm/cell,BodyBCMCell);
// clang-format on
#else

#ifndef LMP_BODY_BCM_CELL_H
#define LMP_BODY_BCM_CELL_H

#include "body.h"
#include "core/polyhedron.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// One rigid convex polyhedral cell (a potential fragment of a grain).
// Bonus storage of one cell:
//   ivalue = {nv, nf, nfv[0..nf-1], vertex ids of face 0, face 1, ... (0-based, CCW from outside),
//             per face the atom ID of the cell across it (0: grain surface)}
//   dvalue = {3*nv vertex coords in the principal body frame about the centroid, volume, radius}
class BodyBCMCell : public Body {
 public:
  BodyBCMCell(class LAMMPS *, int, char **);
  ~BodyBCMCell() override;

  int pack_border_body(struct AtomVecBody::Bonus *, double *) override;
  int unpack_border_body(struct AtomVecBody::Bonus *, double *) override;
  void data_body(int, int, int, int *, double *) override;
  int pack_data_body(tagint, int, double *) override;
  int write_data_body(FILE *, double *) override;
  double radius_body(int, int, int *, double *) override;

  int noutrow(int) override;
  int noutcol() override;
  void output(int, int, double *) override;
  int image(int, double, double, int *&, double **&) override;

  // --- access for the BCM commands, fixes and computes ---
  // the bcm/cell body style of the atom style, or nullptr
  static BodyBCMCell *of(class Atom *atom);
  int max_vertices() const { return nvmax; }
  bcm::Polyhedron body_shape(int ibonus) const;    // body frame, centroid at origin
  bcm::Polyhedron lab_shape(int ibonus) const;     // lab frame, at the atom's position
  double volume(int ibonus) const;
  std::vector<int> face_neighbors(int ibonus) const;    // per face: atom ID across it, 0 if none
  // the faces of cells i and j (local indices, bonded) that name each other by their neighbour
  // IDs; Error::one if there are none
  void shared_face(int i, int j, int &fi, int &fj) const;
  // the owned cells' face neighbour IDs name atoms, never the cell itself, and every neighbour
  // within reach names the cell back (Error::one otherwise)
  void check_face_neighbors() const;
  // give atom ilocal (a body atom without a shape yet) the shape `lab` (lab frame) of density
  // `rho` and per face the ID of the cell across it (0: none): sets x to the centroid, rmass,
  // radius, quat and principal inertia
  void assign_shape(int ilocal, const bcm::Polyhedron &lab, const std::vector<tagint> &neighbor, double rho);

 private:
  int nvmax;       // most vertices a cell may have (sizes the communication buffers)
  int *imflag;
  double **imdata;
  std::string store_shape(int ibonus, const bcm::Polyhedron &lab_relative, const std::vector<int> &neighbor,
                          double mass);
  void unpack_shape(int ninteger, int ndouble, const int *ifile, const double *dfile, bcm::Polyhedron &shape,
                    std::vector<int> &neighbor, const char *where) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
