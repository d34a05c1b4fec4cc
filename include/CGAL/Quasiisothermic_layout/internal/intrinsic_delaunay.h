// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Discrete conformal maps on an intrinsic triangulation kept Delaunay by Ptolemy flips
// (Gillespie, Springborn, Crane 2021; Campen, Capouellez, Shen, Zhu, Zorin 2021). With a
// fixed triangulation the conformal metric with prescribed angles may not exist: the
// solver then ends with triangles that violate the triangle inequality (angles pi, 0, 0),
// and no layout of those lengths closes up. Flipping every non-Delaunay edge of the current
// metric, with the new edge length given by Ptolemy's relation, keeps a metric in the same
// discrete conformal class on a changing triangulation of the same vertices; the energy of
// SSP 2008 written with the edge terms -pi x_k stays convex and continuous across the flips.
//
// The triangulation is stored like an Indexed_triangle_mesh: corner k of face f is the
// target of halfedge 3f+k (its side k), which runs from corner k+2 to corner k. Edges of the
// cut graph and of the boundary are never flipped, so the cut mesh keeps its boundary, and
// every fan of corners between such edges (a wedge) is the same set of directions in the
// input triangulation and in the flipped one: a corner of the input takes the position of
// its wedge in the layout of the flipped triangulation.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INTRINSIC_DELAUNAY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INTRINSIC_DELAUNAY_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/lobachevsky.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// A triangulation of the vertices of a mesh with its own edges and the log lengths of the
/// input metric on them (u = 0); `fixed` edges (boundary, cut) are never flipped.
struct Intrinsic_triangulation
{
  std::vector<std::array<int, 3>> corner_vertex;  // corner k of face f
  std::vector<std::array<int, 3>> halfedge_edge;  // edge of halfedge 3f+k
  std::vector<std::array<int, 2>> edge_halfedges; // its halfedges, -1 on the border side
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<double> log_length;                 // of the input metric
  std::vector<char> fixed;
  std::size_t flips = 0;

  std::size_t number_of_vertices = 0;
  std::size_t number_of_faces() const { return corner_vertex.size(); }
  std::size_t number_of_edges() const { return log_length.size(); }

