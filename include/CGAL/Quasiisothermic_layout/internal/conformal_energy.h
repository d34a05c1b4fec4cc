// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The convex energy of discrete conformal equivalence (Springborn, Schroeder, Pinkall
// 2008), its gradient (angle sum errors) and its Hessian (the cotangent Laplacian of the
// new metric), over an indexed triangle mesh.
//
// With log scale factors u and original lengths l, the new lengths are
// l~_ij = exp((u_i + u_j) / 2) l_ij. Per triangle with log lengths x_k (x_k opposite
// corner k) and angles a_k, F(x) = sum_k a_k x_k + L(a_k) (L: Lobachevsky) has
// dF/dx_k = a_k, so that
//   E(u) = sum_T [2 F_T(x(u)) - pi (u_a + u_b + u_c)] + sum_i Theta_i u_i
// has the gradient dE/du_i = Theta_i - (sum of the triangle angles at i). A triangle
// whose lengths violate the triangle inequality gets the angles (pi, 0, 0); F stays C1
// and convex there, and its Hessian contribution vanishes.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONFORMAL_ENERGY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONFORMAL_ENERGY_H

#include <CGAL/Quasiisothermic_layout/internal/lobachevsky.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Angles and cotangents of a triangle from its side lengths `l` (l[k] opposite corner
/// k). A violated triangle inequality gives (pi, 0, 0) with zero cotangent weights.
/// Returns false for such a degenerate triangle.
inline bool triangle_angles_from_lengths(const std::array<double, 3>& l, std::array<double, 3>& angle,
                                         std::array<double, 3>& cot)
{
  const double pi = 3.14159265358979323846;
  // Sort x >= y >= z and form Kahan's accurately rounded factors of Heron's formula:
  // P = x+y+z, A = -x+y+z, B = x-y+z, C = x+y-z.
  int ix = 0, iy = 1, iz = 2;
  if(l[ix] < l[iy]) std::swap(ix, iy);
  if(l[iy] < l[iz]) std::swap(iy, iz);
  if(l[ix] < l[iy]) std::swap(ix, iy);
  const double x = l[ix], y = l[iy], z = l[iz];
  const double A = z - (x - y);
  if(!(A > 0))
  {
    angle = {0, 0, 0};
    angle[ix] = pi;
    cot = {0, 0, 0};
    return false;
  }
  const double P = x + (y + z), B = z + (x - y), C = x + (y - z);
  // Half-angle formula: tan(a/2) = sqrt((s-b)(s-c) / (s (s-a))).
  const double t[3] = {std::sqrt(B * C / (P * A)), std::sqrt(A * C / (P * B)), std::sqrt(A * B / (P * C))};
  const int index[3] = {ix, iy, iz};
  for(int k = 0; k < 3; ++k)
  {
    angle[index[k]] = 2 * std::atan(t[k]);
    cot[index[k]] = (1 - t[k] * t[k]) / (2 * t[k]);
  }
  return true;
}

/// Everything the Newton solver needs at one point u.
struct Conformal_evaluation
{
  double energy = 0;
  double energy_magnitude = 0;   // sum of the absolute values of the summed terms
  std::vector<double> gradient;  // Theta_i - angle sum at i
  std::vector<double> edge_weight; // cotangent weight w_ij = (cot + cot) / 2
  std::size_t degenerate_triangles = 0;
};

/// The energy over arrays: `corner_vertex[f][k]`, `opposite_edge[f][k]` and the log
/// lengths of the edges.
class Conformal_energy
{
public:
  Conformal_energy(const std::vector<std::array<int, 3>>& corner_vertex,
                   const std::vector<std::array<int, 3>>& opposite_edge, std::vector<double> log_length,
                   std::vector<double> target_angle_sum)
    : corner_vertex_(corner_vertex), opposite_edge_(opposite_edge), log_length_(std::move(log_length)),
      target_(std::move(target_angle_sum))
  {}

  std::size_t number_of_vertices() const { return target_.size(); }
  std::size_t number_of_edges() const { return log_length_.size(); }
  const std::vector<double>& target_angle_sums() const { return target_; }

  /// The new log lengths x_k and angles of face f at u.
  void face_angles(std::size_t f, const std::vector<double>& u, std::array<double, 3>& x,
                   std::array<double, 3>& angle, std::array<double, 3>& cot) const
  {
    const auto& cv = corner_vertex_[f];
    const auto& oe = opposite_edge_[f];
    for(int k = 0; k < 3; ++k)
      x[k] = log_length_[oe[k]] + 0.5 * (u[cv[(k + 1) % 3]] + u[cv[(k + 2) % 3]]);
    const double m = std::max(x[0], std::max(x[1], x[2]));
    const std::array<double, 3> l{std::exp(x[0] - m), std::exp(x[1] - m), std::exp(x[2] - m)};
    triangle_angles_from_lengths(l, angle, cot);
  }

  /// Energy, gradient and (when `weights`) the cotangent weights at u.
  void evaluate(const std::vector<double>& u, Conformal_evaluation& out, bool weights) const
  {
    const double pi = 3.14159265358979323846;
    const std::size_t n = target_.size();
    out.gradient.assign(target_.begin(), target_.end());
    if(weights) out.edge_weight.assign(log_length_.size(), 0.0);
    out.degenerate_triangles = 0;
    double energy = 0, magnitude = 0;
    std::array<double, 3> x, angle, cot;
    for(std::size_t f = 0; f < corner_vertex_.size(); ++f)
    {
      face_angles(f, u, x, angle, cot);
      if(angle[0] == 0 || angle[1] == 0 || angle[2] == 0) ++out.degenerate_triangles;
      const auto& cv = corner_vertex_[f];
      double F = 0;
      for(int k = 0; k < 3; ++k)
      {
        F += angle[k] * x[k] + lobachevsky(angle[k]);
        out.gradient[cv[k]] -= angle[k];
        if(weights) out.edge_weight[opposite_edge_[f][k]] += 0.5 * cot[k];
      }
      const double corner_terms = pi * (u[cv[0]] + u[cv[1]] + u[cv[2]]);
      energy += 2 * F - corner_terms;
      magnitude += std::abs(2 * F) + std::abs(corner_terms);
    }
    for(std::size_t i = 0; i < n; ++i)
    {
      energy += target_[i] * u[i];
      magnitude += std::abs(target_[i] * u[i]);
    }
    out.energy = energy;
    out.energy_magnitude = magnitude;
  }

  double energy(const std::vector<double>& u) const
  {
    Conformal_evaluation e;
    evaluate(u, e, false);
    return e.energy;
  }

private:
  const std::vector<std::array<int, 3>>& corner_vertex_;
  const std::vector<std::array<int, 3>>& opposite_edge_;
  std::vector<double> log_length_;
  std::vector<double> target_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONFORMAL_ENERGY_H
