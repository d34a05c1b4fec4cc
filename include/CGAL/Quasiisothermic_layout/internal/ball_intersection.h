// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Exact measures of the part of a segment and of a triangle inside a Euclidean ball:
// what the normal-cycle estimator integrates over.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_BALL_INTERSECTION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_BALL_INTERSECTION_H

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Length of the part of the segment [a, b] inside the ball of `radius` around `centre`.
inline double segment_length_in_ball(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& centre,
                                     double radius)
{
  const Eigen::Vector3d d = b - a, f = a - centre;
  const double dd = d.squaredNorm();
  if(dd == 0) return 0;
  // |f + t d|^2 = r^2
  const double half_b = f.dot(d), c = f.squaredNorm() - radius * radius;
  const double discriminant = half_b * half_b - dd * c;
  if(discriminant <= 0) return 0;
  const double root = std::sqrt(discriminant);
  const double t0 = std::max(0.0, (-half_b - root) / dd), t1 = std::min(1.0, (-half_b + root) / dd);
  return t1 > t0 ? (t1 - t0) * std::sqrt(dd) : 0;
}

/// Signed area of the intersection of the disk of `radius` around the origin with the
/// triangle (origin, a, b).
inline double disk_wedge_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius)
{
  auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - p.y() * q.x(); };
  auto sector = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return 0.5 * radius * radius * std::atan2(cross(p, q), p.dot(q));
  };
  const Eigen::Vector2d d = b - a;
  const double dd = d.squaredNorm();
  if(dd == 0) return 0;
  const double half_b = a.dot(d), c = a.squaredNorm() - radius * radius;
  const double discriminant = half_b * half_b - dd * c;
  if(discriminant <= 0) return sector(a, b);
  const double root = std::sqrt(discriminant);
  const double t0 = (-half_b - root) / dd, t1 = (-half_b + root) / dd;
  if(t1 <= 0 || t0 >= 1) return sector(a, b);
  const Eigen::Vector2d p0 = a + std::max(t0, 0.0) * d, p1 = a + std::min(t1, 1.0) * d;
  return sector(a, p0) + 0.5 * cross(p0, p1) + sector(p1, b);
}

/// Area of the part of the triangle (a, b, c) inside the ball of `radius` around `centre`.
inline double triangle_area_in_ball(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& centre, double radius)
{
  const double r2 = radius * radius;
  const Eigen::Vector3d area_normal = (b - a).cross(c - a);
  const double twice_area = area_normal.norm();
  if(twice_area == 0) return 0;
  if((a - centre).squaredNorm() <= r2 && (b - centre).squaredNorm() <= r2 && (c - centre).squaredNorm() <= r2)
    return 0.5 * twice_area; // a ball is convex
  const Eigen::Vector3d n = area_normal / twice_area;
  const double distance = (centre - a).dot(n);
  if(distance * distance >= r2) return 0;
  const double disk_radius = std::sqrt(r2 - distance * distance);
  const Eigen::Vector3d q = centre - distance * n;
  const Eigen::Vector3d u = (b - a).normalized(), w = n.cross(u);
  auto planar = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d((p - q).dot(u), (p - q).dot(w)); };
  const Eigen::Vector2d pa = planar(a), pb = planar(b), pc = planar(c);
  return std::abs(disk_wedge_area(pa, pb, disk_radius) + disk_wedge_area(pb, pc, disk_radius) +
                  disk_wedge_area(pc, pa, disk_radius));
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_BALL_INTERSECTION_H