  /// The triangulation of `mesh`, with the input log lengths and the edges that must stay.
  Intrinsic_triangulation(const Indexed_triangle_mesh& mesh, std::vector<double> input_log_length,
                          const std::vector<char>& keep)
    : corner_vertex(mesh.corner_vertex), halfedge_edge(mesh.side_edge), log_length(std::move(input_log_length)),
      number_of_vertices(mesh.number_of_vertices())
  {
    const std::size_t nf = mesh.number_of_faces(), ne = mesh.number_of_edges();
    edge_halfedges.assign(ne, {-1, -1});
    edge_vertices.assign(ne, {-1, -1});
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        attach(int(3 * f) + k);
        edge_vertices[halfedge_edge[f][k]] = {corner_vertex[f][(k + 2) % 3], corner_vertex[f][k]};
      }
    fixed.assign(ne, 0);
    for(std::size_t e = 0; e < ne; ++e)
      fixed[e] = (edge_halfedges[e][1] < 0 || (e < keep.size() && keep[e])) ? 1 : 0;
  }

  int face_of(int h) const { return h / 3; }
  int position_of(int h) const { return h % 3; }
  int edge_of(int h) const { return halfedge_edge[h / 3][h % 3]; }
  int target_of(int h) const { return corner_vertex[h / 3][h % 3]; }
  int twin(int h) const
  {
    const auto& p = edge_halfedges[edge_of(h)];
    return p[0] == h ? p[1] : p[0];
  }

  /// The log length of edge e in the metric scaled by u.
  double scaled_log_length(int e, const std::vector<double>& u) const
  {
    return log_length[e] + 0.5 * (u[edge_vertices[e][0]] + u[edge_vertices[e][1]]);
  }

  /// The scaled log lengths x[k] opposite the corners of face f, its angles and cotangents.
  /// Returns false for a triangle that violates the triangle inequality.
  bool face_angles(std::size_t f, const std::vector<double>& u, std::array<double, 3>& x, std::array<double, 3>& angle,
                   std::array<double, 3>& cot) const
  {
    for(int k = 0; k < 3; ++k) x[k] = scaled_log_length(halfedge_edge[f][(k + 2) % 3], u);
    const double m = std::max(x[0], std::max(x[1], x[2]));
    const std::array<double, 3> l{std::exp(x[0] - m), std::exp(x[1] - m), std::exp(x[2] - m)};
    return triangle_angles_from_lengths(l, angle, cot);
  }

  double angle_opposite(int h, const std::vector<double>& u) const
  {
    std::array<double, 3> x, angle, cot;
    face_angles(std::size_t(face_of(h)), u, x, angle, cot);
    return angle[(position_of(h) + 1) % 3];
  }

  /// Flips every edge that is not Delaunay in the metric scaled by u (the two angles
  /// opposite it add up to more than pi), with Ptolemy lengths, until none is left.
  /// Returns the number of flips; throws when they do not end within a generous bound.
  std::size_t make_delaunay(const std::vector<double>& u)
  {
    return make_delaunay(u, [](int) {}, false);
  }

  /// The same, calling `on_flip(e)` after every flip of an edge e. With `keep_metric`, the
  /// new edge gets its length in the flat quad of the two triangles (the law of cosines in
  /// the metric scaled by u), so that the metric, every angle sum included, stays the same.
  template <class OnFlip>
  std::size_t make_delaunay(const std::vector<double>& u, const OnFlip& on_flip, bool keep_metric)
  {
    const double pi = internal::pi;
    std::vector<char> queued(number_of_edges(), 1);
    std::deque<int> queue;
    for(std::size_t e = 0; e < number_of_edges(); ++e) queue.push_back(int(e));
    std::size_t count = 0;
    const std::size_t limit = 1000 * (number_of_edges() + 10);
    while(!queue.empty())
    {
      const int e = queue.front();
      queue.pop_front();
      queued[e] = 0;
      if(fixed[e]) continue;
      const int h = edge_halfedges[e][0], t = edge_halfedges[e][1];
      if(face_of(h) == face_of(t)) continue;
      if(!(angle_opposite(h, u) + angle_opposite(t, u) > pi * (1 + 1e-12))) continue;
      if(++count > limit)
        throw std::runtime_error("the intrinsic Delaunay flips do not end (" + std::to_string(count) + " flips)");
      if(keep_metric) flip(e, quad_diagonal_log_length(e, u));
      else flip(e);
      on_flip(e);
      for(int g : {h, t})
      {
        const int f = face_of(g);
        for(int k = 0; k < 3; ++k)
        {
          const int d = halfedge_edge[f][k];
          if(d != e && !queued[d])
          {
            queued[d] = 1;
            queue.push_back(d);
          }
        }
      }
    }
    flips += count;
    return count;
  }

  /// Flips edge e: faces (a, b, c) and (b, a, d) become (a, d, c) and (d, b, c); the new
  /// edge c-d gets the Ptolemy length |cd| = (|ad| |bc| + |ca| |db|) / |ab|.
  void flip(int e)
  {
    const int h = edge_halfedges[e][0], t = edge_halfedges[e][1];
    const int f = face_of(h), g = face_of(t), k = position_of(h), m = position_of(t);
    const int e_bc = halfedge_edge[f][(k + 1) % 3], e_ca = halfedge_edge[f][(k + 2) % 3];
    const int e_ad = halfedge_edge[g][(m + 1) % 3], e_db = halfedge_edge[g][(m + 2) % 3];
    const double p = log_length[e_ad] + log_length[e_bc], q = log_length[e_ca] + log_length[e_db];
    const double top = std::max(p, q);
    flip(e, top + std::log(std::exp(p - top) + std::exp(q - top)) - log_length[e]);
  }

  /// The log length (unscaled) of the other diagonal c-d of the quad of edge e = a-b in the
  /// metric scaled by u: |cd|^2 = |ac|^2 + |ad|^2 - 2 |ac| |ad| cos(angle at a), the quad
  /// unfolded flat.
  double quad_diagonal_log_length(int e, const std::vector<double>& u) const
  {
    const int h = edge_halfedges[e][0], t = edge_halfedges[e][1];
    const int f = face_of(h), g = face_of(t), k = position_of(h), m = position_of(t);
    const int a = corner_vertex[f][(k + 2) % 3], c = corner_vertex[f][(k + 1) % 3], d = corner_vertex[g][(m + 1) % 3];
    std::array<double, 3> x, angle_f, angle_g, cot;
    face_angles(std::size_t(f), u, x, angle_f, cot);
    // In f = (a, b, c) = corners (k + 2, k, k + 1): side ca is opposite b, corner k.
    const double ac = std::exp(x[k]), at_a_in_f = angle_f[(k + 2) % 3];
    face_angles(std::size_t(g), u, x, angle_g, cot);
    // In g = (b, a, d): a is corner m, d is corner m + 1; side ad is opposite corner m + 2.
    const double ad = std::exp(x[(m + 2) % 3]), at_a_in_g = angle_g[m];
    const double cd2 = ac * ac + ad * ad - 2 * ac * ad * std::cos(at_a_in_f + at_a_in_g);
    return 0.5 * std::log(cd2) - 0.5 * (u[std::size_t(c)] + u[std::size_t(d)]);
  }

  /// Flips edge e to the new edge c-d of log length `new_log_length` (unscaled).
  void flip(int e, double new_log_length)
  {
    const int h = edge_halfedges[e][0], t = edge_halfedges[e][1];
    const int f = face_of(h), g = face_of(t), k = position_of(h), m = position_of(t);
    const int a = corner_vertex[f][(k + 2) % 3], b = corner_vertex[f][k], c = corner_vertex[f][(k + 1) % 3];
    const int d = corner_vertex[g][(m + 1) % 3];
    const int e_bc = halfedge_edge[f][(k + 1) % 3], e_ca = halfedge_edge[f][(k + 2) % 3];
    const int e_ad = halfedge_edge[g][(m + 1) % 3], e_db = halfedge_edge[g][(m + 2) % 3];
    for(int j = 0; j < 3; ++j)
    {
      detach(3 * f + j);
      detach(3 * g + j);
    }
    corner_vertex[f] = {d, c, a};
    halfedge_edge[f] = {e_ad, e, e_ca};
    corner_vertex[g] = {b, c, d};
    halfedge_edge[g] = {e_db, e_bc, e};
    for(int j = 0; j < 3; ++j)
    {
      attach(3 * f + j);
      attach(3 * g + j);
    }
    edge_vertices[e] = {c, d};
    log_length[e] = new_log_length;
  }

  /// The wedge of every corner (f, k), at index `3 f + k`: walking around its vertex across
  /// the edge of the halfedge into it, the first fixed edge met, or -1 when there is none
  /// (one wedge). One walk per wedge: the corners a walk passes share its key.
  std::vector<int> wedge_keys() const
  {
    constexpr int unknown = std::numeric_limits<int>::min();
    std::vector<int> key(3 * number_of_faces(), unknown), path;
    for(int start = 0; start < int(key.size()); ++start)
    {
      if(key[std::size_t(start)] != unknown) continue;
      path.clear();
      int h = start, found = unknown;
      for(std::size_t steps = 0; found == unknown; ++steps)
      {
        if(steps > key.size()) throw std::logic_error("the star of a vertex of the intrinsic triangulation is not a fan");
        path.push_back(h);
        const int e = edge_of(h);
        if(fixed[e])
        {
          found = e;
          break;
        }
        const int o = twin(h);
        h = 3 * face_of(o) + (position_of(o) + 2) % 3;
        if(h == start) found = -1;
        else if(key[std::size_t(h)] != unknown) found = key[std::size_t(h)];
      }
      for(int c : path) key[std::size_t(c)] = found;
    }
    return key;
  }

