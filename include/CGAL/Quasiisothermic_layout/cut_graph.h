// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CUT_GRAPH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CUT_GRAPH_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

namespace internal {

// The cut graph of `compute_cut_graph()`, one member per step: the edge lengths, a
// shortest-path forest from a set of roots, the paths that join the boundary loops (or, on a
// closed surface, the cones) into a tree, and the paths from the other cones to it. The
// edges with `avoid[edge index]` set count as a hundred times longer, so that the paths go
// around them where they can.
template <class TriangleMesh, class EdgeSeamMap, class VertexPointMap>
class Cut_graph_builder
{
public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using Cone_type = Cone<vertex_descriptor>;

  Cut_graph_builder(const TriangleMesh& tm, EdgeSeamMap seam, VertexPointMap vpm, const std::vector<char>& avoid)
    : tm_(tm), seam_(seam), vpm_(vpm), avoid_(avoid), vim_(CGAL::get_initialized_vertex_index_map(tm)),
      eim_(CGAL::get_initialized_edge_index_map(tm)), n_(num_vertices(tm))
  {}

  /// Marks the cut graph; returns the number of its edges.
  std::size_t operator()(const std::vector<Cone_type>& cones)
  {
    for(auto e : edges(tm_)) put(seam_, e, false);
    number_boundary_loops();
    std::vector<std::size_t> roots;
    if(loops_ > 0)
    {
      for(std::size_t v = 0; v < n_; ++v)
        if(loop_of_[v] >= 0) roots.push_back(v);
      if(loops_ > 1) join_trees(roots, loop_of_, loops_);
    }
    else if(!cones.empty())
    {
      // A closed surface: a tree through the cones.
      std::vector<int> cone_of(n_, -1);
      for(std::size_t c = 0; c < cones.size(); ++c)
      {
        roots.push_back(get(vim_, cones[c].vertex));
        cone_of[roots.back()] = int(c);
      }
      join_trees(roots, cone_of, cones.size());
    }
    // The other cones to the nearest point of the boundary or of the cut so far.
    for(std::size_t v = 0; v < n_; ++v)
      if(on_cut_[v] && (loops_ == 0 || loop_of_[v] < 0)) roots.push_back(v);
    shortest_path_forest(roots);
    for(const Cone_type& cone : cones) cut_to_root(get(vim_, cone.vertex));
    return count_;
  }

private:
  double length(halfedge_descriptor h) const
  {
    const auto& p = get(vpm_, source(h, tm_));
    const auto& q = get(vpm_, target(h, tm_));
    const double dx = CGAL::to_double(q.x()) - CGAL::to_double(p.x()), dy = CGAL::to_double(q.y()) - CGAL::to_double(p.y()),
                 dz = CGAL::to_double(q.z()) - CGAL::to_double(p.z());
    const std::size_t e = get(eim_, edge(h, tm_));
    return std::sqrt(dx * dx + dy * dy + dz * dz) * (e < avoid_.size() && avoid_[e] ? 100.0 : 1.0);
  }

  // The boundary loop of every boundary vertex (-1 inside), numbered in the order of the
  // halfedges; at a vertex where two loops touch, the first.
  void number_boundary_loops()
  {
    loop_of_.assign(n_, -1);
    on_cut_.assign(n_, 0);
    std::vector<char> walked(num_halfedges(tm_), 0);
    const auto him = CGAL::get_initialized_halfedge_index_map(tm_);
    for(auto h : halfedges(tm_))
    {
      if(!is_border(h, tm_) || walked[get(him, h)]) continue;
      for(auto g : CGAL::halfedges_around_face(h, tm_))
      {
        walked[get(him, g)] = 1;
        int& loop = loop_of_[get(vim_, target(g, tm_))];
        if(loop < 0) loop = int(loops_);
      }
      ++loops_;
    }
  }

  // Dijkstra from `roots` (distance 0): the distance, the halfedge to the parent's vertex,
  // and the root every vertex hangs from.
  void shortest_path_forest(const std::vector<std::size_t>& roots)
  {
    const double infinity = std::numeric_limits<double>::infinity();
    distance_.assign(n_, infinity);
    parent_.assign(n_, boost::graph_traits<TriangleMesh>::null_halfedge());
    root_.assign(n_, -1);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    std::vector<vertex_descriptor> handle(n_);
    for(auto v : vertices(tm_)) handle[get(vim_, v)] = v;
    for(std::size_t r : roots)
    {
      distance_[r] = 0;
      root_[r] = int(r);
      queue.push({0.0, r});
    }
    while(!queue.empty())
    {
      const auto [d, v] = queue.top();
      queue.pop();
      if(d > distance_[v] || halfedge(handle[v], tm_) == boost::graph_traits<TriangleMesh>::null_halfedge()) continue;
      for(auto g : CGAL::halfedges_around_source(handle[v], tm_))
      {
        const std::size_t w = get(vim_, target(g, tm_));
        const double dw = d + length(g);
        if(dw < distance_[w])
        {
          distance_[w] = dw;
          parent_[w] = g;
          root_[w] = root_[v];
          queue.push({dw, w});
        }
      }
    }
  }

