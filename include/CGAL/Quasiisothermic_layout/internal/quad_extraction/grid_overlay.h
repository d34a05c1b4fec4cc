// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The overlay of the integer grid on a seamless layout: every triangle is cut by the grid
// lines into pieces, each piece the intersection of the triangle with one grid cell. The
// pieces and their sides form a halfedge structure on the surface: every side knows the
// side of the neighbouring piece along the same segment (its twin), across triangle
// edges and across seams.
//
// Points are symbolic and every decision is an exact predicate on the layout's doubles:
// a point is a mesh vertex, a crossing of a grid line with the interior of an edge
// (computed once per edge, in the chart of the edge's canonical side, and mapped to the
// other side through the exact chart transition), or a grid point inside a triangle.
// Whether a point lies left or right of a grid line is a comparison of a coordinate with
// an integer, or the sign of an orientation determinant with an integer point.
//
// Included by extract_quad_mesh.h after `Quad_extraction_error`, which it throws.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_GRID_OVERLAY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_GRID_OVERLAY_H

#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/consistent_layout.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <string>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {
namespace quad_extraction {

/// A crossing of a grid line with the interior of an edge, in the chart of the edge's
/// canonical side; it lies on the line {x[a] = value[a]} for every axis a with on[a].
struct Edge_crossing
{
  Grid_integer value[2] = {0, 0};
  bool on[2] = {false, false};
  double lambda = 0; // position along the canonical side, from its source (0) to its target (1)
};

/// One side of a piece: the segment from `origin` to the origin of the next side.
struct Overlay_side
{
  enum : unsigned char { on_grid_line = 1, on_border = 2 };
  int origin = -1;
  int twin = -1; // the side of the other piece along the same segment; -1 on the border
  int piece = -1;
  unsigned char flags = 0;
};

/// The overlay. Vertex ids: [0, V) the mesh vertices, then the edge crossings in edge
/// order, then the grid points inside triangles.
struct Grid_overlay
{
  std::size_t number_of_mesh_vertices = 0;
  std::vector<std::size_t> crossing_begin; // per edge, and one past the last
  std::vector<Edge_crossing> crossings;
  std::vector<int> crossing_edge;
  std::vector<int> face_point_face;
  std::vector<std::array<Grid_integer, 2>> face_point_grid;

  std::vector<int> piece_begin; // per piece, and one past the last
  std::vector<int> piece_face;
  std::vector<Overlay_side> sides;
  std::vector<int> vertex_piece; // a piece with the mesh vertex as a corner, or -1

  std::size_t number_of_vertices() const
  {
    return number_of_mesh_vertices + crossings.size() + face_point_face.size();
  }
  std::size_t number_of_pieces() const { return piece_face.size(); }
  int next(int s) const
  {
    const int p = sides[std::size_t(s)].piece;
    return s + 1 == piece_begin[std::size_t(p) + 1] ? piece_begin[std::size_t(p)] : s + 1;
  }
  int target(int s) const { return sides[std::size_t(next(s))].origin; }

  enum class Kind { mesh_vertex, edge_crossing, face_point };
  Kind kind(int id) const
  {
    if(std::size_t(id) < number_of_mesh_vertices) return Kind::mesh_vertex;
    if(std::size_t(id) < number_of_mesh_vertices + crossings.size()) return Kind::edge_crossing;
    return Kind::face_point;
  }
  const Edge_crossing& crossing(int id) const { return crossings[std::size_t(id) - number_of_mesh_vertices]; }
  int edge_of_crossing(int id) const { return crossing_edge[std::size_t(id) - number_of_mesh_vertices]; }
  std::size_t face_point_index(int id) const { return std::size_t(id) - number_of_mesh_vertices - crossings.size(); }
};

namespace overlay_detail {

/// A point of one triangle, in the triangle's chart.
struct Local_point
{
  enum Kind : unsigned char { corner, side_crossing, grid_point };
  int id = -1;
  Kind kind = corner;
  int index = 0;    // corner index, or side index
  int position = 0; // position along the side, in the face's order (side crossings)
  bool on[2] = {false, false};
  Grid_integer value[2] = {0, 0};
  Uv approximate{{0, 0}};
};

/// What a polygon side lies on: side `side` of the triangle, or the grid line
/// {x[axis] = value} (a chord through the triangle's interior) when side < 0.
struct Support
{
  int side = -1;
  int axis = 0;
  Grid_integer value = 0;
};

struct Entry
{
  int point;       // local point
  Support support; // of the side from this point to the next one
};
using Polygon = std::vector<Entry>;

inline int sign(double x) { return (x > 0) - (x < 0); }

} // namespace overlay_detail

/// The overlay of `build_grid_overlay()`, one member per step: the crossings of every edge
/// with the grid lines; then face by face, its corners and side crossings as points of its
/// chart, the crossings indexed by grid line, the cut into strips between the u lines and of
/// every strip into pieces between the v lines, and the twins of the chords inside the face;
/// last the twins across the edges.
class Grid_overlay_builder
{
public:
  Grid_overlay_builder(const Layout_mesh& mesh, const Consistent_layout& layout)
    : mesh_(mesh), layout_(layout), nv_(int(mesh.number_of_vertices()))
  {}

