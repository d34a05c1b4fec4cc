// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A corner table: a flat, integer-indexed view of a triangle mesh (any FaceListGraph), built once so that
// the numerical kernels run over arrays, plus the topological check that the layout
// needs a triangulated disk.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CORNER_TABLE_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CORNER_TABLE_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Corner `k` of face `f` is the target of its halfedge `k` (halfedges in `next` order);
/// the edge opposite corner `k` is the edge of halfedge `k + 2` (mod 3).
template <class TriangleMesh>
struct Corner_table
{
  using Graph_traits = boost::graph_traits<TriangleMesh>;
  using vertex_descriptor = typename Graph_traits::vertex_descriptor;
  using halfedge_descriptor = typename Graph_traits::halfedge_descriptor;
  using edge_descriptor = typename Graph_traits::edge_descriptor;
  using face_descriptor = typename Graph_traits::face_descriptor;

  std::vector<vertex_descriptor> vertex_handles;
  std::vector<edge_descriptor> edge_handles;
  std::vector<face_descriptor> face_handles;
  std::vector<std::array<halfedge_descriptor, 3>> face_halfedges;
  std::vector<std::array<int, 3>> corner_vertex;
  std::vector<std::array<int, 3>> opposite_edge;
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<std::array<int, 2>> edge_faces; // -1 on the border side
  std::vector<char> on_boundary;              // per vertex
  /// across[f][k]: the face and halfedge position on the other side of halfedge k of f,
  /// or {-1, -1} on the border.
  std::vector<std::array<std::array<int, 2>, 3>> across;

  std::size_t number_of_vertices() const { return vertex_handles.size(); }
  std::size_t number_of_edges() const { return edge_handles.size(); }
  std::size_t number_of_faces() const { return face_handles.size(); }

  explicit Corner_table(const TriangleMesh& tm)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(tm);
    const auto eim = CGAL::get_initialized_edge_index_map(tm);
    vertex_handles.resize(num_vertices(tm));
    for(vertex_descriptor v : vertices(tm)) vertex_handles[get(vim, v)] = v;
    edge_handles.resize(num_edges(tm));
    edge_vertices.resize(edge_handles.size());
    edge_faces.assign(edge_handles.size(), {-1, -1});
    for(edge_descriptor e : edges(tm))
    {
      const std::size_t i = get(eim, e);
      edge_handles[i] = e;
      edge_vertices[i] = {int(get(vim, source(e, tm))), int(get(vim, target(e, tm)))};
    }
    on_boundary.assign(vertex_handles.size(), 0);
    face_handles.reserve(num_faces(tm));
    for(face_descriptor f : faces(tm))
    {
      const halfedge_descriptor h0 = halfedge(f, tm), h1 = next(h0, tm), h2 = next(h1, tm);
      if(next(h2, tm) != h0)
        throw std::invalid_argument("the mesh has a face with more than three sides (face " +
                                    std::to_string(face_handles.size()) + "); it needs triangles");
      const int fi = int(face_handles.size());
      face_handles.push_back(f);
      face_halfedges.push_back({h0, h1, h2});
      const std::array<halfedge_descriptor, 3> h{h0, h1, h2};
      std::array<int, 3> cv, oe;
      for(int k = 0; k < 3; ++k)
      {
        cv[k] = int(get(vim, target(h[k], tm)));
        oe[k] = int(get(eim, edge(h[(k + 2) % 3], tm)));
        const int e = int(get(eim, edge(h[k], tm)));
        edge_faces[e][halfedge(edge_handles[e], tm) == h[k] ? 0 : 1] = fi;
      }
      corner_vertex.push_back(cv);
      opposite_edge.push_back(oe);
    }
    for(halfedge_descriptor h : halfedges(tm))
      if(is_border(h, tm)) on_boundary[get(vim, target(h, tm))] = 1;

    const auto him = CGAL::get_initialized_halfedge_index_map(tm);
    std::vector<std::array<int, 2>> position(num_halfedges(tm), {-1, -1});
    for(std::size_t f = 0; f < face_handles.size(); ++f)
      for(int k = 0; k < 3; ++k) position[get(him, face_halfedges[f][k])] = {int(f), k};
    across.resize(face_handles.size());
    for(std::size_t f = 0; f < face_handles.size(); ++f)
      for(int k = 0; k < 3; ++k) across[f][k] = position[get(him, opposite(face_halfedges[f][k], tm))];
  }
};

/// Throws std::invalid_argument unless `tm` is a connected triangulated surface with one
/// boundary loop and genus 0 (a topological disk); the message names what was found.
template <class TriangleMesh>
void check_triangulated_disk(const TriangleMesh& tm)
{
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  if(num_faces(tm) == 0) throw std::invalid_argument("the mesh has no faces");
  const auto fim = CGAL::get_initialized_face_index_map(tm);
  const auto him = CGAL::get_initialized_halfedge_index_map(tm);
  for(face_descriptor f : faces(tm))
    if(degree(f, tm) != 3)
      throw std::invalid_argument("the mesh has a face with " + std::to_string(degree(f, tm)) +
                                  " sides; it needs triangles");
  std::vector<int> component(num_faces(tm), -1);
  int components = 0;
  for(face_descriptor f0 : faces(tm))
  {
    if(component[get(fim, f0)] >= 0) continue;
    std::vector<face_descriptor> stack{f0};
    component[get(fim, f0)] = components;
    while(!stack.empty())
    {
      const face_descriptor f = stack.back();
      stack.pop_back();
      for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
      {
        const halfedge_descriptor o = opposite(h, tm);
        if(is_border(o, tm)) continue;
        const face_descriptor g = face(o, tm);
        if(component[get(fim, g)] < 0)
        {
          component[get(fim, g)] = components;
          stack.push_back(g);
        }
      }
    }
    ++components;
  }
  std::size_t loops = 0;
  std::vector<char> seen(num_halfedges(tm), 0);
  for(halfedge_descriptor h : halfedges(tm))
  {
    if(!is_border(h, tm) || seen[get(him, h)]) continue;
    ++loops;
    for(halfedge_descriptor g : CGAL::halfedges_around_face(h, tm)) seen[get(him, g)] = 1;
  }
  const long long chi = (long long)num_vertices(tm) - (long long)num_edges(tm) + (long long)num_faces(tm);
  if(components != 1)
    throw std::invalid_argument("the mesh has " + std::to_string(components) +
                                " connected components; the layout needs one disk");
  const long long genus = (2 - (long long)loops - chi) / 2;
  if(loops != 1 || genus != 0)
    throw std::invalid_argument("the mesh is not a disk: " + std::to_string(loops) + " boundary loop" +
                                (loops == 1 ? "" : "s") + ", genus " + std::to_string(genus) +
                                "; the layout needs one boundary loop and genus 0");
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CORNER_TABLE_H