  // Marks the path of the forest from `v` to its root.
  void cut_to_root(std::size_t v)
  {
    if(!(distance_[v] < std::numeric_limits<double>::infinity()))
      throw std::invalid_argument("cone vertex " + std::to_string(v) + " is not connected to the boundary");
    on_cut_[v] = 1;
    while(distance_[v] > 0)
    {
      const halfedge_descriptor g = parent_[v];
      if(!get(seam_, edge(g, tm_)))
      {
        put(seam_, edge(g, tm_), true);
        ++count_;
      }
      v = get(vim_, source(g, tm_));
      on_cut_[v] = 1;
    }
  }

  // Joins the `groups` groups of roots (`group_of` per vertex, -1 for none) into a tree of
  // shortest paths: a minimum spanning tree of the groups (Kruskal) over the edges where
  // their Voronoi regions meet, each path the two forest paths and the edge between them.
  void join_trees(const std::vector<std::size_t>& roots, const std::vector<int>& group_of, std::size_t groups)
  {
    shortest_path_forest(roots);
    struct Bridge
    {
      double length;
      halfedge_descriptor h;
    };
    std::vector<Bridge> bridges;
    for(auto e : edges(tm_))
    {
      const halfedge_descriptor h = halfedge(e, tm_);
      if(is_border(h, tm_) || is_border(opposite(h, tm_), tm_)) continue;
      const std::size_t a = get(vim_, source(h, tm_)), b = get(vim_, target(h, tm_));
      if(root_[a] < 0 || root_[b] < 0 || group_of[std::size_t(root_[a])] == group_of[std::size_t(root_[b])]) continue;
      bridges.push_back({distance_[a] + length(h) + distance_[b], h});
    }
    std::sort(bridges.begin(), bridges.end(), [](const Bridge& x, const Bridge& y) { return x.length < y.length; });
    Union_find joined(groups);
    std::size_t joins = 0;
    for(const Bridge& bridge : bridges)
    {
      const std::size_t a = get(vim_, source(bridge.h, tm_)), b = get(vim_, target(bridge.h, tm_));
      if(!joined.unite(group_of[std::size_t(root_[a])], group_of[std::size_t(root_[b])])) continue;
      if(!get(seam_, edge(bridge.h, tm_)))
      {
        put(seam_, edge(bridge.h, tm_), true);
        ++count_;
      }
      cut_to_root(a);
      cut_to_root(b);
      if(++joins + 1 == groups) return;
    }
    if(joins + 1 < groups) throw std::invalid_argument("the mesh is not connected: its boundary loops or cones cannot be joined");
  }

  const TriangleMesh& tm_;
  EdgeSeamMap seam_;
  VertexPointMap vpm_;
  const std::vector<char>& avoid_;
  typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type vim_;
  typename CGAL::GetInitializedEdgeIndexMap<TriangleMesh>::const_type eim_;
  std::size_t n_;
  std::size_t loops_ = 0, count_ = 0;
  std::vector<int> loop_of_, root_;
  std::vector<char> on_cut_;
  std::vector<double> distance_;
  std::vector<halfedge_descriptor> parent_;
};

template <class TriangleMesh, class EdgeSeamMap, class VertexPointMap>
std::size_t compute_cut_graph_avoiding(const TriangleMesh& tm,
                                       const std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
                                       EdgeSeamMap seam, VertexPointMap vpm, const std::vector<char>& avoid)
{
  return Cut_graph_builder<TriangleMesh, EdgeSeamMap, VertexPointMap>(tm, seam, vpm, avoid)(cones);
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Marks the cut graph of a surface of genus 0 with cones, along which it opens into a disk
/// that has a layout in the plane:
/// - with several boundary loops, the shortest paths that join them into a tree: a minimum
///   spanning tree of the loops whose edge between two loops is the shortest path through
///   the edge where their regions of nearest loop meet (Dijkstra on the edge lengths from
///   every boundary vertex). Short cuts leave the seamless correction little to round and
///   keep the seams, which the quad mesh crosses, few;
/// - on a closed surface, the tree of such paths through the cones;
/// - then, for every other cone, the shortest path to the boundary or to the cut so far.
///
/// On a disk this is the shortest path of every cone to the boundary; all paths come from
/// one shortest-path forest rooted at the boundary, so their union is a forest attached to it.
/// On a surface with handles `Quasiisothermic_parameterization` adds the handle loops.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`, connected, of genus 0
/// \tparam EdgeSeamMap a read-write property map from edges to `bool` (or `char`); every edge is written
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \returns the number of cut edges
/// \throws std::invalid_argument when a cone or a boundary loop is not connected to the others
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