  /// Builds the overlay once; throws `Quad_extraction_error` where its parts do not fit.
  Grid_overlay operator()()
  {
    find_edge_crossings();
    start_pieces();
    for(std::size_t f = 0; f < mesh_.number_of_faces(); ++f) cut_face(f);
    link_edge_twins();
    return std::move(G_);
  }

private:
  using Local_point = overlay_detail::Local_point;
  using Support = overlay_detail::Support;
  using Entry = overlay_detail::Entry;
  using Polygon = overlay_detail::Polygon;

  /// The crossings of one side of the face with the lines of one axis, by line.
  struct Side_index
  {
    Grid_integer first = 0;
    int step = 0;
    std::vector<int> point; // ordinal -> local point
  };

  /// The first slot of edge e in `slot_side_`.
  std::size_t slot_begin(std::size_t e) const { return G_.crossing_begin[e] + e; }

  /// The crossings of every edge, in the chart of its canonical side, ordered along it: each
  /// is computed once, and both sides of the edge see the same points.
  void find_edge_crossings()
  {
    const std::size_t ne = mesh_.number_of_edges();
    G_.number_of_mesh_vertices = mesh_.number_of_vertices();
    G_.crossing_begin.resize(ne + 1);
    for(std::size_t e = 0; e < ne; ++e)
    {
      G_.crossing_begin[e] = G_.crossings.size();
      find_crossings_of_edge(e);
    }
    G_.crossing_begin[ne] = G_.crossings.size();
  }

  /// The values of the lines {x[a] = value} strictly between A and B, in order from A.
  static void lines_between(const Uv& A, const Uv& B, int a, std::vector<Grid_integer>& list)
  {
    list.clear();
    if(A[a] < B[a])
      for(double x = std::floor(A[a]) + 1; x < B[a]; ++x) list.push_back(Grid_integer(x));
    else if(A[a] > B[a])
      for(double x = std::ceil(A[a]) - 1; x > B[a]; --x) list.push_back(Grid_integer(x));
  }

  /// The crossings of edge e with the u and the v lines, merged in order along the edge by
  /// an exact orientation test: a grid point on the edge is one crossing of both lines.
  void find_crossings_of_edge(std::size_t e)
  {
    const std::array<int, 4> s = mesh_.edge_faces(e);
    const Uv A = layout_.corner_uv[std::size_t(s[0])][std::size_t((s[1] + 2) % 3)];
    const Uv B = layout_.corner_uv[std::size_t(s[0])][std::size_t(s[1])];
    const double d[2] = {B[0] - A[0], B[1] - A[1]};
    for(int a = 0; a < 2; ++a) lines_between(A, B, a, line_values_[a]);
    const int slope_sign = overlay_detail::sign(d[0]) * overlay_detail::sign(d[1]);
    std::size_t iu = 0, iv = 0;
    const auto& U = line_values_[0];
    const auto& V = line_values_[1];
    while(iu < U.size() || iv < V.size())
    {
      Edge_crossing c;
      int order; // < 0: the u line comes first, > 0: the v line, 0: both at once
      if(iu == U.size()) order = 1;
      else if(iv == V.size()) order = -1;
      else order = -orientation(A, B, Uv{{double(U[iu]), double(V[iv])}}) * slope_sign;
      if(order <= 0)
      {
        c.on[0] = true;
        c.value[0] = U[iu];
        c.lambda = (double(U[iu]) - A[0]) / d[0];
      }
      if(order >= 0)
      {
        c.on[1] = true;
        c.value[1] = V[iv];
        if(order > 0 || std::abs(d[1]) > std::abs(d[0])) c.lambda = (double(V[iv]) - A[1]) / d[1];
      }
      if(order <= 0) ++iu;
      if(order >= 0) ++iv;
      // An edge along a grid line: all its crossings are on that line too.
      for(int a = 0; a < 2; ++a)
        if(d[a] == 0 && is_integer(A[a]))
        {
          c.on[a] = true;
          c.value[a] = Grid_integer(A[a]);
        }
      c.lambda = std::min(1.0, std::max(0.0, c.lambda));
      G_.crossings.push_back(c);
      G_.crossing_edge.push_back(int(e));
    }
  }

