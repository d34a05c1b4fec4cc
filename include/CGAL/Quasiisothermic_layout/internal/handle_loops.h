// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The handle loops of a surface of genus g >= 1, by a tree-cotree decomposition (Eppstein
// 2003) grown from the cut graph of the cones and the boundary: a shortest-path forest T of
// the vertices rooted at that cut (or at one vertex when there is none), a spanning tree C
// of the faces across the edges that neither T nor the cut uses, chosen greedily to leave
// the shortest loops (Erickson and Whittlesey 2005), and the 2g edges that are left over.
// Each of them closes one primal loop (the edge and the T paths from its ends to the cut)
// and one dual loop (the edge and the C path between its faces). The primal loops join the
// cut graph, which then opens the surface into a disk; the dual loop of a generator crosses
// the cut only at that edge, so its holonomy is the rotation of the transition there.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HANDLE_LOOPS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HANDLE_LOOPS_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// A closed path of faces: `faces[i]` and `faces[i + 1]` (cyclically) share `edges[i]`.
struct Dual_loop
{
  std::vector<int> faces;
  std::vector<int> edges;
};

/// The handle loops of a surface and the edges they add to its cut graph.
struct Handle_loops
{
  std::vector<int> generator_edges;  ///< per loop: the edge where its dual loop crosses the cut
  std::vector<Dual_loop> dual_loops; ///< per loop, crossing its generator from side 0 to side 1 last
  std::vector<int> cut_edges;        ///< the edges the primal loops add to the cut graph
};

