#include "core/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace bcm {

MassProperties mass_properties(const Polyhedron &p)
{
  MassProperties mp;
  if (p.vertices.empty()) return mp;
  // reference point on the body keeps the terms small (round-off scales with |x - ref|)
  const Vec3 ref = p.vertices[0];
  double vol = 0.0;
  Vec3 first = Vec3::Zero();     // integral of x dV
  Mat3 second = Mat3::Zero();    // integral of x x^T dV
  for (const auto &face : p.faces) {
    const Vec3 a = p.vertices[face[0]] - ref;
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      const Vec3 b = p.vertices[face[k]] - ref;
      const Vec3 c = p.vertices[face[k + 1]] - ref;
      const double v = a.dot(b.cross(c)) / 6.0;    // tetrahedron (ref, a, b, c)
      const Vec3 s = a + b + c;                    // + ref vertex at the origin
      vol += v;
      first += v * s / 4.0;
      // integral of x x^T over a tetrahedron with one vertex at the origin:
      // V/20 (sum_i p_i p_i^T + s s^T)
      second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  mp.volume = vol;
  if (vol == 0.0) return mp;
  const Vec3 c = first / vol;
  const Mat3 cov = second - vol * c * c.transpose();    // about the centroid
  mp.centroid = ref + c;
  mp.inertia = cov.trace() * Mat3::Identity() - cov;
  mp.inertia = 0.5 * (mp.inertia + mp.inertia.transpose());
  return mp;
}

PrincipalAxes principal_axes(const Mat3 &inertia)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (inertia + inertia.transpose()));
  Mat3 axes = es.eigenvectors();    // columns, moments ascending
  for (int k = 0; k < 2; ++k) {
    Eigen::Index imax;
    axes.col(k).cwiseAbs().maxCoeff(&imax);
    if (axes(imax, k) < 0.0) axes.col(k) = -axes.col(k);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
  PrincipalAxes pa;
  pa.moments = es.eigenvalues();
  pa.rotation = Quat(axes).normalized();
  if (pa.rotation.w() < 0.0) pa.rotation.coeffs() = -pa.rotation.coeffs();
  return pa;
}

}    // namespace bcm