  /// The slots: the segments between consecutive points along an edge, n + 1 per edge with n
  /// crossings, each with the side of the piece on either side of the edge.
  void start_pieces()
  {
    const std::size_t nf = mesh_.number_of_faces();
    slot_side_.assign(G_.crossings.size() + mesh_.number_of_edges(), {{-1, -1}});
    G_.vertex_piece.assign(mesh_.number_of_vertices(), -1);
    G_.piece_begin.reserve(nf + G_.crossings.size() + 1);
    G_.piece_face.reserve(nf + G_.crossings.size());
    G_.sides.reserve(3 * nf + 4 * G_.crossings.size());
    G_.piece_begin.push_back(0);
  }

  /// Cuts face f into its pieces: the triangle into strips between consecutive u lines, the
  /// strips into pieces between consecutive v lines. Most triangles of a fine mesh meet no
  /// grid line: they are one piece.
  void cut_face(std::size_t f)
  {
    f_ = f;
    points_.clear();
    chords_.clear();
    add_corners();
    // The triangle: corner 2 -> (side 0) -> corner 0 -> (side 1) -> corner 1 -> (side 2).
    // The crossings become vertices as the grid lines cut the sides.
    triangle_ = {{2, Support{0, 0, 0}}, {0, Support{1, 0, 0}}, {1, Support{2, 0, 0}}};
    if(is_uncut())
    {
      describe_uncut_sides();
      emit_piece(triangle_);
      return;
    }
    for(int k = 0; k < 3; ++k)
    {
      add_side_crossings(k);
      index_side_crossings(k);
    }
    previous_line_ = current_line_ = 0;
    previous_points_.clear();
    current_points_.clear();
    cut_into_strips();
    cut_strips_into_pieces();
    pair_chords();
  }

  /// The corners of face f as its local points 0, 1, 2, with the grid lines they lie on.
  void add_corners()
  {
    const auto& P = layout_.corner_uv[f_];
    for(int k = 0; k < 3; ++k)
    {
      Local_point c;
      c.id = mesh_.corner_vertex[f_][std::size_t(k)];
      c.kind = Local_point::corner;
      c.index = k;
      for(int a = 0; a < 2; ++a)
        if(is_integer(P[std::size_t(k)][std::size_t(a)]))
        {
          c.on[a] = true;
          c.value[a] = Grid_integer(P[std::size_t(k)][std::size_t(a)]);
        }
      c.approximate = P[std::size_t(k)];
      points_.push_back(c);
    }
  }

  /// Whether no grid line crosses the interior of a side of face f.
  bool is_uncut() const
  {
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t e = std::size_t(mesh_.side_edge[f_][std::size_t(k)]);
      if(G_.crossing_begin[e + 1] != G_.crossing_begin[e]) return false;
    }
    return true;
  }

  /// The sides of an uncut face: no crossings, and whether each lies on a grid line.
  void describe_uncut_sides()
  {
    const auto& P = layout_.corner_uv[f_];
    for(int k = 0; k < 3; ++k)
    {
      const Uv& A = P[std::size_t((k + 2) % 3)];
      const Uv& B = P[std::size_t(k)];
      side_count_[std::size_t(k)] = 0;
      side_canonical_[std::size_t(k)] = mesh_.is_canonical_side(int(f_), k);
      side_on_grid_[std::size_t(k)] = (A[0] == B[0] && is_integer(A[0])) || (A[1] == B[1] && is_integer(A[1]));
    }
  }