private:
  void attach(int h)
  {
    auto& p = edge_halfedges[edge_of(h)];
    (p[0] < 0 ? p[0] : p[1]) = h;
  }
  void detach(int h)
  {
    auto& p = edge_halfedges[edge_of(h)];
    if(p[0] == h) p[0] = p[1];
    p[1] = -1;
  }
};

/// Energy (with the edge terms -pi x_k, continuous across Ptolemy flips), gradient (target
/// minus angle sum) and cotangent weights of the metric scaled by u on `tri`.
inline void evaluate_intrinsic_energy(const Intrinsic_triangulation& tri, const std::vector<double>& target,
                                      const std::vector<double>& u, Conformal_evaluation& out)
{
  const double pi = internal::pi;
  out.gradient.assign(target.begin(), target.end());
  out.edge_weight.assign(tri.number_of_edges(), 0.0);
  out.degenerate_triangles = 0;
  double energy = 0, magnitude = 0;
  std::array<double, 3> x, angle, cot;
  for(std::size_t f = 0; f < tri.number_of_faces(); ++f)
  {
    if(!tri.face_angles(f, u, x, angle, cot)) ++out.degenerate_triangles;
    for(int k = 0; k < 3; ++k)
    {
      const double term = 2 * (angle[k] * x[k] + lobachevsky(angle[k])) - pi * x[k];
      energy += term;
      magnitude += std::abs(term);
      out.gradient[tri.corner_vertex[f][k]] -= angle[k];
      out.edge_weight[tri.halfedge_edge[f][(k + 2) % 3]] += 0.5 * cot[k];
    }
  }
  for(std::size_t i = 0; i < target.size(); ++i)
  {
    energy += target[i] * u[i];
    magnitude += std::abs(target[i] * u[i]);
  }
  out.energy = energy;
  out.energy_magnitude = magnitude;
}

