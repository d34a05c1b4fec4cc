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

#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/lobachevsky.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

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
///
/// The two smaller angles come from the half-angle formula; the largest is pi minus
/// them, so that the three angles add up to pi up to one rounding. (Three independent
/// arctangents add up to pi only up to a few roundings each, with a bias that a sum over
/// a million triangles turns into an angle sum error of 1e-10.)
inline bool triangle_angles_from_lengths(const std::array<double, 3>& l, std::array<double, 3>& angle,
                                         std::array<double, 3>& cot)
{
  const double pi = internal::pi;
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
  const double ty = std::sqrt(A * C / (P * B)), tz = std::sqrt(A * B / (P * C));
  const double ay = 2 * std::atan(ty), az = 2 * std::atan(tz);
  angle[iy] = ay;
  angle[iz] = az;
  angle[ix] = (pi - ay) - az; // the largest angle: at least pi/3, so no cancellation
  cot[iy] = (1 - ty * ty) / (2 * ty);
  cot[iz] = (1 - tz * tz) / (2 * tz);
  // cot(a_x) = cot(pi - a_y - a_z) = (1 - cot a_y cot a_z) / (cot a_y + cot a_z), with
  // cot a_y + cot a_z > 0 since a_y + a_z < pi.
  cot[ix] = (1 - cot[iy] * cot[iz]) / (cot[iy] + cot[iz]);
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

/// Calls `f(b)` for every block `b` in [0, blocks), in parallel when TBB is available.
template <class Function>
void for_each_conformal_block(std::size_t blocks, const Function& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  if(blocks > 1)
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for(std::size_t b = r.begin(); b != r.end(); ++b) f(b);
    });
    return;
  }
#endif
  for(std::size_t b = 0; b < blocks; ++b) f(b);
}

/// The energy over arrays: `corner_vertex[f][k]` and `side_edge[f][k]` as in an
/// `Indexed_triangle_mesh` (side k runs from corner k + 2 to corner k), and the log lengths
/// of the edges.
///
/// An evaluation computes the angles and cotangents per corner in blocks of faces (in
/// parallel with TBB), then gathers the angle sums per vertex and the weights per edge.
/// Every sum is taken in an order that depends only on the mesh, so the results are the
/// same bit for bit with any number of threads. The work arrays are members: one object
/// serves one evaluation at a time.
class Conformal_energy
{
public:
  Conformal_energy(const std::vector<std::array<int, 3>>& corner_vertex, const std::vector<std::array<int, 3>>& side_edge,
                   std::vector<double> log_length, std::vector<double> target_angle_sum)
    : corner_vertex_(corner_vertex), side_edge_(side_edge), log_length_(std::move(log_length)),
      target_(std::move(target_angle_sum))
  {
    // Corners around each vertex (compressed rows) and the (one or two) corners opposite
    // each edge.
    const std::size_t n = target_.size(), faces = corner_vertex_.size();
    vertex_corner_start_.assign(n + 1, 0);
    for(const auto& cv : corner_vertex_)
      for(int k = 0; k < 3; ++k) ++vertex_corner_start_[std::size_t(cv[k]) + 1];
    for(std::size_t i = 0; i < n; ++i) vertex_corner_start_[i + 1] += vertex_corner_start_[i];
    vertex_corners_.resize(3 * faces);
    std::vector<int> fill(vertex_corner_start_.begin(), vertex_corner_start_.end() - 1);
    edge_corners_.assign(log_length_.size(), {-1, -1});
    for(std::size_t f = 0; f < faces; ++f)
      for(int k = 0; k < 3; ++k)
      {
        const int c = int(3 * f) + k;
        vertex_corners_[std::size_t(fill[std::size_t(corner_vertex_[f][k])]++)] = c;
        auto& ec = edge_corners_[std::size_t(edge_opposite(f, k))];
        (ec[0] < 0 ? ec[0] : ec[1]) = c;
      }
  }

  std::size_t number_of_vertices() const { return target_.size(); }
  std::size_t number_of_edges() const { return log_length_.size(); }
  const std::vector<double>& target_angle_sums() const { return target_; }

  /// Subtracts `c` from every target angle sum. It is applied to the small difference
  /// between a target and an angle sum, so that a correction far below the rounding unit
  /// of the targets themselves (e.g. 1e-16 to make them satisfy Gauss-Bonnet) is not lost.
  void set_target_correction(double c) { target_correction_ = c; }
  double target_correction() const { return target_correction_; }

  /// The new log lengths x_k and angles of face f at u.
  void face_angles(std::size_t f, const std::vector<double>& u, std::array<double, 3>& x,
                   std::array<double, 3>& angle, std::array<double, 3>& cot) const
  {
    const auto& cv = corner_vertex_[f];
    for(int k = 0; k < 3; ++k)
      x[k] = log_length_[edge_opposite(f, k)] + 0.5 * (u[cv[(k + 1) % 3]] + u[cv[(k + 2) % 3]]);
    const double m = std::max(x[0], std::max(x[1], x[2]));
    const std::array<double, 3> l{std::exp(x[0] - m), std::exp(x[1] - m), std::exp(x[2] - m)};
    triangle_angles_from_lengths(l, angle, cot);
  }

