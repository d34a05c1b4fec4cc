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
#include <CGAL/Quasiisothermic_layout/internal/grid_cells.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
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
  std::size_t folded_triangles_inside_cells = 0; // folded or degenerate triangles that no grid line meets
  double max_uv_change = 0;                  // largest move of a corner by the rounding
};

/// The layout made exactly consistent (`make_consistent_layout()`), one member per step: the
/// extent of the layout and the dyadic quantum of the rounding; the chart transitions across
/// the edges; the fans of corners around the vertices; the reference position of every
/// vertex, with the cones; the border vertices put onto the grid lines they nearly touch; the
/// check for folds; the angle sums of the cones.
class Consistent_layout_builder
{
public:
  /// `tolerance` and `border_snap` as in `make_consistent_layout()`.
  Consistent_layout_builder(const Layout_mesh& mesh, double tolerance, double border_snap)
    : mesh_(mesh), tolerance_(tolerance), border_snap_(border_snap)
  {}

  /// Runs the steps once; throws `Quad_extraction_error` where the layout is not seamless or folds.
  Consistent_layout operator()()
  {
    measure_extent();
    find_transitions();
    find_fan_starts();
    place_vertices();
    if(border_snap_ > 0) snap_border_vertices();
    check_orientation();
    sum_cone_angles();
    return std::move(out_);
  }

private:
  /// The outcome of a walk around a vertex.
  struct Fan_walk
  {
    Grid_transform turn; // the chart after the last corner: the holonomy when the fan is closed
    bool closed = false;
    bool seam = false;   // a transition other than the identity is crossed
  };

