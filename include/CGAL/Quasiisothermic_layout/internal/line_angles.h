// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Angles of lines (directions without sign), which live modulo pi.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_ANGLES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_ANGLES_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <CGAL/number_utils.h>

#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// The representative of `a` modulo pi in (-pi/2, pi/2].
inline double wrap_to_half_pi(double a)
{
  a = std::fmod(a, pi);
  if(a > pi / 2) a -= pi;
  else if(a <= -pi / 2) a += pi;
  return a;
}

/// The angle in (-pi/2, pi/2] of the line through the vector whose components along the
/// v and u axes are `along_v` and `along_u`: tan(angle) = along_u / along_v.
inline double line_angle(double along_u, double along_v)
{
  return wrap_to_half_pi(std::atan2(along_u, along_v));
}

/// The unsigned difference of two line angles, in [0, pi/2].
inline double line_angle_distance(double a, double b) { return std::abs(wrap_to_half_pi(a - b)); }

/// The mean of two lines, taken on the doubled angle so that a and a + pi are the same.
inline double mean_line_angle(double a, double b)
{
  return wrap_to_half_pi(0.5 * std::atan2(std::sin(2 * a) + std::sin(2 * b), std::cos(2 * a) + std::cos(2 * b)));
}

template <class Vector_3>
Vector_3 unit(const Vector_3& v)
{
  const double n = std::sqrt(CGAL::to_double(v.squared_length()));
  return n > 0 ? v / n : v;
}

/// The component of `v` orthogonal to the unit vector `n`, normalised.
template <class Vector_3>
Vector_3 project_to_plane(const Vector_3& v, const Vector_3& n)
{
  return unit(v - (v * n) * n);
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_ANGLES_H