  /// The crossings of side k of face f as local points, in the face's order along the side,
  /// with their grid lines mapped into the face's chart by the exact transition of the edge.
  void add_side_crossings(int k)
  {
    const std::size_t e = std::size_t(mesh_.side_edge[f_][std::size_t(k)]);
    const bool canonical = mesh_.is_canonical_side(int(f_), k);
    side_canonical_[std::size_t(k)] = canonical;
    const Grid_transform& T = layout_.edge_transition[e];
    const std::size_t b = G_.crossing_begin[e], n = G_.crossing_begin[e + 1] - b;
    side_count_[std::size_t(k)] = int(n);
    side_first_point_[std::size_t(k)] = int(points_.size());
    const Uv& A = layout_.corner_uv[f_][std::size_t((k + 2) % 3)];
    const Uv& B = layout_.corner_uv[f_][std::size_t(k)];
    for(std::size_t q = 0; q < n; ++q)
    {
      const std::size_t cq = canonical ? q : n - 1 - q;
      const Edge_crossing& c = G_.crossings[b + cq];
      Local_point lp;
      lp.id = nv_ + int(b + cq);
      lp.kind = Local_point::side_crossing;
      lp.index = k;
      lp.position = int(q);
      if(canonical || T.is_identity())
      {
        for(int a = 0; a < 2; ++a)
        {
          lp.on[a] = c.on[a];
          lp.value[a] = c.value[a];
        }
      }
      else if(c.on[0] && c.on[1])
      {
        const Uv p = T.apply(Uv{{double(c.value[0]), double(c.value[1])}});
        lp.on[0] = lp.on[1] = true;
        lp.value[0] = Grid_integer(p[0]);
        lp.value[1] = Grid_integer(p[1]);
      }
      else
      {
        const int a = c.on[0] ? 0 : 1;
        const auto line = T.apply_to_line(a, c.value[a]);
        lp.on[line.first] = true;
        lp.value[line.first] = line.second;
      }
      const double t = canonical ? c.lambda : 1 - c.lambda;
      lp.approximate = {{A[0] + t * (B[0] - A[0]), A[1] + t * (B[1] - A[1])}};
      points_.push_back(lp);
    }
  }

  /// Indexes the crossings of side k by grid line, and checks them against this chart: the
  /// side must meet every line of each axis between its ends, in order, once.
  void index_side_crossings(int k)
  {
    const std::size_t e = std::size_t(mesh_.side_edge[f_][std::size_t(k)]);
    const std::size_t n = std::size_t(side_count_[std::size_t(k)]);
    const Uv& A = layout_.corner_uv[f_][std::size_t((k + 2) % 3)];
    const Uv& B = layout_.corner_uv[f_][std::size_t(k)];
    side_on_grid_[std::size_t(k)] = false;
    for(int a = 0; a < 2; ++a)
    {
      Side_index& index = side_index_[std::size_t(k)][std::size_t(a)];
      index.point.clear();
      index.step = A[a] < B[a] ? 1 : (A[a] > B[a] ? -1 : 0);
      index.first = index.step > 0 ? Grid_integer(std::floor(A[a]) + 1) : Grid_integer(std::ceil(A[a]) - 1);
      if(index.step == 0)
      {
        // No grid line of this axis crosses the side; it may lie on one.
        if(is_integer(A[a])) side_on_grid_[std::size_t(k)] = true;
        continue;
      }
      for(std::size_t q = 0; q < n; ++q)
      {
        const Local_point& lp = points_[std::size_t(side_first_point_[std::size_t(k)]) + q];
        if(!lp.on[a]) continue;
        if(lp.value[a] != index.first + Grid_integer(index.step) * Grid_integer(index.point.size()))
          throw Quad_extraction_error("internal error: the crossings of " + mesh_.edge_name(e) +
                                      " do not match between its two sides");
        index.point.push_back(side_first_point_[std::size_t(k)] + int(q));
      }
      const Grid_integer count =
        index.step > 0 ? Grid_integer(std::ceil(B[a])) - index.first : index.first - Grid_integer(std::floor(B[a]));
      if(count != Grid_integer(index.point.size()))
        throw Quad_extraction_error("internal error: the crossings of " + mesh_.edge_name(e) +
                                    " do not match between its two sides");
    }
  }

