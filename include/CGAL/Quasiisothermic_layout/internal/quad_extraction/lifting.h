// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// From a point of a layout triangle to the point of the surface triangle it stands for.
//
// Affine lifting takes the barycentric coordinates in the layout as the ones on the
// surface. Projective lifting inverts the interpolation of Springborn, Schroeder and
// Pinkall (2008, Sec. 5): with log scale factors u_i (layout lengths
// exp((u_i + u_j)/2) l_ij), a surface point with barycentric coordinates b maps to
// sum_i b_i w_i p_i / sum_i b_i w_i with w_i = exp(-u_i), i.e. the homogeneous corners
// w_i (p_i, 1) are interpolated linearly. With these weights (and only with them) the map
// sends the circumcircle of the surface triangle to the circumcircle of the layout
// triangle; on a shared edge it depends on the two end points only, so the lifted mesh is
// continuous. Its inverse: a layout point with barycentric coordinates beta lifts to b_i
// proportional to beta_i / w_i.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_LIFTING_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_LIFTING_H

#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/consistent_layout.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {
namespace quad_extraction {

/// Barycentric coordinates of `x` in the layout triangle `t`, clamped to the triangle (the
/// points lifted are on it up to round-off).
inline std::array<double, 3> layout_barycentric(const std::array<Uv, 3>& t, const Uv& x)
{
  auto twice_area = [](const Uv& a, const Uv& b, const Uv& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  std::array<double, 3> beta{{twice_area(x, t[1], t[2]), twice_area(t[0], x, t[2]), twice_area(t[0], t[1], x)}};
  double sum = 0;
  for(double& b : beta)
  {
    b = std::max(0.0, b);
    sum += b;
  }
  if(!(sum > 0)) return {{1.0 / 3, 1.0 / 3, 1.0 / 3}};
  for(double& b : beta) b /= sum;
  return beta;
}

/// Surface barycentric coordinates of the layout point with barycentric coordinates
/// `beta`, for the projective interpolation with log scales `u` (N corners).
template <std::size_t N>
std::array<double, N> projective_surface_barycentric(const std::array<double, N>& beta, const std::array<double, N>& u)
{
  const double top = *std::max_element(u.begin(), u.end());
  std::array<double, N> b;
  double sum = 0;
  for(std::size_t i = 0; i < N; ++i)
  {
    b[i] = beta[i] * std::exp(u[i] - top); // beta_i / w_i, up to a common factor
    sum += b[i];
  }
  for(double& x : b) x /= sum;
  return b;
}

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_LIFTING_H