  static double distance(const Uv& a, const Uv& b) { return std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1])); }

  /// `p` on the dyadic grid of the quantum, where the transitions are exact.
  Uv snap(const Uv& p) const
  {
    return Uv{{std::round(p[0] / quantum_) * quantum_, std::round(p[1] / quantum_) * quantum_}};
  }

  /// The largest |uv| (at least 1): the tolerance is relative to it, and the quantum is
  /// 2^-49 of it, rounded up to a power of two. More than 2^40 grid lines are refused.
  void measure_extent()
  {
    extent_ = 1;
    for(const auto& face : mesh_.corner_uv)
      for(const Uv& p : face)
      {
        if(!std::isfinite(p[0]) || !std::isfinite(p[1]))
          throw Quad_extraction_error("the layout has a non-finite uv coordinate");
        extent_ = std::max({extent_, std::abs(p[0]), std::abs(p[1])});
      }
    const int exponent = std::ilogb(extent_) + 2; // 2^exponent > 2 * extent
    if(exponent > 40)
      throw Quad_extraction_error("the layout's uv coordinates reach " + std::to_string(extent_) +
                                  " grid units; the grid would have more than 2^40 lines");
    quantum_ = std::ldexp(1.0, exponent - 49);
    scale_tolerance_ = tolerance_ * std::max(1.0, extent_);
  }

  /// The transition of every interior edge (the identity on the border), and the number of seams.
  void find_transitions()
  {
    out_.edge_transition.resize(mesh_.number_of_edges());
    for(std::size_t e = 0; e < mesh_.number_of_edges(); ++e)
    {
      const std::array<int, 4> s = mesh_.edge_faces(e);
      if(s[2] < 0) continue;
      const Grid_transform T = transition(e, s);
      out_.edge_transition[e] = T;
      if(!T.is_identity()) ++out_.seam_edges;
    }
  }

  /// The transition across interior edge e with sides `s` (as `edge_faces()`), from the uv of
  /// its two ends on both sides: the nearest grid symmetry, which must match up to the tolerance.
  Grid_transform transition(std::size_t e, const std::array<int, 4>& s) const
  {
    const auto& cf = mesh_.corner_uv[std::size_t(s[0])];
    const auto& cg = mesh_.corner_uv[std::size_t(s[2])];
    // Side s[1] of f runs from corner s[1]+2 (a) to corner s[1] (b); side s[3] of g the other way.
    const Uv af = cf[std::size_t((s[1] + 2) % 3)], bf = cf[std::size_t(s[1])];
    const Uv bg = cg[std::size_t((s[3] + 2) % 3)], ag = cg[std::size_t(s[3])];
    Grid_transform T;
    if(af == ag && bf == bg) return T;
    const double df[2] = {bf[0] - af[0], bf[1] - af[1]}, dg[2] = {bg[0] - ag[0], bg[1] - ag[1]};
    const double turn = std::atan2(df[0] * dg[1] - df[1] * dg[0], df[0] * dg[0] + df[1] * dg[1]);
    T.quarter_turns = int(std::lround(turn / (0.5 * pi))) & 3;
    const Uv r = Grid_transform::rotate(af, T.quarter_turns);
    T.t = {{std::round(ag[0] - r[0]), std::round(ag[1] - r[1])}};
    const double residual = std::max(distance(T.apply(af), ag), distance(T.apply(bf), bg));
    if(!(residual <= scale_tolerance_))
    {
      const Uv tr{{ag[0] - r[0], ag[1] - r[1]}};
      throw Quad_extraction_error(
        "the layout is not seamless across " + mesh_.edge_name(e) +
        ": its two sides differ by more than a rotation by a multiple of pi/2 and an integer translation "
        "(nearest: " + std::to_string(90 * T.quarter_turns) + " degrees and translation " + format_uv(tr) +
        ", residual " + std::to_string(residual) + " grid units)");
    }
    return T;
  }

  /// The first corner of every vertex's fan: any corner of an interior vertex, and for a
  /// border vertex the corner whose side k is a border edge, so that a walk covers the fan.
  void find_fan_starts()
  {
    fan_start_.assign(mesh_.number_of_vertices(), {{-1, -1}});
    for(std::size_t f = 0; f < mesh_.number_of_faces(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        auto& c = fan_start_[std::size_t(mesh_.corner_vertex[f][std::size_t(k)])];
        if(c[0] < 0 || (mesh_.is_border_edge(mesh_.side_edge[f][std::size_t(k)]) &&
                        !mesh_.is_border_edge(mesh_.side_edge[std::size_t(c[0])][std::size_t(c[1])])))
          c = {{int(f), k}};
      }
  }

  /// The corners around vertex v in rotation order, from corner k of f across side k+1 to the
  /// corner of v in the next face, into `fan_`, with the chart of each relative to the first
  /// into `wedge_`. With `mark` the corners are recorded as reached, and one reached twice
  /// means that the mesh is not manifold at v.
  Fan_walk walk_fan(std::size_t v, bool mark)
  {
    Fan_walk walk;
    const std::array<int, 2> start = fan_start_[v];
    fan_.clear();
    wedge_.clear();
    std::array<int, 2> c = start;
    for(;;)
    {
      if(mark)
      {
        char& reached = reached_[3 * std::size_t(c[0]) + std::size_t(c[1])];
        if(reached) throw Quad_extraction_error("the mesh is not manifold at vertex " + std::to_string(v));
        reached = 1;
      }
      fan_.push_back(c);
      wedge_.push_back(walk.turn);
      const int side = (c[1] + 1) % 3;
      const auto next = mesh_.across(c[0], side);
      if(next[0] < 0) break;
      const std::size_t e = std::size_t(mesh_.side_edge[std::size_t(c[0])][std::size_t(side)]);
      const Grid_transform& T = out_.edge_transition[e];
      if(!T.is_identity())
      {
        walk.seam = true;
        walk.turn = compose(mesh_.is_canonical_side(c[0], side) ? T : T.inverse(), walk.turn);
      }
      if(next == start)
      {
        walk.closed = true;
        break;
      }
      c = next;
    }
    return walk;
  }

  /// Every vertex gets one reference position, and its corners follow from it; every corner
  /// must be reached from the first corner of its vertex's fan.
  void place_vertices()
  {
    const std::size_t nf = mesh_.number_of_faces();
    out_.corner_uv.assign(nf, {});
    out_.vertex_uv.assign(mesh_.number_of_vertices(), Uv{{0, 0}});
    reached_.assign(3 * nf, 0);
    for(std::size_t v = 0; v < mesh_.number_of_vertices(); ++v)
      if(fan_start_[v][0] >= 0) place_vertex(v);
    // A corner that no fan reached belongs to a second fan of its vertex.
    for(std::size_t i = 0; i < 3 * nf; ++i)
      if(!reached_[i])
        throw Quad_extraction_error("the mesh is not manifold at vertex " +
                                    std::to_string(mesh_.corner_vertex[i / 3][i % 3]) +
                                    " (its faces form more than one fan)");
  }

  /// The corner of vertex v in each face is its reference mapped through the transitions
  /// crossed on the way around it. Next to a seam the reference is rounded to the dyadic
  /// grid, so that these maps are exact; elsewhere it is the given uv of its first corner.
  void place_vertex(std::size_t v)
  {
    const Fan_walk walk = walk_fan(v, true);
    const std::array<int, 2> start = fan_start_[v];
    const Uv& given = mesh_.corner_uv[std::size_t(start[0])][std::size_t(start[1])];
    Uv reference = walk.seam ? snap(given) : given;
    if(walk.closed && !walk.turn.is_identity()) reference = place_cone(v, walk.turn, given);
    out_.vertex_uv[v] = reference;
    for(std::size_t i = 0; i < fan_.size(); ++i)
    {
      const Uv p = walk.seam ? wedge_[i].apply(reference) : reference;
      const Uv& raw = mesh_.corner_uv[std::size_t(fan_[i][0])][std::size_t(fan_[i][1])];
      const double change = distance(p, raw);
      if(!(change <= scale_tolerance_))
        throw Quad_extraction_error("the layout is not seamless at vertex " + std::to_string(v) + ": its uv " +
                                    format_uv(raw) + " in face " + std::to_string(fan_[i][0]) +
                                    " does not match its uv in the neighbouring faces (expected " + format_uv(p) + ")");
      out_.max_uv_change = std::max(out_.max_uv_change, change);
      out_.corner_uv[std::size_t(fan_[i][0])][std::size_t(fan_[i][1])] = p;
    }
  }

  /// Vertex v, whose holonomy `W` (the chart of the first corner after one turn) is not the
  /// identity, is a cone: its reference is the fixed point of W, a half-integer point that
  /// must be its given uv up to the tolerance. A holonomy without rotation is refused.
  Uv place_cone(std::size_t v, const Grid_transform& W, const Uv& given)
  {
    if(W.quarter_turns == 0)
      throw Quad_extraction_error("the layout is not seamless around vertex " + std::to_string(v) +
                                  ": going once around it translates the grid by " + format_uv(W.t) +
                                  " without rotating it");
    const Uv reference = fixed_point(W);
    if(!(distance(reference, given) <= scale_tolerance_))
      throw Quad_extraction_error("the layout is not seamless at the cone at vertex " + std::to_string(v) +
                                  ": its uv " + format_uv(given) + " is not the fixed point " +
                                  format_uv(reference) + " of the charts around it (a half-integer point)");
    Cone_vertex cone;
    cone.vertex = int(v);
    cone.holonomy_quarter_turns = W.quarter_turns;
    out_.cones.push_back(cone);
    return reference;
  }

  /// Border vertices within `border_snap` of a grid line go onto it.
  void snap_border_vertices()
  {
    for(std::size_t v = 0; v < mesh_.number_of_vertices(); ++v)
      if(fan_start_[v][0] >= 0 && mesh_.on_border[v]) snap_border_vertex(v);
  }

  /// Moves border vertex v onto the grid lines within `border_snap` of its reference, with its
  /// corners (each the image of the reference under its face's chart), unless a triangle of
  /// its fan would fold.
  void snap_border_vertex(std::size_t v)
  {
    Uv target = out_.vertex_uv[v];
    bool moved = false;
    for(int a = 0; a < 2; ++a)
    {
      const double r = std::round(target[std::size_t(a)]);
      if(r != target[std::size_t(a)] && std::abs(r - target[std::size_t(a)]) <= border_snap_)
      {
        target[std::size_t(a)] = r;
        moved = true;
      }
    }
    if(!moved) return;
    walk_fan(v, false);
    for(std::size_t i = 0; i < fan_.size(); ++i)
    {
      std::array<Uv, 3> corners = out_.corner_uv[std::size_t(fan_[i][0])];
      corners[std::size_t(fan_[i][1])] = wedge_[i].apply(target);
      if(orientation(corners[0], corners[1], corners[2]) <= 0) return;
    }
    for(std::size_t i = 0; i < fan_.size(); ++i)
      out_.corner_uv[std::size_t(fan_[i][0])][std::size_t(fan_[i][1])] = wedge_[i].apply(target);
    out_.vertex_uv[v] = target;
    ++out_.snapped_border_vertices;
  }

  /// Every triangle that a grid line meets must keep its orientation in the layout. One inside
  /// a grid cell may fold: the cells are found from the grid lines and the pieces they cut.
  void check_orientation()
  {
    for(std::size_t f = 0; f < mesh_.number_of_faces(); ++f)
    {
      const auto& c = out_.corner_uv[f];
      if(orientation(c[0], c[1], c[2]) > 0) continue;
      if(inside_one_grid_cell(c))
        ++out_.folded_triangles_inside_cells;
      else
        throw Quad_extraction_error("face " + std::to_string(f) +
                                    " is folded or degenerate in the layout (uv " + format_uv(c[0]) + ", " +
                                    format_uv(c[1]) + ", " + format_uv(c[2]) +
                                    "); the quad extraction needs a locally injective layout");
    }
  }

  /// The angle sums of the cones in the layout, for the report.
  void sum_cone_angles()
  {
    std::vector<int> cone_of(mesh_.number_of_vertices(), -1);
    for(std::size_t i = 0; i < out_.cones.size(); ++i) cone_of[std::size_t(out_.cones[i].vertex)] = int(i);
    for(std::size_t f = 0; f < mesh_.number_of_faces() && !out_.cones.empty(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        const int i = cone_of[std::size_t(mesh_.corner_vertex[f][std::size_t(k)])];
        if(i < 0) continue;
        const Uv& p = out_.corner_uv[f][std::size_t(k)];
        const Uv& a = out_.corner_uv[f][std::size_t((k + 1) % 3)];
        const Uv& b = out_.corner_uv[f][std::size_t((k + 2) % 3)];
        const double x0 = a[0] - p[0], y0 = a[1] - p[1], x1 = b[0] - p[0], y1 = b[1] - p[1];
        out_.cones[std::size_t(i)].angle_sum += std::atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1);
      }
  }

  const Layout_mesh& mesh_;
  const double tolerance_, border_snap_;
  double extent_ = 1, quantum_ = 0, scale_tolerance_ = 0;
  Consistent_layout out_;
  std::vector<std::array<int, 2>> fan_start_; // per vertex, (face, corner)
  std::vector<char> reached_;                 // per corner
  std::vector<std::array<int, 2>> fan_;       // of the last walk
  std::vector<Grid_transform> wedge_;         // of the last walk: first corner's chart -> this corner's
};

/// Computes the transitions, checks that the layout is seamless up to `tolerance` (grid
/// units), and rounds the corners to exactly consistent positions. A border vertex whose
/// coordinate is within `border_snap` of an integer is put on that grid line, unless that
/// would fold a triangle: a border that runs along a grid line up to round-off (a border
/// that is a curvature line) would otherwise zigzag across it and leave slivers.
inline Consistent_layout make_consistent_layout(const Layout_mesh& mesh, double tolerance, double border_snap = 0)
{
  return Consistent_layout_builder(mesh, tolerance, border_snap)();
}

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_CONSISTENT_LAYOUT_H