  /// Which side of the line {x[axis] = c} local point p is on, exactly.
  int classify(const Local_point& p, int axis, Grid_integer c) const
  {
    const auto& P = layout_.corner_uv[f_];
    if(p.on[axis]) return (p.value[axis] > c) - (p.value[axis] < c);
    if(p.kind == Local_point::corner)
    {
      const double x = P[std::size_t(p.index)][std::size_t(axis)], y = double(c);
      return (x > y) - (x < y);
    }
    // A crossing of side k with the line {x[other] = value[other]} only.
    const int k = p.index, other = 1 - axis;
    const Uv& A = P[std::size_t((k + 2) % 3)];
    const Uv& B = P[std::size_t(k)];
    Uv q;
    q[std::size_t(axis)] = double(c);
    q[std::size_t(other)] = double(p.value[other]);
    const int o = orientation(A, B, q);
    // For X on AB and Q on the same line {x[other] = const}: the orientation of (A, B, Q)
    // is sign(dv) * (u_X - u_Q) for axis u, and -sign(du) * (v_X - v_Q) for axis v.
    return axis == 0 ? o * overlay_detail::sign(B[1] - A[1]) : -o * overlay_detail::sign(B[0] - A[0]);
  }

  /// The local point where the polygon side with support `s` meets the line {x[axis] = c}: a
  /// crossing of a triangle side, or a grid point on a u chord (the v lines cut the strips),
  /// made by the strip on the left of the chord and found again, in increasing v, by the
  /// strip on its right.
  int intersection(const Support& s, int axis, Grid_integer c)
  {
    if(s.side >= 0)
    {
      const Side_index& index = side_index_[std::size_t(s.side)][std::size_t(axis)];
      const Grid_integer ordinal = (c - index.first) * Grid_integer(index.step);
      if(index.step == 0 || ordinal < 0 || ordinal >= Grid_integer(index.point.size()))
        throw Quad_extraction_error("internal error: a grid line misses a crossing of face " + std::to_string(f_));
      return index.point[std::size_t(ordinal)];
    }
    if(s.value == previous_line_)
    {
      auto it = std::lower_bound(previous_points_.begin(), previous_points_.end(), std::make_pair(c, -1));
      if(it == previous_points_.end() || it->first != c)
        throw Quad_extraction_error("internal error: a grid point of face " + std::to_string(f_) +
                                    " is seen from one side of its grid line only");
      return it->second;
    }
    if(s.value != current_line_)
      throw Quad_extraction_error("internal error: a chord of face " + std::to_string(f_) + " is out of order");
    Local_point lp;
    lp.id = nv_ + int(G_.crossings.size() + G_.face_point_face.size());
    lp.kind = Local_point::grid_point;
    lp.on[0] = lp.on[1] = true;
    lp.value[0] = s.value;
    lp.value[1] = c;
    lp.approximate = {{double(s.value), double(c)}};
    G_.face_point_face.push_back(int(f_));
    G_.face_point_grid.push_back({{s.value, c}});
    const int index = int(points_.size());
    points_.push_back(lp);
    current_points_.emplace_back(c, index);
    return index;
  }

