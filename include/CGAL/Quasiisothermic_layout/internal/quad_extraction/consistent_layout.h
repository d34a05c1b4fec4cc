// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The layout as the quad extraction sees it: an index-based triangle mesh whose corners
// carry uv coordinates, the grid symmetry that relates the two charts across every edge,
// and the cones found from the holonomy around interior vertices.
//
// The corner coordinates are made exactly consistent before anything is intersected: each
// vertex gets one reference position, and its corner in every face is the chart transition
// x -> R x + t (R a quarter turn, t integer) of the faces crossed on the way around it
// applied to that position. Next to a seam the reference is rounded to a dyadic grid fine
// enough to be harmless (2^-49 of the layout's extent) and coarse enough that the
// transitions are exact in double precision; elsewhere it is the given uv. A cone vertex is
// placed on the fixed point of its holonomy, which is a half-integer point. After this, the
// exact predicates answer every question about one edge identically from both of its sides.
//
// Included by extract_quad_mesh.h after `Quad_extraction_error`, which it throws.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CONSISTENT_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CONSISTENT_LAYOUT_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

namespace internal {
namespace quad_extraction {

using Uv = std::array<double, 2>;
using Grid_integer = std::int64_t;

inline std::string format_uv(const Uv& p)
{
  std::ostringstream os;
  os.precision(17);
  os << '(' << p[0] << ", " << p[1] << ')';
  return os.str();
}

/// A symmetry of the integer grid that keeps the orientation: x -> R^r x + t, with R the
/// counterclockwise quarter turn and t an integer vector (stored exactly in doubles).
struct Grid_transform
{
  int quarter_turns = 0; // 0..3
  Uv t{{0, 0}};

  static Uv rotate(const Uv& p, int r)
  {
    switch(r & 3)
    {
    case 0: return p;
    case 1: return {{-p[1], p[0]}};
    case 2: return {{-p[0], -p[1]}};
    default: return {{p[1], -p[0]}};
    }
  }
  Uv apply(const Uv& p) const
  {
    const Uv q = rotate(p, quarter_turns);
    return {{q[0] + t[0], q[1] + t[1]}};
  }
  Grid_transform inverse() const
  {
    Grid_transform g;
    g.quarter_turns = (4 - quarter_turns) & 3;
    const Uv s = rotate(t, g.quarter_turns);
    g.t = {{-s[0], -s[1]}};
    return g;
  }
  bool is_identity() const { return quarter_turns == 0 && t[0] == 0 && t[1] == 0; }

  /// The image of the grid line {x[axis] = value}: again a grid line, returned as
  /// (axis, value).
  std::pair<int, Grid_integer> apply_to_line(int axis, Grid_integer value) const
  {
    Uv p{{0, 0}};
    p[axis] = double(value);
    const Uv q = apply(p);
    const int image_axis = (quarter_turns & 1) ? 1 - axis : axis;
    return {image_axis, Grid_integer(q[image_axis])};
  }
};

/// a o b: first b, then a.
inline Grid_transform compose(const Grid_transform& a, const Grid_transform& b)
{
  Grid_transform c;
  c.quarter_turns = (a.quarter_turns + b.quarter_turns) & 3;
  const Uv s = Grid_transform::rotate(b.t, a.quarter_turns);
  c.t = {{s[0] + a.t[0], s[1] + a.t[1]}};
  return c;
}

/// The fixed point of a transform with a proper rotation: (I - R) x = t. The determinant
/// of I - R is 2 or 4, so the solution is a half-integer point, exact in doubles.
inline Uv fixed_point(const Grid_transform& g)
{
  const double a = g.t[0], b = g.t[1];
  switch(g.quarter_turns)
  {
  case 1: return {{0.5 * (a - b), 0.5 * (a + b)}};
  case 2: return {{0.5 * a, 0.5 * b}};
  case 3: return {{0.5 * (a + b), 0.5 * (b - a)}};
  default: return {{0, 0}};
  }
}

inline bool is_integer(double x) { return std::floor(x) == x; }

/// The exact orientation of three uv points (filtered exact predicate).
inline int orientation(const Uv& a, const Uv& b, const Uv& c)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  return int(CGAL::orientation(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]), K::Point_2(c[0], c[1])));
}

/// The mesh of a layout: the package's index of the triangle mesh with the uv of every
/// corner. An edge's canonical side is the one of smaller id; crossings of grid lines with
/// the edge are computed in its chart.
struct Layout_mesh : Indexed_triangle_mesh
{
  std::vector<std::array<Uv, 3>> corner_uv; ///< per face, as given by the layout

  std::string edge_name(std::size_t e) const
  {
    return "the edge between vertices " + std::to_string(edge_vertices[e][0]) + " and " + std::to_string(edge_vertices[e][1]);
  }