/// Factorizes with `traits` the Hessian of the conformal energy in u: the cotangent
/// Laplacian of the weights `edge_weight` on the edges `edge_vertices` of n vertices, without
/// the row and column of the gauge vertex n - 1. When the factorization fails (weights
/// that make it indefinite, near a degenerate triangle) it is retried with a growing shift
/// of the diagonal. Counts the factorizations in `factorizations`; returns false when none
/// succeeds.
template <class SolverTraits>
bool factor_conformal_hessian(SolverTraits& traits, const std::vector<std::array<int, 2>>& edge_vertices,
                              const std::vector<double>& edge_weight, std::size_t n, std::size_t& factorizations)
{
  const int gauge = int(n) - 1;
  auto unknown = [gauge](int v) { return v < gauge ? v : v - 1; };
  double shift = 0;
  for(int attempt = 0; attempt < 4; ++attempt)
  {
    typename SolverTraits::Matrix H(static_cast<int>(n - 1));
    std::vector<double> diagonal(n, shift);
    for(std::size_t e = 0; e < edge_vertices.size(); ++e)
    {
      const int a = edge_vertices[e][0], b = edge_vertices[e][1];
      const double w = edge_weight[e];
      if(a == b || w == 0) continue;
      diagonal[std::size_t(a)] += w;
      diagonal[std::size_t(b)] += w;
      if(a == gauge || b == gauge) continue;
      H.add_coef(std::size_t(unknown(a)), std::size_t(unknown(b)), -w);
      H.add_coef(std::size_t(unknown(b)), std::size_t(unknown(a)), -w);
    }
    for(std::size_t i = 0; i < n; ++i)
      if(int(i) != gauge) H.add_coef(std::size_t(unknown(int(i))), std::size_t(unknown(int(i))), diagonal[i]);
    typename SolverTraits::NT D = 1;
    ++factorizations;
    if(traits.factor(H, D)) return true;
    double mean_diagonal = 0;
    for(double w : edge_weight) mean_diagonal += 2 * std::abs(w);
    mean_diagonal = std::max(mean_diagonal / double(n), 1e-300);
    shift = shift == 0 ? 1e-10 * mean_diagonal : shift * 1e3;
  }
  return false;
}

/// What `solve_conformal_with_intrinsic_flips()` did.
struct Intrinsic_solve_result
{
  std::size_t iterations = 0, line_search_halvings = 0, factorizations = 0;
  double max_angle_error = 0, energy = 0;
  std::size_t degenerate_triangles = 0;            // at the end: 0 unless next to fixed edges
  std::size_t boundary_edges_at_degenerate_triangles = 0;
  std::vector<int> cut_edges_at_degenerate_triangles; // fixed interior edges
};