  /// Splits a convex polygon by {x[axis] = c} into the parts below and above the line.
  void split(const Polygon& poly, int axis, Grid_integer c, Polygon& below, Polygon& above)
  {
    below.clear();
    above.clear();
    const std::size_t n = poly.size();
    cls_.resize(n);
    bool negative = false, positive = false;
    for(std::size_t i = 0; i < n; ++i)
    {
      cls_[i] = classify(points_[std::size_t(poly[i].point)], axis, c);
      negative |= cls_[i] < 0;
      positive |= cls_[i] > 0;
    }
    if(!positive)
    {
      below = poly;
      return;
    }
    if(!negative)
    {
      above = poly;
      return;
    }
    const Support chord{-1, axis, c};
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t j = (i + 1) % n;
      const int si = cls_[i], sj = cls_[j];
      const Entry& entry = poly[i];
      if(si <= 0) below.push_back({entry.point, (si == 0 && sj > 0) ? chord : entry.support});
      if(si >= 0) above.push_back({entry.point, (si == 0 && sj < 0) ? chord : entry.support});
      if(si * sj < 0)
      {
        const int x = intersection(entry.support, axis, c);
        if(si < 0)
        {
          below.push_back({x, chord});
          above.push_back({x, entry.support});
        }
        else
        {
          above.push_back({x, chord});
          below.push_back({x, entry.support});
        }
      }
    }
  }

  /// Adds `poly` as a piece of face f. A side along a triangle side takes its slot on the
  /// edge, for the twins across it; a chord waits for its twin in this face.
  void emit_piece(const Polygon& poly)
  {
    const int piece = int(G_.piece_face.size());
    G_.piece_face.push_back(int(f_));
    for(std::size_t i = 0; i < poly.size(); ++i)
    {
      const Local_point& a = points_[std::size_t(poly[i].point)];
      const Local_point& b = points_[std::size_t(poly[(i + 1) % poly.size()].point)];
      const Support& s = poly[i].support;
      Overlay_side side;
      side.origin = a.id;
      side.piece = piece;
      const int index = int(G_.sides.size());
      if(a.kind == Local_point::corner && G_.vertex_piece[std::size_t(a.id)] < 0)
        G_.vertex_piece[std::size_t(a.id)] = piece;
      if(s.side >= 0) take_slot(a, s.side, index, side);
      else
      {
        side.flags |= Overlay_side::on_grid_line;
        chords_.emplace_back(std::min(a.id, b.id), std::max(a.id, b.id), index);
      }
      G_.sides.push_back(side);
    }
    G_.piece_begin.push_back(int(G_.sides.size()));
  }

  /// Piece side `index`, from local point `a` along side k of face f: its flags, and the slot
  /// it holds on the edge, which no other piece on this side of the edge may hold.
  void take_slot(const Local_point& a, int k, int index, Overlay_side& side)
  {
    const std::size_t e = std::size_t(mesh_.side_edge[f_][std::size_t(k)]);
    if(side_on_grid_[std::size_t(k)]) side.flags |= Overlay_side::on_grid_line;
    if(mesh_.is_border_edge(int(e))) side.flags |= Overlay_side::on_border;
    int position; // of the start point along the side, -1 for its first corner
    if(a.kind == Local_point::corner && a.index == (k + 2) % 3) position = -1;
    else if(a.kind == Local_point::side_crossing && a.index == k) position = a.position;
    else throw Quad_extraction_error("internal error: a piece side of face " + std::to_string(f_) + " leaves its edge");
    const int n = side_count_[std::size_t(k)];
    const int slot = side_canonical_[std::size_t(k)] ? position + 1 : n - (position + 1);
    auto& cell = slot_side_[slot_begin(e) + std::size_t(slot)][side_canonical_[std::size_t(k)] ? 0 : 1];
    if(cell >= 0)
      throw Quad_extraction_error("internal error: two pieces of face " + std::to_string(f_) +
                                  " share an edge segment");
    cell = index;
  }

  /// Keeps `poly` as the next strip, with the u line on its right. (The polygons are
  /// assigned into kept vectors, whose storage is reused from face to face.)
  void add_strip(const Polygon& poly, Grid_integer right_line)
  {
    if(strips_.size() == strip_count_) strips_.emplace_back();
    strips_[strip_count_] = poly;
    if(strip_right_.size() == strip_count_) strip_right_.emplace_back();
    strip_right_[strip_count_++] = right_line;
  }

  /// Splits the triangle of face f by the u lines into strips, from left to right.
  void cut_into_strips()
  {
    const auto& P = layout_.corner_uv[f_];
    strip_count_ = 0;
    const double lo = std::min({P[0][0], P[1][0], P[2][0]}), hi = std::max({P[0][0], P[1][0], P[2][0]});
    rest_ = triangle_;
    for(double x = std::ceil(lo); x <= hi; ++x)
    {
      split(rest_, 0, Grid_integer(x), left_, right_);
      if(!left_.empty()) add_strip(left_, Grid_integer(x));
      rest_.swap(right_);
      if(rest_.empty()) break;
    }
    if(!rest_.empty()) add_strip(rest_, Grid_integer(std::floor(hi)) + 1);
  }

  /// Splits every strip by the v lines into pieces, from bottom to top. The grid points on
  /// the u line between two strips are made by the left one and found by the right one.
  void cut_strips_into_pieces()
  {
    for(std::size_t si = 0; si < strip_count_; ++si)
    {
      const Polygon& strip = strips_[si];
      previous_line_ = si > 0 ? strip_right_[si - 1] : std::numeric_limits<Grid_integer>::min();
      current_line_ = strip_right_[si];
      previous_points_.swap(current_points_);
      current_points_.clear();
      double lo = strip.empty() ? 0 : points_[std::size_t(strip[0].point)].approximate[1], hi = lo;
      for(const Entry& en : strip)
      {
        lo = std::min(lo, points_[std::size_t(en.point)].approximate[1]);
        hi = std::max(hi, points_[std::size_t(en.point)].approximate[1]);
      }
      const double margin = 1e-7 * (1 + std::max(std::abs(lo), std::abs(hi)));
      strip_rest_ = strip;
      for(double y = std::ceil(lo - margin); y <= hi + margin; ++y)
      {
        split(strip_rest_, 1, Grid_integer(y), left_, right_);
        if(!left_.empty()) emit_piece(left_);
        strip_rest_.swap(right_);
        if(strip_rest_.empty()) break;
      }
      if(!strip_rest_.empty()) emit_piece(strip_rest_);
    }
  }

  /// The chords of face f are each shared by two of its pieces: they are each other's twins.
  void pair_chords()
  {
    std::sort(chords_.begin(), chords_.end());
    if(chords_.size() % 2 != 0)
      throw Quad_extraction_error("internal error: an unpaired chord in face " + std::to_string(f_));
    for(std::size_t i = 0; i < chords_.size(); i += 2)
    {
      const auto& a = chords_[i];
      const auto& b = chords_[i + 1];
      if(std::get<0>(a) != std::get<0>(b) || std::get<1>(a) != std::get<1>(b))
        throw Quad_extraction_error("internal error: an unpaired chord in face " + std::to_string(f_));
      G_.sides[std::size_t(std::get<2>(a))].twin = std::get<2>(b);
      G_.sides[std::size_t(std::get<2>(b))].twin = std::get<2>(a);
    }
  }

  /// The twins across the edges: the two sides that hold a slot, which must run between the
  /// same points. Every slot must be held on each side of the edge that has a face.
  void link_edge_twins()
  {
    for(std::size_t e = 0; e < mesh_.number_of_edges(); ++e)
    {
      const std::size_t n = G_.crossing_begin[e + 1] - G_.crossing_begin[e];
      const bool border = mesh_.is_border_edge(int(e));
      for(std::size_t s = 0; s <= n; ++s)
      {
        const auto& pair = slot_side_[slot_begin(e) + s];
        if(pair[0] < 0 || (!border && pair[1] < 0))
          throw Quad_extraction_error("internal error: a segment of " + mesh_.edge_name(e) + " has no piece");
        if(border) continue;
        Overlay_side& a = G_.sides[std::size_t(pair[0])];
        Overlay_side& b = G_.sides[std::size_t(pair[1])];
        if(a.origin != G_.target(pair[1]) || b.origin != G_.target(pair[0]))
          throw Quad_extraction_error("internal error: the segments of " + mesh_.edge_name(e) +
                                      " do not match between its two sides");
        a.twin = pair[1];
        b.twin = pair[0];
      }
    }
  }

  const Layout_mesh& mesh_;
  const Consistent_layout& layout_;
  const int nv_; // the id of the first crossing
  Grid_overlay G_;
  std::vector<std::array<int, 2>> slot_side_; // per slot, the piece side on either side of the edge
  std::vector<Grid_integer> line_values_[2];  // of the edge at hand, per axis

  // The face being cut, reused from face to face.
  std::size_t f_ = 0;
  std::vector<Local_point> points_;
  Polygon triangle_, rest_, left_, right_, strip_rest_;
  std::vector<Polygon> strips_;
  std::vector<Grid_integer> strip_right_; // the u line on the right of each strip
  std::size_t strip_count_ = 0;
  std::vector<std::tuple<int, int, int>> chords_; // (smaller id, larger id, side)
  Grid_integer previous_line_ = 0, current_line_ = 0; // the u lines left and right of the strip at hand
  std::vector<std::pair<Grid_integer, int>> previous_points_, current_points_; // (v, local point) on them
  std::array<std::array<Side_index, 2>, 3> side_index_;
  std::array<int, 3> side_count_{}, side_first_point_{};
  std::array<bool, 3> side_canonical_{}, side_on_grid_{};
  std::vector<int> cls_; // the classification of a polygon's points by `split()`
};

/// Cuts every triangle of the seamless layout by the integer grid.
inline Grid_overlay build_grid_overlay(const Layout_mesh& mesh, const Consistent_layout& layout)
{
  return Grid_overlay_builder(mesh, layout)();
}

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_GRID_OVERLAY_H
