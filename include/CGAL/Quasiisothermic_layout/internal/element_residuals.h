// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Local length scales of a mesh, and evaluation of residuals defined per mesh element (a face, an edge) on a fixed stencil of
// vertices: values with double, values and Jacobian blocks with dual numbers, in parallel
// with TBB when it is available. The Jacobian of element e occupies the same entries at
// every call, so the sparsity pattern of the normal equations never changes.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_ELEMENT_RESIDUALS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_ELEMENT_RESIDUALS_H

#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/internal/Dual_number.h>

#include <CGAL/number_utils.h>
#include <CGAL/boost/graph/iterator.h>

#include <boost/graph/graph_traits.hpp>

#include <Eigen/Core>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Calls f(i) for i in [0, n), in parallel when TBB is available and n is large.
template <class Function>
void parallel_for_each_index(std::size_t n, const Function& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  if(n >= 512)
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 128), [&](const tbb::blocked_range<std::size_t>& range) {
      for(std::size_t i = range.begin(); i != range.end(); ++i) f(i);
    });
    return;
  }
#endif
  for(std::size_t i = 0; i < n; ++i) f(i);
}

/// The positions of a stencil of S vertices read from the variable vector x, where the
/// coordinates of vertex v are x[3v], x[3v+1], x[3v+2].
template <std::size_t S>
std::array<Vec3<double>, S> gather_stencil_values(const Eigen::VectorXd& x, const std::array<std::size_t, S>& stencil)
{
  std::array<Vec3<double>, S> p;
  for(std::size_t k = 0; k < S; ++k)
    p[k] = {x[Eigen::Index(3 * stencil[k])], x[Eigen::Index(3 * stencil[k] + 1)], x[Eigen::Index(3 * stencil[k] + 2)]};
  return p;
}

/// The same positions as dual numbers: coordinate c of stencil vertex k is variable 3k+c.
template <std::size_t S>
std::array<Vec3<Dual<int(3 * S)>>, S> gather_stencil_duals(const Eigen::VectorXd& x,
                                                           const std::array<std::size_t, S>& stencil)
{
  using D = Dual<int(3 * S)>;
  std::array<Vec3<D>, S> p;
  for(std::size_t k = 0; k < S; ++k)
  {
    const Eigen::Index base = Eigen::Index(3 * stencil[k]);
    p[k] = {D::variable(x[base], int(3 * k)), D::variable(x[base + 1], int(3 * k + 1)),
            D::variable(x[base + 2], int(3 * k + 2))};
  }
  return p;
}

/// Residuals of elements that each have a stencil of S vertices and M residuals.
/// `function(e, p, out)` is a generic callable that writes the M residuals of element e
/// from its stencil positions p (an array of S Vec3 over double or Dual<3S>) into out.
template <std::size_t S, std::size_t M, class Function>
void evaluate_element_residuals(const std::vector<std::array<std::size_t, S>>& stencils, const Eigen::VectorXd& x,
                                Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian, const Function& function)
{
  const std::size_t n = stencils.size();
  if(!jacobian)
  {
    parallel_for_each_index(n, [&](std::size_t e) {
      const auto p = gather_stencil_values(x, stencils[e]);
      double out[M];
      function(e, p, out);
      for(std::size_t m = 0; m < M; ++m) r[Eigen::Index(e * M + m)] = out[m];
    });
    return;
  }
  constexpr std::size_t width = 3 * S;
  std::vector<double> blocks(n * M * width);
  parallel_for_each_index(n, [&](std::size_t e) {
    const auto p = gather_stencil_duals(x, stencils[e]);
    Dual<int(width)> out[M];
    function(e, p, out);
    for(std::size_t m = 0; m < M; ++m)
    {
      r[Eigen::Index(e * M + m)] = out[m].value;
      for(std::size_t k = 0; k < width; ++k) blocks[(e * M + m) * width + k] = out[m].gradient[Eigen::Index(k)];
    }
  });
  jacobian->reserve(blocks.size());
  for(std::size_t e = 0; e < n; ++e)
    for(std::size_t m = 0; m < M; ++m)
      for(std::size_t k = 0; k < width; ++k)
        jacobian->add(e * M + m, 3 * stencils[e][k / 3] + k % 3, blocks[(e * M + m) * width + k]);
}

/// The mean length of the edges at every vertex (by vertex index), or the mean length of
/// all edges for a vertex without edges.
template <class PolygonMesh, class VertexPointMap, class VertexIndexMap>
std::vector<double> local_edge_lengths(const PolygonMesh& pm, const VertexPointMap& vpm, const VertexIndexMap& vim,
                                       const char* caller)
{
  const std::size_t n = std::size_t(num_vertices(pm));
  std::vector<double> length(n, 0.0);
  std::vector<std::size_t> count(n, 0);
  double total = 0;
  std::size_t edges_seen = 0;
  for(auto h : halfedges(pm))
  {
    const auto &p = get(vpm, source(h, pm)), &q = get(vpm, target(h, pm));
    const double l = std::sqrt(CGAL::square(CGAL::to_double(p.x() - q.x())) + CGAL::square(CGAL::to_double(p.y() - q.y())) +
                               CGAL::square(CGAL::to_double(p.z() - q.z())));
    const std::size_t i = std::size_t(get(vim, target(h, pm)));
    if(i >= n) throw std::invalid_argument(std::string(caller) + ": a vertex index is out of range");
    length[i] += l;
    ++count[i];
    total += l;
    ++edges_seen;
  }
  if(n == 0) return length;
  if(!(total > 0)) throw std::invalid_argument(std::string(caller) + ": the mesh has no edge of positive length");
  for(std::size_t i = 0; i < n; ++i) length[i] = count[i] > 0 && length[i] > 0 ? length[i] / double(count[i]) : total / double(edges_seen);
  return length;
}


} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_ELEMENT_RESIDUALS_H