  /// The face and side index of the canonical side of edge e, then those of the other
  /// side ({-1, -1} on the border).
  std::array<int, 4> edge_faces(std::size_t e) const
  {
    std::array<int, 2> s = edge_sides[e];
    if(s[1] >= 0 && s[1] < s[0]) std::swap(s[0], s[1]);
    return {{s[0] / 3, s[0] % 3, s[1] < 0 ? -1 : s[1] / 3, s[1] < 0 ? -1 : s[1] % 3}};
  }
  /// The face and side across side k of f, or {-1, -1}.
  std::array<int, 2> across(int f, int k) const
  {
    const int o = opposite_side(3 * f + k);
    return o < 0 ? std::array<int, 2>{{-1, -1}} : std::array<int, 2>{{o / 3, o % 3}};
  }
  bool is_canonical_side(int f, int k) const
  {
    const int o = opposite_side(3 * f + k);
    return o < 0 || 3 * f + k < o;
  }
};

/// A vertex with a proper holonomy: the layout has a cone there.
struct Cone_vertex
{
  int vertex = -1;
  int holonomy_quarter_turns = 0; ///< rotation of the chart after one turn around the vertex
  double angle_sum = 0;           ///< sum of the layout's triangle angles at the vertex
};

/// The layout made exactly consistent on the grid: its corners, the chart transitions
/// across its edges and its cone vertices.
struct Consistent_layout
{
  std::vector<std::array<Uv, 3>> corner_uv;  // exact, consistent across every edge
  std::vector<Uv> vertex_uv;                 // the reference position of each vertex
  std::vector<Grid_transform> edge_transition; // canonical chart -> chart of the second side
  std::vector<Cone_vertex> cones;
  std::size_t seam_edges = 0;                // edges with a transition other than the identity
  std::size_t snapped_border_vertices = 0;   // border vertices moved onto a grid line they nearly touched
  double max_uv_change = 0;                  // largest move of a corner by the rounding
};

