// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The residuals of the S-isothermic conditions on one face or one edge, written once over
// any scalar (double for values, Dual<N> for exact derivatives). Every residual is a
// length divided by the local mean edge length, hence invariant under rigid motions and
// scaling; this is also how the package reports them.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_S_ISOTHERMIC_GEOMETRY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_S_ISOTHERMIC_GEOMETRY_H

#include <CGAL/Quasiisothermic_layout/internal/Dual_number.h>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Mean edge length of the closed polygon p[0], ..., p[n-1].
template <class T>
T mean_edge_length(const Vec3<T>* p, int n)
{
  T sum = norm(p[0] - p[n - 1]);
  for(int i = 1; i < n; ++i) sum = sum + norm(p[i] - p[i - 1]);
  return sum / double(n);
}

/// Paper eq. (7): the signed distance between the diagonal lines (p0,p2) and (p1,p3) of a
/// quad, over its mean edge length.
template <class T>
T quad_diagonal_distance(const Vec3<T>* p)
{
  const Vec3<T> n = cross(p[2] - p[0], p[3] - p[1]);
  return dot(p[1] - p[0], n) / (norm(n) * mean_edge_length(p, 4));
}

/// Six times the volume of the tetrahedron (p0,p1,p2,p3) over 2 h^3, h the mean edge
/// length: on a square it equals `quad_diagonal_distance()`, and it stays smooth when the
/// diagonals become parallel.
template <class T>
T quad_tetrahedron_volume(const Vec3<T>* p)
{
  const T h = mean_edge_length(p, 4);
  return dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0])) / (2.0 * h * h * h);
}

/// Planarity of a polygon with n >= 5 vertices, one residual per vertex k outside a
/// reference triangle (p0, pa, pb) of well-spread corners: the distance of pk to the plane
/// of that triangle over an estimate of the polygon's mean edge length (the triangle's
/// perimeter over n). All of them vanish exactly when the polygon is planar (the triangle
/// being non-degenerate). The stencil is p = {p0, pa, pb, pk}.
template <class T>
T polygon_vertex_plane_distance(const Vec3<T>* p, int n)
{
  const Vec3<T> normal = cross(p[1] - p[0], p[2] - p[0]);
  const T h = (norm(p[1] - p[0]) + norm(p[2] - p[1]) + norm(p[0] - p[2])) / double(n);
  return dot(p[3] - p[0], normal) / (norm(normal) * h);
}

/// Plane fit of a polygon with n vertices: out[i] is the signed distance of p[i] to the
/// plane through the centroid with the Newell normal, over the mean edge length. All of
/// them vanish exactly when the polygon is planar.
template <class T>
void polygon_plane_distances(const Vec3<T>* p, int n, T* out)
{
  Vec3<T> c = p[0];
  for(int i = 1; i < n; ++i) c = c + p[i];
  c = (1.0 / n) * c;
  Vec3<T> normal = cross(p[n - 1] - c, p[0] - c);
  for(int i = 1; i < n; ++i) normal = normal + cross(p[i - 1] - c, p[i] - c);
  const T scale = norm(normal) * mean_edge_length(p, n);
  for(int i = 0; i < n; ++i) out[i] = dot(p[i] - c, normal) / scale;
}

/// Paper eq. (8), the Pitot condition: (l01 + l23 - l12 - l30) over the mean edge length.
/// A convex planar quad has an incircle exactly when it vanishes.
template <class T>
T quad_pitot(const Vec3<T>* p)
{
  const T a = norm(p[1] - p[0]), b = norm(p[2] - p[1]), c = norm(p[3] - p[2]), d = norm(p[0] - p[3]);
  return 4.0 * (a + c - b - d) / (a + b + c + d);
}

/// cot(beta/2) for the angle beta between u and v: the tangent length of an incircle of
/// radius 1 inscribed in that corner.
template <class T>
T half_angle_cotangent(const Vec3<T>& u, const Vec3<T>& v)
{
  using std::sqrt;
  const T lengths = norm(u) * norm(v);
  const T cosine = dot(u, v);
  return sqrt((lengths + cosine) / (lengths - cosine));
}

/// The touching condition at an interior edge (i, j), paper eq. (9) in a well-scaled form.
/// The stencil is p = {i, j, a, b, c, d}: the left face is the cycle (a, i, j, b), the right
/// face the cycle (c, j, i, d); a triangle has a == b (left) or c == d (right).
///
/// In a tangential polygon the tangent length at a corner of angle beta is r cot(beta/2),
/// so the incircle touches the edge at the fraction cot(beta_i/2) / (cot(beta_i/2) +
/// cot(beta_j/2)) of it from i. The residual is the distance between the touching points
/// of the two faces over the mean of the two faces' mean edge lengths; it vanishes exactly
/// when eq. (9) does.
template <class T>
T touching_point_distance(const Vec3<T>* p, bool left_is_triangle, bool right_is_triangle)
{
  const Vec3<T>&i = p[0], &j = p[1], &a = p[2], &b = p[3], &c = p[4], &d = p[5];
  const Vec3<T> e = j - i, minus_e = i - j;
  const T left_i = half_angle_cotangent(e, a - i), left_j = half_angle_cotangent(minus_e, b - j);
  const T right_i = half_angle_cotangent(e, d - i), right_j = half_angle_cotangent(minus_e, c - j);
  const T left_fraction = left_i / (left_i + left_j);
  const T right_fraction = right_i / (right_i + right_j);
  const T length = norm(e);
  const T left_mean = left_is_triangle ? (length + norm(b - j) + norm(i - b)) / 3.0
                                       : (length + norm(b - j) + norm(a - b) + norm(i - a)) / 4.0;
  const T right_mean = right_is_triangle ? (length + norm(c - j) + norm(i - c)) / 3.0
                                         : (length + norm(c - j) + norm(d - c) + norm(i - d)) / 4.0;
  return (left_fraction - right_fraction) * length / (0.5 * (left_mean + right_mean));
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_S_ISOTHERMIC_GEOMETRY_H