  /// Energy, gradient and (when `weights`) the cotangent weights at u.
  void evaluate(const std::vector<double>& u, Conformal_evaluation& out, bool weights) const
  {
    const double pi = internal::pi;
    const std::size_t n = target_.size(), faces = corner_vertex_.size();
    corner_angle_.resize(3 * faces);
    if(weights) corner_half_cot_.resize(3 * faces);
    const std::size_t blocks = (faces + block_size - 1) / block_size;
    block_energy_.assign(blocks, 0.0);
    block_magnitude_.assign(blocks, 0.0);
    block_degenerate_.assign(blocks, 0);

    for_each_conformal_block(blocks, [&](std::size_t b) {
      double energy = 0, magnitude = 0;
      std::size_t degenerate = 0;
      std::array<double, 3> x, angle, cot;
      const std::size_t end = std::min(faces, (b + 1) * block_size);
      for(std::size_t f = b * block_size; f < end; ++f)
      {
        face_angles(f, u, x, angle, cot);
        if(angle[0] == 0 || angle[1] == 0 || angle[2] == 0) ++degenerate;
        const auto& cv = corner_vertex_[f];
        double F = 0;
        for(int k = 0; k < 3; ++k)
        {
          F += angle[k] * x[k] + lobachevsky(angle[k]);
          corner_angle_[3 * f + k] = angle[k];
          if(weights) corner_half_cot_[3 * f + k] = 0.5 * cot[k];
        }
        const double corner_terms = pi * (u[cv[0]] + u[cv[1]] + u[cv[2]]);
        energy += 2 * F - corner_terms;
        magnitude += std::abs(2 * F) + std::abs(corner_terms);
      }
      block_energy_[b] = energy;
      block_magnitude_[b] = magnitude;
      block_degenerate_[b] = degenerate;
    });

    out.gradient.resize(n);
    for_each_conformal_block((n + block_size - 1) / block_size, [&](std::size_t b) {
      const std::size_t end = std::min(n, (b + 1) * block_size);
      for(std::size_t i = b * block_size; i < end; ++i)
      {
        double sum = 0;
        for(int c = vertex_corner_start_[i]; c < vertex_corner_start_[i + 1]; ++c) sum += corner_angle_[vertex_corners_[c]];
        out.gradient[i] = (target_[i] - sum) - target_correction_;
      }
    });
    if(weights)
    {
      const std::size_t ne = log_length_.size();
      out.edge_weight.resize(ne);
      for_each_conformal_block((ne + block_size - 1) / block_size, [&](std::size_t b) {
        const std::size_t end = std::min(ne, (b + 1) * block_size);
        for(std::size_t e = b * block_size; e < end; ++e)
        {
          const auto& ec = edge_corners_[e];
          out.edge_weight[e] = (ec[0] < 0 ? 0.0 : corner_half_cot_[ec[0]]) + (ec[1] < 0 ? 0.0 : corner_half_cot_[ec[1]]);
        }
      });
    }

    double energy = 0, magnitude = 0;
    out.degenerate_triangles = 0;
    for(std::size_t b = 0; b < blocks; ++b)
    {
      energy += block_energy_[b];
      magnitude += block_magnitude_[b];
      out.degenerate_triangles += block_degenerate_[b];
    }
    for(std::size_t i = 0; i < n; ++i)
    {
      energy += target_[i] * u[i] - target_correction_ * u[i];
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

  /// Bounds on the round-off of the angle sum errors that `evaluate` computes at u, per
  /// vertex (radians). The new log lengths carry an absolute error of about
  /// eps (|log l| + |u_i| + |u_j|), which the angles pass on multiplied by their
  /// derivatives (cotangent weights); the angle formulas and the sum over the corners add
  /// a few roundings of pi each.
  std::vector<double> angle_error_round_off_bounds(const std::vector<double>& u) const
  {
    const double eps = std::numeric_limits<double>::epsilon(), pi = internal::pi;
    const std::size_t n = target_.size(), faces = corner_vertex_.size();
    std::vector<double> face_bound(faces), bound(n);
    for_each_conformal_block((faces + block_size - 1) / block_size, [&](std::size_t b) {
      std::array<double, 3> x, angle, cot;
      const std::size_t end = std::min(faces, (b + 1) * block_size);
      for(std::size_t f = b * block_size; f < end; ++f)
      {
        face_angles(f, u, x, angle, cot);
        double size = 1, sensitivity = 0;
        for(int k = 0; k < 3; ++k)
        {
          size = std::max(size, std::abs(log_length_[edge_opposite(f, k)]) + 2 * std::abs(u[corner_vertex_[f][k]]));
          sensitivity += std::abs(cot[k]);
        }
        face_bound[f] = eps * (8 * pi + 2 * size * sensitivity);
      }
    });
    for(std::size_t i = 0; i < n; ++i)
    {
      double b = 2 * eps * std::abs(target_[i]);
      for(int c = vertex_corner_start_[i]; c < vertex_corner_start_[i + 1]; ++c) b += face_bound[std::size_t(vertex_corners_[c] / 3)];
      bound[i] = b;
    }
    return bound;
  }

private:
  static constexpr std::size_t block_size = 4096;

  // The edge opposite corner k of face f: its side k + 2.
  std::size_t edge_opposite(std::size_t f, int k) const { return std::size_t(side_edge_[f][std::size_t((k + 2) % 3)]); }

  const std::vector<std::array<int, 3>>& corner_vertex_;
  const std::vector<std::array<int, 3>>& side_edge_;
  std::vector<double> log_length_;
  std::vector<double> target_;
  double target_correction_ = 0;
  std::vector<int> vertex_corner_start_, vertex_corners_;
  std::vector<std::array<int, 2>> edge_corners_;
  // Work space of `evaluate`, kept between calls.
  mutable std::vector<double> corner_angle_, corner_half_cot_, block_energy_, block_magnitude_;
  mutable std::vector<std::size_t> block_degenerate_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONFORMAL_ENERGY_H