/// Computes the transitions, checks that the layout is seamless up to `tolerance` (grid
/// units), and rounds the corners to exactly consistent positions. A border vertex whose
/// coordinate is within `border_snap` of an integer is put on that grid line, unless that
/// would fold a triangle: a border that runs along a grid line up to round-off (a border
/// that is a curvature line) would otherwise zigzag across it and leave slivers.
inline Consistent_layout make_consistent_layout(const Layout_mesh& mesh, double tolerance, double border_snap = 0)
{
  const std::size_t nf = mesh.number_of_faces(), ne = mesh.number_of_edges();
  Consistent_layout out;
  out.edge_transition.resize(ne);

  double extent = 1;
  for(const auto& face : mesh.corner_uv)
    for(const Uv& p : face)
    {
      if(!std::isfinite(p[0]) || !std::isfinite(p[1]))
        throw Quad_extraction_error("the layout has a non-finite uv coordinate");
      extent = std::max({extent, std::abs(p[0]), std::abs(p[1])});
    }
  const int exponent = std::ilogb(extent) + 2; // 2^exponent > 2 * extent
  if(exponent > 40)
    throw Quad_extraction_error("the layout's uv coordinates reach " + std::to_string(extent) +
                                " grid units; the grid would have more than 2^40 lines");
  const double quantum = std::ldexp(1.0, exponent - 49);
  const double scale_tolerance = tolerance * std::max(1.0, extent);
  auto snap = [quantum](const Uv& p) { return Uv{{std::round(p[0] / quantum) * quantum, std::round(p[1] / quantum) * quantum}}; };
  auto distance = [](const Uv& a, const Uv& b) { return std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1])); };

  // The transition of every interior edge, from the uv of its two ends on both sides.
  for(std::size_t e = 0; e < ne; ++e)
  {
    const std::array<int, 4> s = mesh.edge_faces(e);
    if(s[2] < 0) continue;
    const auto& cf = mesh.corner_uv[std::size_t(s[0])];
    const auto& cg = mesh.corner_uv[std::size_t(s[2])];
    // Side s[1] of f runs from corner s[1]+2 (a) to corner s[1] (b); side s[3] of g the other way.
    const Uv af = cf[std::size_t((s[1] + 2) % 3)], bf = cf[std::size_t(s[1])];
    const Uv bg = cg[std::size_t((s[3] + 2) % 3)], ag = cg[std::size_t(s[3])];
    Grid_transform T;
    if(!(af == ag && bf == bg))
    {
      const double df[2] = {bf[0] - af[0], bf[1] - af[1]}, dg[2] = {bg[0] - ag[0], bg[1] - ag[1]};
      const double turn = std::atan2(df[0] * dg[1] - df[1] * dg[0], df[0] * dg[0] + df[1] * dg[1]);
      T.quarter_turns = int(std::lround(turn / (0.5 * pi))) & 3;
      const Uv r = Grid_transform::rotate(af, T.quarter_turns);
      T.t = {{std::round(ag[0] - r[0]), std::round(ag[1] - r[1])}};
      const double residual = std::max(distance(T.apply(af), ag), distance(T.apply(bf), bg));
      if(!(residual <= scale_tolerance))
      {
        const Uv tr{{ag[0] - r[0], ag[1] - r[1]}};
        throw Quad_extraction_error(
          "the layout is not seamless across " + mesh.edge_name(e) +
          ": its two sides differ by more than a rotation by a multiple of pi/2 and an integer translation "
          "(nearest: " + std::to_string(90 * T.quarter_turns) + " degrees and translation " + format_uv(tr) +
          ", residual " + std::to_string(residual) + " grid units)");
      }
    }
    out.edge_transition[e] = T;
    if(!T.is_identity()) ++out.seam_edges;
  }

  // Corners around each vertex, in rotation order: from corner k of f across side k+1 to
  // the corner of the same vertex in the next face. A border vertex's fan starts at the
  // corner whose side k is a border edge.
  std::vector<std::array<int, 2>> fan_start(mesh.number_of_vertices(), {{-1, -1}});
  for(std::size_t f = 0; f < nf; ++f)
    for(int k = 0; k < 3; ++k)
    {
      auto& c = fan_start[std::size_t(mesh.corner_vertex[f][std::size_t(k)])];
      if(c[0] < 0 || (mesh.is_border_edge(mesh.side_edge[f][std::size_t(k)]) &&
                      !mesh.is_border_edge(mesh.side_edge[std::size_t(c[0])][std::size_t(c[1])])))
        c = {{int(f), k}};
    }

  // Every vertex gets one reference position; its corner in each face is the reference
  // mapped through the transitions crossed on the way around it. A vertex next to a seam has
  // its reference rounded to the dyadic grid, so that these maps are exact; the corners of
  // every other vertex keep their given value (those of its first corner).
  out.corner_uv.assign(nf, {});
  out.vertex_uv.assign(mesh.number_of_vertices(), Uv{{0, 0}});
  std::vector<char> reached(3 * nf, 0);
  std::vector<std::array<int, 2>> fan;
  std::vector<Grid_transform> wedge;
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    const auto start = fan_start[v];
    if(start[0] < 0) continue;
    fan.clear();
    wedge.clear();
    std::array<int, 2> c = start;
    Grid_transform W;
    bool closed = false, seam = false;
    for(;;)
    {
      std::size_t corner = 3 * std::size_t(c[0]) + std::size_t(c[1]);
      if(reached[corner]) throw Quad_extraction_error("the mesh is not manifold at vertex " + std::to_string(v));
      reached[corner] = 1;
      fan.push_back(c);
      wedge.push_back(W);
      const int side = (c[1] + 1) % 3;
      const auto next = mesh.across(c[0], side);
      if(next[0] < 0) break;
      const std::size_t e = std::size_t(mesh.side_edge[std::size_t(c[0])][std::size_t(side)]);
      if(!out.edge_transition[e].is_identity())
      {
        seam = true;
        const Grid_transform& T = out.edge_transition[e];
        W = compose(mesh.is_canonical_side(c[0], side) ? T : T.inverse(), W);
      }
      if(next == start)
      {
        closed = true;
        break;
      }
      c = next;
    }
    const Uv& given = mesh.corner_uv[std::size_t(start[0])][std::size_t(start[1])];
    Uv reference = seam ? snap(given) : given;
    if(closed && !W.is_identity())
    {
      // W is the holonomy: the chart of the first corner after one turn.
      if(W.quarter_turns == 0)
        throw Quad_extraction_error("the layout is not seamless around vertex " + std::to_string(v) +
                                    ": going once around it translates the grid by " + format_uv(W.t) +
                                    " without rotating it");
      reference = fixed_point(W);
      if(!(distance(reference, given) <= scale_tolerance))
        throw Quad_extraction_error("the layout is not seamless at the cone at vertex " + std::to_string(v) +
                                    ": its uv " + format_uv(given) + " is not the fixed point " +
                                    format_uv(reference) + " of the charts around it (a half-integer point)");
      Cone_vertex cone;
      cone.vertex = int(v);
      cone.holonomy_quarter_turns = W.quarter_turns;
      out.cones.push_back(cone);
    }
    out.vertex_uv[v] = reference;
    for(std::size_t i = 0; i < fan.size(); ++i)
    {
      const Uv p = seam ? wedge[i].apply(reference) : reference;
      const Uv& raw = mesh.corner_uv[std::size_t(fan[i][0])][std::size_t(fan[i][1])];
      const double change = distance(p, raw);
      if(!(change <= scale_tolerance))
        throw Quad_extraction_error("the layout is not seamless at vertex " + std::to_string(v) + ": its uv " +
                                    format_uv(raw) + " in face " + std::to_string(fan[i][0]) +
                                    " does not match its uv in the neighbouring faces (expected " + format_uv(p) + ")");
      out.max_uv_change = std::max(out.max_uv_change, change);
      out.corner_uv[std::size_t(fan[i][0])][std::size_t(fan[i][1])] = p;
    }
  }
  // A corner that no fan reached belongs to a second fan of its vertex.
  for(std::size_t i = 0; i < 3 * nf; ++i)
    if(!reached[i])
      throw Quad_extraction_error("the mesh is not manifold at vertex " + std::to_string(mesh.corner_vertex[i / 3][i % 3]) +
                                  " (its faces form more than one fan)");

  // Border vertices within round-off of a grid line go onto it.
  if(border_snap > 0)
    for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
    {
      const auto start = fan_start[v];
      if(start[0] < 0 || !mesh.on_border[v]) continue;
      Uv target = out.vertex_uv[v];
      bool moved = false;
      for(int a = 0; a < 2; ++a)
      {
        const double r = std::round(target[std::size_t(a)]);
        if(r != target[std::size_t(a)] && std::abs(r - target[std::size_t(a)]) <= border_snap)
        {
          target[std::size_t(a)] = r;
          moved = true;
        }
      }
      if(!moved) continue;
      // The corners of the fan, each the image of the reference under its face's chart:
      // recovered as the map that takes the old reference to the old corner.
      fan.clear();
      wedge.clear();
      std::array<int, 2> c = start;
      Grid_transform W;
      for(;;)
      {
        fan.push_back(c);
        wedge.push_back(W);
        const int side = (c[1] + 1) % 3;
        const auto next = mesh.across(c[0], side);
        if(next[0] < 0 || next == start) break;
        const std::size_t e = std::size_t(mesh.side_edge[std::size_t(c[0])][std::size_t(side)]);
        if(!out.edge_transition[e].is_identity())
        {
          const Grid_transform& T = out.edge_transition[e];
          W = compose(mesh.is_canonical_side(c[0], side) ? T : T.inverse(), W);
        }
        c = next;
      }
      bool folds = false;
      for(std::size_t i = 0; i < fan.size() && !folds; ++i)
      {
        std::array<Uv, 3> corners = out.corner_uv[std::size_t(fan[i][0])];
        corners[std::size_t(fan[i][1])] = wedge[i].apply(target);
        folds = orientation(corners[0], corners[1], corners[2]) <= 0;
      }
      if(folds) continue;
      for(std::size_t i = 0; i < fan.size(); ++i)
        out.corner_uv[std::size_t(fan[i][0])][std::size_t(fan[i][1])] = wedge[i].apply(target);
      out.vertex_uv[v] = target;
      ++out.snapped_border_vertices;
    }

  // The folds: every triangle must keep its orientation in the layout.
  for(std::size_t f = 0; f < nf; ++f)
  {
    const auto& c = out.corner_uv[f];
    if(orientation(c[0], c[1], c[2]) <= 0)
      throw Quad_extraction_error("face " + std::to_string(f) +
                                  " is folded or degenerate in the layout (uv " + format_uv(c[0]) + ", " +
                                  format_uv(c[1]) + ", " + format_uv(c[2]) +
                                  "); the quad extraction needs a locally injective layout");
  }

  // Angle sums of the cones, for the report.
  std::vector<int> cone_of(mesh.number_of_vertices(), -1);
  for(std::size_t i = 0; i < out.cones.size(); ++i) cone_of[std::size_t(out.cones[i].vertex)] = int(i);
  for(std::size_t f = 0; f < nf && !out.cones.empty(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      const int i = cone_of[std::size_t(mesh.corner_vertex[f][std::size_t(k)])];
      if(i < 0) continue;
      const Uv& p = out.corner_uv[f][std::size_t(k)];
      const Uv& a = out.corner_uv[f][std::size_t((k + 1) % 3)];
      const Uv& b = out.corner_uv[f][std::size_t((k + 2) % 3)];
      const double x0 = a[0] - p[0], y0 = a[1] - p[1], x1 = b[0] - p[0], y1 = b[1] - p[1];
      out.cones[std::size_t(i)].angle_sum += std::atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1);
    }
  return out;
}

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CONSISTENT_LAYOUT_H