/// Newton's method with a backtracking line search on the energy, where every trial point
/// first flips `tri` to its Delaunay triangulation. The Hessians are factorized with
/// `traits`, a model of `SparseLinearAlgebraWithFactorTraits_d`; their sparsity pattern
/// changes with the flips. `u` is the initial guess and the result; the gauge vertex n-1
/// keeps its value. Throws std::runtime_error with the reason when the tolerance is not
/// reached. The result can still have degenerate triangles next to the fixed edges, which
/// may not flip; it names those edges.
template <class SolverTraits>
Intrinsic_solve_result solve_conformal_with_intrinsic_flips(SolverTraits& traits, Intrinsic_triangulation& tri,
                                                            const std::vector<double>& target, std::vector<double>& u,
                                                            double tolerance, std::size_t max_iterations)
{
  const std::size_t n = target.size();
  const int gauge = int(n) - 1;
  auto unknown = [gauge](int v) { return v < gauge ? v : v - 1; };
  auto max_error = [](const Conformal_evaluation& e) {
    double m = 0;
    for(double g : e.gradient) m = std::max(m, std::abs(g));
    return m;
  };
  Intrinsic_solve_result result;
  tri.make_delaunay(u);
  Conformal_evaluation current, trial;
  evaluate_intrinsic_energy(tri, target, u, current);
  double error = max_error(current);
  std::vector<double> candidate(n);
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("the discrete conformal map with intrinsic Delaunay flips " + why + " after " +
                             std::to_string(result.iterations) + " Newton steps (max angle error " +
                             std::to_string(error) + " rad)");
  };
  while(error > tolerance)
  {
    if(result.iterations >= max_iterations) fail("did not converge");
    ++result.iterations;
    typename SolverTraits::Vector rhs(static_cast<int>(n - 1)), step(static_cast<int>(n - 1));
    for(std::size_t i = 0; i < n; ++i)
      if(int(i) != gauge) rhs[unknown(int(i))] = -current.gradient[i];
    bool solved = factor_conformal_hessian(traits, tri.edge_vertices, current.edge_weight, n, result.factorizations) &&
                  traits.linear_solver(rhs, step);
    for(std::size_t j = 0; solved && j + 1 < n; ++j) solved = std::isfinite(double(step[int(j)]));
    if(!solved) fail("could not factorize the Hessian");
    std::vector<double> direction(n, 0.0);
    for(std::size_t i = 0; i < n; ++i)
      if(int(i) != gauge) direction[i] = step[unknown(int(i))];
    double slope = 0;
    for(std::size_t i = 0; i < n; ++i) slope += current.gradient[i] * direction[i];
    if(!(slope < 0))
    {
      for(std::size_t i = 0; i < n; ++i) direction[i] = int(i) == gauge ? 0 : -current.gradient[i];
      slope = 0;
      for(std::size_t i = 0; i < n; ++i) slope -= direction[i] * direction[i];
    }
    double t = 1;
    bool accepted = false;
    for(int halving = 0; halving < 60 && !accepted; ++halving)
    {
      for(std::size_t i = 0; i < n; ++i) candidate[i] = u[i] + t * direction[i];
      Intrinsic_triangulation flipped = tri;
      flipped.make_delaunay(candidate);
      evaluate_intrinsic_energy(flipped, target, candidate, trial);
      const double decrease = trial.energy - current.energy;
      const double noise = 1e-13 * current.energy_magnitude;
      if(std::isfinite(trial.energy) &&
         (decrease <= 1e-4 * t * slope || (std::abs(decrease) <= noise && max_error(trial) < error)))
      {
        accepted = true;
        tri = std::move(flipped);
        break;
      }
      t *= 0.5;
      ++result.line_search_halvings;
    }
    if(!accepted) fail("found no decrease of the energy");
    u.swap(candidate);
    std::swap(current, trial);
    error = max_error(current);
  }
  result.max_angle_error = error;
  result.energy = current.energy;
  result.degenerate_triangles = current.degenerate_triangles;
  // The fixed edges of the degenerate triangles: they could not flip.
  std::array<double, 3> x, angle, cot;
  for(std::size_t f = 0; f < tri.number_of_faces(); ++f)
    if(!tri.face_angles(f, u, x, angle, cot))
      for(int k = 0; k < 3; ++k)
      {
        const int e = tri.halfedge_edge[f][k];
        if(!tri.fixed[e]) continue;
        if(tri.edge_halfedges[e][1] < 0) ++result.boundary_edges_at_degenerate_triangles;
        else result.cut_edges_at_degenerate_triangles.push_back(e);
      }
  return result;
}

