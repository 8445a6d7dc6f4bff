/* ----------------------------------------------------------------------
   BCM package for LAMMPS: the 3D bonded-cell method.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// fix bcm/nscd: the point set of a step, found at the predicted configuration: contact points
// between cells and with the walls, the points of every intact bond, each with its law and its
// warm start (doc/Howto_bcm.rst, "Contact detection" and "Bonds").

#include "fix_bcm_nscd.h"

#include "atom.h"
#include "bcm_walls.h"
#include "body_bcm_cell.h"
#include "bcm_grain_bonds.h"
#include "bond_bcm.h"
#include "error.h"
#include "fix_bcm_contact_history.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include "core/delassus.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;
using bcm::Mat3;
using bcm::Vec3;

namespace {
constexpr double BOND_DRIFT_GAIN = 0.2;    // fraction of an opened bond face closed per step
}    // namespace

const bcm::ConvexBody &FixBCMNSCD::shape(int i)
{
  if (!shaped[i]) {
    const Mat3 R = qm[i].normalized().toRotationMatrix();
    PlacedFrom &from = placed_from[i];
    if (from.tag == atom->tag[i]) {
      bcm::move_placed(*from.body, R, xm[i], shapes[i]);
    } else {
      // a cell's shape never changes: its faces and edges are built once, in its body frame
      auto it = body_frame.find(atom->tag[i]);
      if (it == body_frame.end())
        it = body_frame.emplace(atom->tag[i], bcm::convex_body(cells->body_shape(atom->body[i]), Vec3::Zero())).first;
      bcm::place(it->second, R, xm[i], shapes[i]);
      from = {atom->tag[i], &it->second};
    }
    shaped[i] = 1;
  }
  return shapes[i];
}

// point c's surface point on body b, in the body frame of cell `own`: where its history is kept
Vec3 FixBCMNSCD::body_point(int own, const bcm::SolverContact &c) const
{
  return qm[own].conjugate() * (xm[c.b] + c.rb - xm[own]);
}

// the warm start of point c (local impulse) from the history of owned cell `own`: the last force
// of the same partner within a tenth of the cell radius
Vec3 FixBCMNSCD::warm_start(int own, tagint other, const bcm::SolverContact &c) const
{
  const double r = atom->radius[own];
  return c.frame * (update->dt * history->find(own, other, body_point(own, c), 0.01 * r * r));
}

void FixBCMNSCD::add_contacts(int a, int b, const bcm::ContactManifold &m, int own, tagint other, double mu)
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
    c.W.setZero();
    c.r = warm_start(own, other, c);
    contacts.push_back(c);
    point_info.push_back({m.points[k].gap, own, other});
  }
}

// the points of an intact bond, at pairs of coincident vertices of the two faces
void FixBCMNSCD::add_bond_points(const bcm::BondFace &face, int own, tagint other, const BondInfo &bi)
{
  const double h = update->dt;
  const bcm::ContactManifold &m = face.points;
  const Mat3 frame = bcm::contact_frame(m.normal);
  const BondBCM::PointLaw law = bond->point_law(bi.type, bi.area, m.npoints, h);
  for (int k = 0; k < m.npoints; k++) {
    bcm::SolverContact c;
    c.a = bi.a;
    c.b = bi.b;
    c.frame = frame;
    c.law = law.law;
    c.bond = int(&bi - bond_info.data());
    const Vec3 &x = m.points[k].x;
    if (law.law == bcm::SolverContact::ELASTIC) {
      // the spring's opening since the faces were glued (doc/Howto_bcm.rst, "Bond stiffness")
      c.ra = x - 0.5 * face.opening[k] - xm[bi.a];
      c.rb = x + 0.5 * face.opening[k] - xm[bi.b];
      c.compliance = law.compliance;
      c.bias = frame * face.opening[k] / h;
    } else {
      const Vec3 half = 0.5 * m.points[k].gap * m.normal;
      c.ra = x - half - xm[bi.a];
      c.rb = x + half - xm[bi.b];
      c.cap_n = law.cap_n;
      c.cap_t = law.cap_t;
      // an opened face closes by a fraction of its gap per step; an overlap is not pushed apart
      c.shift = BOND_DRIFT_GAIN * std::max(0.0, m.points[k].gap) / h;
      c.r = warm_start(own, other, c);
    }
    contacts.push_back(c);
    point_info.push_back({m.points[k].gap, own, other});
  }
}

bool FixBCMNSCD::spheres_apart(int a, int b, double margin) const
{
  const double reach = atom->radius[a] + atom->radius[b] + margin;
  return (xm[b] - xm[a]).squaredNorm() > reach * reach;
}

// the pairs of the neighbor list whose bounding spheres are within the skin and twice the alert
// distance: until the list is rebuilt no cell moves by half the skin, and the predicted
// configuration is less than half a step's approach (below the alert distance) from the cells'
// positions, so no other pair can come within the alert distance (doc/Howto_bcm.rst, "Contact
// detection")
void FixBCMNSCD::select_candidates()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  const double reach = 2.0 * settings.alert + neighbor->skin;
  candidates.clear();
  pair_motion.clear();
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
      if (spheres_apart(a, b, reach)) continue;
      candidates.push_back({a, b, bcm::SeparatingFeature(), -1});
    }
  }
  candidates_stale = false;
}

// b's pose in a's frame at the predicted configuration
void FixBCMNSCD::relative_pose(int a, int b, Vec3 &x, bcm::Quat &q) const
{
  const bcm::Quat qa = qm[a].normalized();
  x = qa.conjugate() * (xm[b] - xm[a]);
  q = qa.conjugate() * qm[b].normalized();
}

// a pair's kept separation bound, its travel brought up to the predicted configuration
bcm::SeparationBound &FixBCMNSCD::moved_bound(const CandidatePair &pair)
{
  PairMotion &last = pair_motion[pair.motion];
  Vec3 x;
  bcm::Quat q;
  relative_pose(pair.a, pair.b, x, q);
  last.bound.travel += bcm::vertex_travel(last.x, last.q, x, q, shapes[pair.b].radius);
  // a's pose in b's frame is the inverse of b's in a's
  const bcm::Quat back = q.conjugate(), last_back = last.q.conjugate();
  last.bound.travel_of_a += bcm::vertex_travel(-(last_back * last.x), last_back, -(back * x), back, shapes[pair.a].radius);
  last.x = x, last.q = q;
  return last.bound;
}

void FixBCMNSCD::detect()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const double alert = settings.alert;
  contacts.clear();
  point_info.clear();
  int npairs = 0;
  bcm::ContactManifold m;
  // the faces and edge pairs that separated pairs at the last step stand while the neighbor list
  // does (Neighbor::ago is 0 when it has just been rebuilt)
  const bool cached = neighbor->ago > 0 && !candidates_stale;
  if (!cached) select_candidates();
  for (auto &pair : candidates) {
    const int a = pair.a, b = pair.b;
    if (spheres_apart(a, b, alert)) continue;
    if (bonded(a, tag[b])) continue;    // an intact bond carries this face
    // exact: a feature that still separates the pair is one the full test would find
    if (cached && bcm::still_separated(shape(a), shape(b), pair.separating, alert)) continue;
    const bcm::ConvexBody &sa = shape(a), &sb = shape(b);
    // a pair's bounds are kept from the first test that finds one on
    bcm::SeparationBound first;
    bcm::SeparationBound &bound = pair.motion >= 0 ? moved_bound(pair) : first;
    const bool in_contact = bcm::collide(sa, sb, alert, m, &pair.separating, &bound);
    total_edges_bounded += bound.edges_used;
    total_faces_bounded += bound.faces_used;
    if (pair.motion < 0 && (first.less_travel < bcm::SeparationBound::NONE || first.other_faces_a < bcm::SeparationBound::NONE ||
                            first.other_faces_b < bcm::SeparationBound::NONE)) {
      pair.motion = int(pair_motion.size());
      pair_motion.push_back({Vec3(), bcm::Quat(), first});
      relative_pose(a, b, pair_motion.back().x, pair_motion.back().q);
    }
    if (!in_contact) continue;
    npairs++;
    add_contacts(a, b, m, a, tag[b], mu_of(type[a], type[b]));
  }

  // cell-wall
  for (std::size_t k = 0; k < walls->size(); k++) {
    Vec3 n;
    double offset;
    walls->plane(k, n, offset);
    for (int i = 0; i < nlocal; i++) {
      if (!(atom->mask[i] & groupbit) || atom->body[i] < 0) continue;
      if (n.dot(xm[i]) - offset > atom->radius[i] + alert) continue;
      if (!bcm::plane_contact(n, offset, shape(i), alert, m)) continue;
      npairs++;
      add_contacts(nall + int(k), i, m, i, -tagint(k + 1), (*walls)[k].mu);
    }
  }
  if (bond) detect_bonds();
  MPI_Allreduce(&npairs, &last_contacts, 1, MPI_INT, MPI_SUM, world);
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

// the intact bonds of every block this rank holds (bcm_grain_bonds.h): points at the corners of
// the shared face; the copies of a block on other ranks are the same
void FixBCMNSCD::detect_bonds()
{
  const tagint *tag = atom->tag;
  const int nall = atom->nlocal + atom->nghost;
  std::vector<char> used(nall, 0);
  for (const auto &c : contacts) {
    if (c.a < nall) used[c.a] = 1;
    used[c.b] = 1;
  }
  const std::vector<BCMGrainBonds::Bond> held = grain_bonds->held(used);
  bond_info.clear();
  bond_info.reserve(held.size());    // add_bond_points keeps pointers into it
  for (const auto &hb : held) {
    const int a = hb.a, b = hb.b;
    if (atom->body[a] < 0 || atom->body[b] < 0) continue;
    // a rigid bond law is solved point by point, once, by the rank that stores the bond
    if (!hb.decided && !bond->elastic(hb.type)) continue;
    // the corners of a bonded face are known from the cells' shapes: found once, never detected
    auto corners = bond_corners.find({tag[a], tag[b]});
    if (corners == bond_corners.end()) {
      int fa, fb;
      cells->shared_face(a, b, fa, fb);
      const bcm::ConvexBody &placed_a = shape(a);    // places a: placed_from[a] is its body frame
      corners = bond_corners
                    .emplace(std::make_pair(tag[a], tag[b]),
                             bcm::bond_corners(placed_a, fa, shape(b), fb, placed_from[a].body))
                    .first;
    }
    const bcm::BondFace face = bcm::bond_face(shape(a), shape(b), corners->second);
    bond_info.push_back({a, b, hb.type, hb.decided, face.area, face.points.normal, face.center});
    // a rigid law's history is kept by an owned cell of the bond
    const int own = a < atom->nlocal ? a : b;
    add_bond_points(face, own, own == a ? tag[b] : tag[a], bond_info.back());
  }
}