/// The 2g handle loops of `mesh`, a connected surface of genus g, relative to the cut graph
/// `cut` (per edge; the tree that joins the cones and the boundary loops, possibly empty),
/// to which the primal loops are added; `cone_vertices` are on that tree even when it has
/// no edge. `edge_length` gives the lengths the paths are shortest in.
/// \throws std::logic_error when the decomposition does not leave 2g edges (the cut was
///         not a tree joining the boundary)
inline Handle_loops compute_handle_loops(const Indexed_triangle_mesh& mesh, long long genus, std::vector<char>& cut,
                                         const std::vector<int>& cone_vertices, const std::vector<double>& edge_length)
{
  const std::size_t nv = mesh.number_of_vertices(), ne = mesh.number_of_edges(), nf = mesh.number_of_faces();
  Handle_loops loops;
  if(genus <= 0) return loops;
  auto on_graph = [&](std::size_t e) { return cut[e] != 0 || mesh.is_border_edge(int(e)); };

  // T: Dijkstra from the vertices of the cut, the cones and the boundary.
  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> distance(nv, infinity);
  std::vector<int> parent_edge(nv, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  auto add_root = [&](int v) {
    if(distance[std::size_t(v)] == 0) return;
    distance[std::size_t(v)] = 0;
    queue.push({0.0, v});
  };
  for(std::size_t e = 0; e < ne; ++e)
    if(on_graph(e))
      for(int v : mesh.edge_vertices[e]) add_root(v);
  for(int v : cone_vertices) add_root(v);
  if(queue.empty())
  {
    distance[0] = 0;
    queue.push({0.0, 0});
  }
  while(!queue.empty())
  {
    const auto [d, v] = queue.top();
    queue.pop();
    if(d > distance[std::size_t(v)]) continue;
    for(int j = mesh.star_offsets[std::size_t(v)]; j < mesh.star_offsets[std::size_t(v) + 1]; ++j)
    {
      const int w = mesh.star_vertices[std::size_t(j)], e = mesh.star_edges[std::size_t(j)];
      const double dw = d + edge_length[std::size_t(e)];
      if(dw < distance[std::size_t(w)])
      {
        distance[std::size_t(w)] = dw;
        parent_edge[std::size_t(w)] = e;
        queue.push({dw, w});
      }
    }
  }
  std::vector<char> in_tree(ne, 0);
  for(std::size_t v = 0; v < nv; ++v)
    if(parent_edge[v] >= 0) in_tree[std::size_t(parent_edge[v])] = 1;

  // C: a maximum spanning tree of the faces, weighted by the length of the loop that each
  // edge closes in T, so that the edges left over close the shortest ones.
  auto loop_length = [&](std::size_t e) {
    return distance[std::size_t(mesh.edge_vertices[e][0])] + edge_length[e] + distance[std::size_t(mesh.edge_vertices[e][1])];
  };
  std::vector<int> candidates;
  for(std::size_t e = 0; e < ne; ++e)
    if(!on_graph(e) && !in_tree[e]) candidates.push_back(int(e));
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return loop_length(std::size_t(a)) > loop_length(std::size_t(b)); });
  Union_find faces(nf);
  std::vector<char> in_cotree(ne, 0);
  for(int e : candidates)
    if(faces.unite(mesh.edge_sides[std::size_t(e)][0] / 3, mesh.edge_sides[std::size_t(e)][1] / 3))
      in_cotree[std::size_t(e)] = 1;
    else
      loops.generator_edges.push_back(e);
  if((long long)loops.generator_edges.size() != 2 * genus)
    throw std::logic_error("the tree-cotree decomposition leaves " + std::to_string(loops.generator_edges.size()) +
                           " edges on a surface of genus " + std::to_string(genus));

  // The primal loops: each generator and the T paths from its ends to the cut.
  std::vector<char> added(ne, 0);
  auto add = [&](int e) {
    if(cut[std::size_t(e)]) return;
    cut[std::size_t(e)] = 1;
    added[std::size_t(e)] = 1;
  };
  for(int g : loops.generator_edges)
  {
    add(g);
    for(int v : mesh.edge_vertices[std::size_t(g)])
      for(int w = v; parent_edge[std::size_t(w)] >= 0;)
      {
        const int e = parent_edge[std::size_t(w)];
        add(e);
        w = mesh.edge_vertices[std::size_t(e)][0] == w ? mesh.edge_vertices[std::size_t(e)][1] : mesh.edge_vertices[std::size_t(e)][0];
      }
  }
  // Without a cut to start from, the paths meet at the root of T through a stem that
  // bounds no loop: prune the added edges that end at a vertex of degree 1 (not a cone,
  // which the cut must reach).
  std::vector<int> degree(nv, 0);
  for(std::size_t e = 0; e < ne; ++e)
    if(on_graph(e))
      for(int v : mesh.edge_vertices[e]) ++degree[std::size_t(v)];
  for(int v : cone_vertices) degree[std::size_t(v)] += 2;
  std::vector<int> leaves;
  for(std::size_t v = 0; v < nv; ++v)
    if(degree[v] == 1) leaves.push_back(int(v));
  while(!leaves.empty())
  {
    const int v = leaves.back();
    leaves.pop_back();
    for(int j = mesh.star_offsets[std::size_t(v)]; j < mesh.star_offsets[std::size_t(v) + 1]; ++j)
    {
      const int e = mesh.star_edges[std::size_t(j)];
      if(!added[std::size_t(e)] || !cut[std::size_t(e)]) continue;
      cut[std::size_t(e)] = 0;
      added[std::size_t(e)] = 0;
      --degree[std::size_t(v)];
      const int w = mesh.star_vertices[std::size_t(j)];
      if(--degree[std::size_t(w)] == 1) leaves.push_back(w);
      break;
    }
  }
  for(std::size_t e = 0; e < ne; ++e)
    if(added[e]) loops.cut_edges.push_back(int(e));

  // The dual loops: C rooted at face 0, each generator's C path closed across it.
  std::vector<int> parent_face(nf, -1), parent_face_edge(nf, -1), depth(nf, -1);
  {
    std::vector<int> order{0};
    depth[0] = 0;
    for(std::size_t i = 0; i < order.size(); ++i)
    {
      const int f = order[i];
      for(int k = 0; k < 3; ++k)
      {
        const int e = mesh.side_edge[std::size_t(f)][std::size_t(k)], g = mesh.face_across(f, k);
        if(!in_cotree[std::size_t(e)] || g < 0 || depth[std::size_t(g)] >= 0) continue;
        depth[std::size_t(g)] = depth[std::size_t(f)] + 1;
        parent_face[std::size_t(g)] = f;
        parent_face_edge[std::size_t(g)] = e;
        order.push_back(g);
      }
    }
  }
  for(int g : loops.generator_edges)
  {
    // From the face of side 1 up to the common ancestor, then down to the face of side 0.
    int a = mesh.edge_sides[std::size_t(g)][1] / 3, b = mesh.edge_sides[std::size_t(g)][0] / 3;
    std::vector<int> up_faces{a}, up_edges, down_faces{b}, down_edges;
    while(a != b)
    {
      if(depth[std::size_t(a)] >= depth[std::size_t(b)])
      {
        up_edges.push_back(parent_face_edge[std::size_t(a)]);
        a = parent_face[std::size_t(a)];
        up_faces.push_back(a);
      }
      else
      {
        down_edges.push_back(parent_face_edge[std::size_t(b)]);
        b = parent_face[std::size_t(b)];
        down_faces.push_back(b);
      }
    }
    Dual_loop loop;
    loop.faces = up_faces;
    loop.edges = up_edges;
    for(std::size_t i = down_faces.size() - 1; i-- > 0;)
    {
      loop.edges.push_back(down_edges[i]);
      loop.faces.push_back(down_faces[i]);
    }
    loop.edges.push_back(g);
    loops.dual_loops.push_back(std::move(loop));
  }
  return loops;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HANDLE_LOOPS_H
