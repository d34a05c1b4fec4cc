// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// From the overlay to the faces of the quad mesh. The pieces of one grid cell are glued
// across every triangle edge that is not on a grid line, seams included: what remains
// connected is one face, a whole cell in the interior and a trimmed one at the border.
// The boundary of each face is walked around the overlay; along it only the points where
// the quad mesh has a vertex are kept: grid points, points on the input border (the grid
// lines' crossings with it and the input's own border vertices), and points where other
// than two grid segments meet. A grid segment with the same face on both sides (the slit
// that a grid line through a +pi cone leaves) is not a face boundary and disappears.
//
// Included by extract_quad_mesh.h after `Quad_extraction_error`, which it throws.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CELL_FACES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CELL_FACES_H

#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/grid_overlay.h>

#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {
namespace quad_extraction {

/// The faces of the quad mesh as cycles of overlay vertex ids.
struct Cell_faces
{
  std::vector<int> face_begin; // per face, and one past the last
  std::vector<int> corners;    // overlay vertex ids, counterclockwise
  std::vector<char> trimmed;   // per face: it has a side on the input border
  std::vector<int> face_of_piece;
  std::vector<char> kept;      // per overlay vertex: it is a vertex of the quad mesh
  std::vector<char> on_border; // per overlay vertex
  std::vector<char> grid_point;
  std::size_t slit_segments = 0;

  std::size_t number_of_faces() const { return face_begin.size() - 1; }
};

inline Cell_faces extract_cell_faces(const Layout_mesh& mesh, const Consistent_layout& layout, const Grid_overlay& G)
{
  const std::size_t np = G.number_of_pieces(), ns = G.sides.size(), nv = G.number_of_vertices();
  Cell_faces out;

  // Where every overlay vertex lies.
  out.on_border.assign(nv, 0);
  out.grid_point.assign(nv, 0);
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    out.on_border[v] = mesh.on_border[v];
    out.grid_point[v] = is_integer(layout.vertex_uv[v][0]) && is_integer(layout.vertex_uv[v][1]);
  }
  for(std::size_t i = 0; i < G.crossings.size(); ++i)
  {
    const std::size_t id = G.number_of_mesh_vertices + i;
    out.on_border[id] = mesh.is_border_edge(G.crossing_edge[i]);
    out.grid_point[id] = G.crossings[i].on[0] && G.crossings[i].on[1];
  }
  for(std::size_t id = G.number_of_mesh_vertices + G.crossings.size(); id < nv; ++id) out.grid_point[id] = 1;

  // Pieces of one cell, glued across edges that are not on a grid line.
  Union_find cells(np);
  for(std::size_t s = 0; s < ns; ++s)
  {
    const Overlay_side& side = G.sides[s];
    if(side.twin >= 0 && !(side.flags & Overlay_side::on_grid_line))
      cells.unite(side.piece, G.sides[std::size_t(side.twin)].piece);
  }
  std::vector<char> boundary(ns, 0);
  for(std::size_t s = 0; s < ns; ++s)
  {
    const Overlay_side& side = G.sides[s];
    if(side.twin < 0) boundary[s] = 1;
    else if(side.flags & Overlay_side::on_grid_line)
    {
      if(cells.find(side.piece) != cells.find(G.sides[std::size_t(side.twin)].piece)) boundary[s] = 1;
      else ++out.slit_segments;
    }
  }
  out.slit_segments /= 2;

  // The number of quad mesh edges at every overlay vertex.
  std::vector<int> degree(nv, 0);
  for(std::size_t s = 0; s < ns; ++s)
    if(boundary[s])
    {
      ++degree[std::size_t(G.sides[s].origin)];
      if(G.sides[s].twin < 0) ++degree[std::size_t(G.target(int(s)))];
    }
  out.kept.assign(nv, 0);
  for(std::size_t v = 0; v < nv; ++v)
    out.kept[v] = degree[v] > 0 && (out.grid_point[v] || out.on_border[v] || degree[v] != 2);

  // Walk the boundary of every cell: from a boundary side, the next one is found by turning
  // around its target through the cell's interior.
  std::vector<char> visited(ns, 0);
  std::vector<int> face_of_cell(np, -1);
  out.face_begin.push_back(0);
  for(std::size_t s0 = 0; s0 < ns; ++s0)
  {
    if(!boundary[s0] || visited[s0]) continue;
    const int cell = cells.find(G.sides[s0].piece);
    if(face_of_cell[std::size_t(cell)] >= 0)
      throw Quad_extraction_error(
        "a grid cell meets the surface in a region with more than one boundary (around face " +
        std::to_string(G.piece_face[std::size_t(G.sides[s0].piece)]) +
        " of the input): the surface has a hole smaller than a cell, or the layout overlaps itself");
    face_of_cell[std::size_t(cell)] = int(out.face_begin.size()) - 1;
    bool trimmed = false;
    int s = int(s0);
    std::size_t steps = 0;
    do
    {
      visited[std::size_t(s)] = 1;
      if(G.sides[std::size_t(s)].twin < 0) trimmed = true;
      const int v = G.sides[std::size_t(s)].origin;
      if(out.kept[std::size_t(v)]) out.corners.push_back(v);
      int t = G.next(s);
      while(!boundary[std::size_t(t)])
      {
        t = G.next(G.sides[std::size_t(t)].twin);
        if(++steps > 4 * ns) throw Quad_extraction_error("internal error: a cell boundary does not close");
      }
      s = t;
      if(++steps > 4 * ns) throw Quad_extraction_error("internal error: a cell boundary does not close");
    } while(s != int(s0));
    out.face_begin.push_back(int(out.corners.size()));
    out.trimmed.push_back(trimmed);
  }
  out.face_of_piece.resize(np);
  for(std::size_t p = 0; p < np; ++p) out.face_of_piece[p] = face_of_cell[std::size_t(cells.find(int(p)))];
  return out;
}

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CELL_FACES_H