/// Develops `tri` with the metric scaled by u into the plane, breadth first across the edges
/// that are not fixed. The first face is the one of the border edge `start_edge`, whose
/// halfedge is placed from (0, 0) in the direction (sin start_angle, cos start_angle).
/// `corner[f][k]` receives the position of corner k of face f.
inline void lay_out_intrinsic(const Intrinsic_triangulation& tri, const std::vector<double>& u, int start_edge,
                              double start_angle, std::vector<std::array<std::array<double, 2>, 3>>& corner)
{
  const std::size_t nf = tri.number_of_faces();
  corner.assign(nf, {});
  std::vector<char> placed(nf, 0);
  // Places corner (k+1) of f from corners (k+2) = a and k = b (a -> b -> c counterclockwise).
  auto place_third = [&](int f, int k) {
    const int a = (k + 2) % 3, b = k, c = (k + 1) % 3;
    std::array<double, 3> x, angle, cot;
    tri.face_angles(std::size_t(f), u, x, angle, cot);
    const double ratio = std::exp(x[b] - x[c]); // |ac| / |ab|
    const double dx = corner[f][b][0] - corner[f][a][0], dy = corner[f][b][1] - corner[f][a][1];
    const double cs = std::cos(angle[a]), sn = std::sin(angle[a]);
    corner[f][c] = {corner[f][a][0] + ratio * (cs * dx - sn * dy), corner[f][a][1] + ratio * (sn * dx + cs * dy)};
  };
  const int h0 = tri.edge_halfedges[start_edge][0];
  const int f0 = tri.face_of(h0), k0 = tri.position_of(h0);
  const double l = std::exp(tri.scaled_log_length(start_edge, u));
  corner[f0][(k0 + 2) % 3] = {0, 0};
  corner[f0][k0] = {l * std::sin(start_angle), l * std::cos(start_angle)};
  place_third(f0, k0);
  placed[f0] = 1;
  std::deque<int> queue{f0};
  while(!queue.empty())
  {
    const int f = queue.front();
    queue.pop_front();
    for(int k = 0; k < 3; ++k)
    {
      const int e = tri.halfedge_edge[f][k];
      if(tri.fixed[e]) continue;
      const int o = tri.twin(3 * f + k);
      const int g = tri.face_of(o), m = tri.position_of(o);
      if(placed[g]) continue;
      // Halfedge m of g runs from corner k of f to corner k+2 of f.
      corner[g][(m + 2) % 3] = corner[f][k];
      corner[g][m] = corner[f][(k + 2) % 3];
      place_third(g, m);
      placed[g] = 1;
      queue.push_back(g);
    }
  }
  for(std::size_t f = 0; f < nf; ++f)
    if(!placed[f]) throw std::logic_error("the cut mesh is not connected: face " + std::to_string(f) + " is not laid out");
}

/// The positions of the corners of `input` (the unflipped triangulation) from the layout
/// `corner` of `tri` (flipped from it, with the same fixed edges): every corner takes the
/// position of its wedge. Returns the largest disagreement between the corners of one
/// wedge in the layout of `tri`, which is round-off when the metric is flat around every
/// vertex that no fixed edge passes.
inline double corners_by_wedge(const Intrinsic_triangulation& input, const Intrinsic_triangulation& tri,
                               const std::vector<std::array<std::array<double, 2>, 3>>& corner,
                               std::vector<std::array<std::array<double, 2>, 3>>& input_corner)
{
  // A wedge is keyed by its vertex and the fixed edge that bounds it (-1 for a whole star).
  // Most vertices have one wedge: it is kept by vertex; the further wedges of the vertices
  // on fixed edges go to a map.
  int vertices = 0;
  for(const auto& c : tri.corner_vertex)
    for(int v : c) vertices = std::max(vertices, v + 1);
  constexpr int no_wedge = std::numeric_limits<int>::min();
  std::vector<int> first_key(static_cast<std::size_t>(vertices), no_wedge);
  std::vector<std::array<double, 2>> first_position(static_cast<std::size_t>(vertices));
  std::map<std::pair<int, int>, std::array<double, 2>> further;
  double disagreement = 0;
  const std::vector<int> tri_keys = tri.wedge_keys();
  for(std::size_t f = 0; f < tri.number_of_faces(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      const int v = tri.corner_vertex[f][k], key = tri_keys[3 * f + std::size_t(k)];
      const std::array<double, 2>& p = corner[f][k];
      const std::array<double, 2>* known = nullptr;
      if(first_key[std::size_t(v)] == no_wedge)
      {
        first_key[std::size_t(v)] = key;
        first_position[std::size_t(v)] = p;
      }
      else if(first_key[std::size_t(v)] == key)
        known = &first_position[std::size_t(v)];
      else
      {
        const auto [it, inserted] = further.emplace(std::make_pair(v, key), p);
        if(!inserted) known = &it->second;
      }
      if(known) disagreement = std::max(disagreement, std::hypot((*known)[0] - p[0], (*known)[1] - p[1]));
    }
  input_corner.assign(input.number_of_faces(), {});
  const std::vector<int> input_keys = &input == &tri ? tri_keys : input.wedge_keys();
  for(std::size_t f = 0; f < input.number_of_faces(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      const int v = input.corner_vertex[f][k], key = input_keys[3 * f + std::size_t(k)];
      if(v < vertices && first_key[std::size_t(v)] == key)
      {
        input_corner[f][k] = first_position[std::size_t(v)];
        continue;
      }
      const auto it = further.find({v, key});
      if(it == further.end())
        throw std::logic_error("a wedge of the input has no corner in the intrinsic triangulation");
      input_corner[f][k] = it->second;
    }
  return disagreement;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INTRINSIC_DELAUNAY_H
