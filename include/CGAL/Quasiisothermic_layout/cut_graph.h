// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CUT_GRAPH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CUT_GRAPH_H

#include <CGAL/Quasiisothermic_layout/Cone.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

namespace internal {

// `compute_cut_graph()` below, where the edges with `avoid[edge index]` set count as a hundred
// times longer, so that the paths go around them where they can.
template <class TriangleMesh, class EdgeSeamMap, class VertexPointMap>
std::size_t compute_cut_graph_avoiding(const TriangleMesh& tm,
                                       const std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
                                       EdgeSeamMap seam, VertexPointMap vpm, const std::vector<char>& avoid)
{
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);
  const auto eim = CGAL::get_initialized_edge_index_map(tm);

  for(auto e : edges(tm)) put(seam, e, false);
  if(cones.empty()) return 0;

  const std::size_t n = num_vertices(tm);
  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> distance(n, infinity);
  std::vector<halfedge_descriptor> parent(n, boost::graph_traits<TriangleMesh>::null_halfedge());
  using Item = std::pair<double, halfedge_descriptor>; // distance, a halfedge pointing to the vertex
  auto greater = [](const Item& a, const Item& b) { return a.first > b.first; };
  std::priority_queue<Item, std::vector<Item>, decltype(greater)> queue(greater);
  for(auto h : halfedges(tm))
    if(is_border(h, tm))
    {
      distance[get(vim, target(h, tm))] = 0;
      queue.push({0.0, h});
    }
  auto length = [&](halfedge_descriptor h) {
    const auto& p = get(vpm, source(h, tm));
    const auto& q = get(vpm, target(h, tm));
    const double dx = CGAL::to_double(q.x()) - CGAL::to_double(p.x()),
                 dy = CGAL::to_double(q.y()) - CGAL::to_double(p.y()),
                 dz = CGAL::to_double(q.z()) - CGAL::to_double(p.z());
    const std::size_t e = get(eim, edge(h, tm));
    return std::sqrt(dx * dx + dy * dy + dz * dz) * (e < avoid.size() && avoid[e] ? 100.0 : 1.0);
  };
  while(!queue.empty())
  {
    const auto [d, h] = queue.top();
    queue.pop();
    const auto v = target(h, tm);
    if(d > distance[get(vim, v)]) continue;
    for(auto g : CGAL::halfedges_around_source(v, tm))
    {
      const auto w = target(g, tm);
      const double dw = d + length(g);
      if(dw < distance[get(vim, w)])
      {
        distance[get(vim, w)] = dw;
        parent[get(vim, w)] = g;
        queue.push({dw, g});
      }
    }
  }
  std::size_t count = 0;
  for(const auto& cone : cones)
  {
    auto v = cone.vertex;
    if(!(distance[get(vim, v)] < infinity))
      throw std::invalid_argument("cone vertex " + std::to_string(get(vim, v)) + " is not connected to the boundary");
    while(distance[get(vim, v)] > 0)
    {
      const halfedge_descriptor g = parent[get(vim, v)];
      if(!get(seam, edge(g, tm)))
      {
        put(seam, edge(g, tm), true);
        ++count;
      }
      v = source(g, tm);
    }
  }
  return count;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Marks the cut graph of a disk with cones: for every cone, the shortest edge path (Dijkstra
/// on the edge lengths) to the boundary. All paths come from one shortest-path forest rooted
/// at the boundary, so their union is a forest attached to the boundary, and the mesh cut
/// along it is again a disk on which a flat metric with cones has a layout.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` with a boundary
/// \tparam EdgeSeamMap a read-write property map from edges to `bool` (or `char`); every edge is written
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \returns the number of cut edges
/// \throws std::invalid_argument when a cone is not connected to the boundary
template <class TriangleMesh, class EdgeSeamMap, class NamedParameters = parameters::Default_named_parameters>
std::size_t compute_cut_graph(const TriangleMesh& tm,
                              const std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
                              EdgeSeamMap seam, const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  return internal::compute_cut_graph_avoiding(tm, cones, seam, vpm, std::vector<char>());
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CUT_GRAPH_H
