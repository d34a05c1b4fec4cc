// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_EXTRACT_QUAD_MESH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_EXTRACT_QUAD_MESH_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Thrown by `extract_quad_mesh()` when the layout is not one it can remesh: not seamless
/// (an edge whose two charts differ by more than a grid symmetry, a non-integer translation,
/// a cone off the half-integer points), a folded or degenerate triangle of the layout that a grid
/// line meets, or a grid cell that the surface does not meet in a disk. The message names the element.
class Quad_extraction_error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

// The steps of the extraction, which throw the error above.
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/cell_faces.h>
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/consistent_layout.h>
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/grid_overlay.h>
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/lifting.h>
#include <CGAL/Quasiisothermic_layout/internal/quad_extraction/panel_border.h>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// How the vertices of the quad mesh are placed on the input triangles.
enum class Lifting
{
  /// The interpolation of Springborn, Schr&ouml;der and Pinkall (2008, Sec. 5): the
  /// homogeneous corners \f$e^{-u_i}(x_i, y_i, 1)\f$ are interpolated linearly, with
  /// \f$u\f$ the log scale factors of the layout (layout lengths
  /// \f$e^{(u_i+u_j)/2} l_{ij}\f$). It is the projective map that takes the circumcircle of
  /// every surface triangle to that of its layout triangle.
  projective,
  /// Barycentric coordinates in the layout are taken as barycentric coordinates on the surface.
  affine
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// How the faces of the quad mesh at the input border are closed.
enum class Border_panels
{
  /// Straight-edged panels, as they are built: between two points where grid lines meet the
  /// border, the input border vertices within `Quad_extraction_options::border_chord_tolerance`
  /// of the chord are dropped (a corner of the footprint farther away stays), a face that is
  /// left with its chord only is removed, and edges at the border shorter than
  /// `Quad_extraction_options::min_border_edge` are collapsed, so that no sliver panel remains.
  straight,
  /// Every grid cell cut by the border is the exact intersection of the cell with the surface:
  /// the border of the quad mesh is the input's, through all its vertices.
  exact
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Options of `extract_quad_mesh()`.
struct Quad_extraction_options
{
  /// Used when log scale factors are given; without them the lifting is affine.
  Lifting lifting = Lifting::projective;
  /// The faces at the border: straight-edged panels or exact trimmed cells.
  Border_panels border = Border_panels::straight;
  /// With straight panels: how far (in local grid spacings, the length on the surface of one
  /// grid unit there) a dropped input border vertex may be from the panel edge that replaces
  /// the border. The area a panel gains or loses is at most this times its border length.
  double border_chord_tolerance = 0.1;
  /// With straight panels: edges with an end on the border shorter than this (in local grid
  /// spacings) are collapsed into their end on the grid, where the mesh stays a manifold
  /// disk. It removes the corner triangles and strips that a border passing close to a grid
  /// point or along a grid line cuts off; the border moves by at most this much there.
  double min_border_edge = 0.25;
  /// Two vertices of the quad mesh joined by an edge shorter than this, relative to the
  /// mean edge length of the quad mesh, are merged, and a face that shrinks to nothing is
  /// dropped. It only catches coincidences left by round-off (a border edge that misses a
  /// grid point by 1e-15, where the two grid lines cross it); the exact predicates settle
  /// every exact coincidence.
  double merge_tolerance = 1e-9;
  /// A border vertex closer than this (grid units) to a grid line is moved onto it: a border
  /// that follows a curvature line runs along a grid line up to round-off, and would cross
  /// it back and forth, cutting sliver faces off the cells next to it.
  double border_snap_tolerance = 1e-9;
  /// How far, in grid units relative to max(1, largest |uv|), the layout may be from
  /// exactly seamless: corners of one vertex that should coincide, translations that should
  /// be integers, cones that should sit on half-integer points.
  double seam_tolerance = 1e-6;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where a cone of the layout ended up in the quad mesh.
template <class VertexDescriptor>
struct Quad_mesh_cone
{
  VertexDescriptor vertex; ///< the cone's vertex in the input mesh
  /// The curvature \f$2\pi\f$ minus the angle sum in the layout, rounded to a multiple of
  /// \f$\pi/2\f$, in units of \f$\pi\f$ (1 for an angle of \f$\pi\f$, -1 for \f$3\pi\f$).
  double curvature_over_pi = 0;
  /// True when the cone is a vertex of the quad mesh (the cone sits on a grid point).
  bool is_quad_mesh_vertex = false;
  /// The valence of that vertex, or else the number of sides of the face containing the cone.
  std::size_t valence_or_sides = 0;
  /// True when that vertex or face is on the border (a trimmed face has more sides).
  bool at_border = false;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `extract_quad_mesh()` made.
template <class VertexDescriptor>
struct Quad_mesh_extraction_report
{
  std::size_t vertices = 0; ///< vertices added to the output mesh
  std::size_t edges = 0;    ///< edges added to the output mesh
  std::size_t faces = 0;    ///< faces added to the output mesh
  std::map<std::size_t, std::size_t> faces_by_sides; ///< number of sides -> number of faces
  std::size_t trimmed_faces = 0;           ///< faces with a side on the input border
  std::size_t interior_faces = 0;          ///< the others: whole grid cells
  std::size_t interior_non_quads = 0;      ///< faces away from the border with other than 4 sides (at cones)
  std::size_t grid_vertices = 0;           ///< vertices at interior grid points
  std::size_t boundary_crossings = 0;      ///< vertices where a grid line meets the input border
  std::size_t boundary_input_vertices = 0; ///< input border vertices kept between the crossings
  std::size_t seam_edges = 0;              ///< input edges whose two sides lie in different charts
  std::size_t slit_segments = 0;           ///< grid segments with the same face on both sides (at +pi cones)
  std::size_t snapped_border_vertices = 0; ///< border vertices moved by `border_snap_tolerance`
  std::size_t folded_triangles_inside_cells = 0; ///< folded or degenerate layout triangles that no grid line meets
  std::size_t merged_vertices = 0;         ///< vertices merged by `merge_tolerance`
  std::size_t collapsed_faces = 0;         ///< faces of zero size that the merge removed
  std::size_t dropped_border_vertices = 0; ///< input border vertices dropped for straight panel edges
  std::size_t collapsed_border_edges = 0;  ///< short edges at the border collapsed (straight panels)
  std::size_t removed_border_faces = 0;    ///< border caps and slivers removed (straight panels)
  double max_border_chord_deviation = 0;   ///< largest distance of a dropped border vertex to its panel edge, in local grid spacings
  double max_uv_rounding = 0;              ///< largest move of a layout corner to make it exactly seamless
  std::vector<Quad_mesh_cone<VertexDescriptor>> cones; ///< where every cone of the layout ended up
  double seconds = 0; ///< wall-clock time

  /// The fraction of the faces that are quadrilaterals.
  double quad_fraction() const
  {
    auto it = faces_by_sides.find(4);
    return faces == 0 || it == faces_by_sides.end() ? 0.0 : double(it->second) / double(faces);
  }
};

namespace internal {
namespace quad_extraction {

/// The index of `tm` with the uv of every corner; `vertex_handles` maps its vertices back.
template <class TriangleMesh, class HalfedgeUvMap, class NamedParameters>
Layout_mesh make_layout_mesh(const TriangleMesh& tm, HalfedgeUvMap uv, const NamedParameters& np,
                             std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>& vertex_handles)
{
  Layout_mesh m;
  try
  {
    static_cast<Indexed_triangle_mesh&>(m) = make_indexed_triangle_mesh(tm, np);
  }
  catch(const std::invalid_argument& e)
  {
    throw Quad_extraction_error(std::string("the input cannot be laid out: ") + e.what());
  }
  const Indexed_triangle_mesh_descriptors<TriangleMesh> descriptors(tm, m, np);
  vertex_handles = descriptors.vertex_handles;
  m.corner_uv.resize(m.number_of_faces());
  for(std::size_t side = 0; side < descriptors.side_halfedges.size(); ++side)
  {
    const auto p = get(uv, descriptors.side_halfedges[side]);
    m.corner_uv[side / 3][side % 3] = {{CGAL::to_double(p.x()), CGAL::to_double(p.y())}};
  }
  return m;
}

/// The extraction of `extract_quad_mesh()`, one member per step: the index of the input with
/// its layout made consistent, cut by the grid, and the faces of the grid cells on it; the
/// positions of their vertices on the surface; the merge of the vertices that only round-off
/// separates; the faces after the merge; with `Border_panels::straight`, the border panels
/// straightened; the output mesh, its vertices and then its faces; where the cones went.
template <class TriangleMesh, class HalfedgeUvMap, class VertexLogScaleMap, class PolygonMesh,
          class NamedParametersIn, class NamedParametersOut>
class Quad_mesh_extraction
{
public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using Report = Quad_mesh_extraction_report<vertex_descriptor>;

  /// The arguments of `extract_quad_mesh()`, for one run.
  Quad_mesh_extraction(const TriangleMesh& tm, HalfedgeUvMap uv, VertexLogScaleMap log_scale, PolygonMesh& quads,
                       const Quad_extraction_options& options, const NamedParametersIn& np_in,
                       const NamedParametersOut& np_out)
    : tm_(tm), uv_(uv), log_scale_(log_scale), quads_(quads), options_(options), np_in_(np_in), np_out_(np_out)
  {}

  /// Appends the quad mesh to `quads`; the time in the report is left to the caller.
  Report operator()()
  {
    lay_out();
    read_input_vertices();
    place_overlay_vertices();
    merge_close_vertices();
    collect_faces();
    if(options_.border == Border_panels::straight) straighten_border_panels();
    find_output_border();
    add_vertices();
    add_faces();
    locate_cones();
    return std::move(report_);
  }

private:
  using Point = std::array<double, 3>;
  using out_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<PolygonMesh>::face_descriptor;

  /// The index of the input with its uv, the layout made exactly consistent, its grid overlay,
  /// and the faces of the grid cells as cycles of overlay vertices.
  void lay_out()
  {
    mesh_ = make_layout_mesh(tm_, uv_, np_in_, vertex_handles_);
    layout_ = make_consistent_layout(mesh_, options_.seam_tolerance, options_.border_snap_tolerance);
    overlay_ = build_grid_overlay(mesh_, layout_);
    cells_ = extract_cell_faces(mesh_, layout_, overlay_);
    report_.seam_edges = layout_.seam_edges;
    report_.snapped_border_vertices = layout_.snapped_border_vertices;
    report_.folded_triangles_inside_cells = layout_.folded_triangles_inside_cells;
    report_.slit_segments = cells_.slit_segments;
    report_.max_uv_rounding = layout_.max_uv_change;
  }

  /// The points of the input vertices, and their log scale factors for the projective
  /// lifting (zero for the affine one).
  void read_input_vertices()
  {
    const std::size_t nv = mesh_.number_of_vertices();
    point_.resize(nv);
    u_.assign(nv, 0.0);
    for(std::size_t v = 0; v < nv; ++v)
    {
      point_[v] = {{mesh_.points[v].x(), mesh_.points[v].y(), mesh_.points[v].z()}};
      if(options_.lifting == Lifting::projective) u_[v] = CGAL::to_double(get(log_scale_, vertex_handles_[v]));
      if(!std::isfinite(u_[v]))
        throw Quad_extraction_error("the log scale factor of vertex " + std::to_string(v) + " is not finite");
    }
  }

  /// The position on the surface of every overlay vertex that the quad mesh keeps.
  void place_overlay_vertices()
  {
    const std::size_t n_overlay = overlay_.number_of_vertices();
    position_.resize(n_overlay);
    for(std::size_t id = 0; id < n_overlay; ++id)
    {
      if(!cells_.kept[id]) continue;
      switch(overlay_.kind(int(id)))
      {
      case Grid_overlay::Kind::mesh_vertex: position_[id] = point_[id]; break;
      case Grid_overlay::Kind::edge_crossing: position_[id] = crossing_position(int(id)); break;
      case Grid_overlay::Kind::face_point: position_[id] = face_point_position(int(id)); break;
      }
    }
  }

  /// A grid line's crossing with an input edge, lifted onto the edge.
  Point crossing_position(int id) const
  {
    const Edge_crossing& c = overlay_.crossing(id);
    const std::array<int, 4> s = mesh_.edge_faces(std::size_t(overlay_.edge_of_crossing(id)));
    const std::size_t a = std::size_t(mesh_.corner_vertex[std::size_t(s[0])][std::size_t((s[1] + 2) % 3)]);
    const std::size_t b = std::size_t(mesh_.corner_vertex[std::size_t(s[0])][std::size_t(s[1])]);
    const std::array<double, 2> w = projective_surface_barycentric<2>({{1 - c.lambda, c.lambda}}, {{u_[a], u_[b]}});
    Point p;
    for(std::size_t i = 0; i < 3; ++i) p[i] = w[0] * point_[a][i] + w[1] * point_[b][i];
    return p;
  }

  /// A grid point inside an input triangle, lifted from its barycentric coordinates in the layout.
  Point face_point_position(int id) const
  {
    const std::size_t q = overlay_.face_point_index(id);
    const std::size_t f = std::size_t(overlay_.face_point_face[q]);
    const auto& g = overlay_.face_point_grid[q];
    const std::array<double, 3> beta = layout_barycentric(layout_.corner_uv[f], Uv{{double(g[0]), double(g[1])}});
    const auto& cv = mesh_.corner_vertex[f];
    const std::array<double, 3> b = projective_surface_barycentric<3>(
      beta, {{u_[std::size_t(cv[0])], u_[std::size_t(cv[1])], u_[std::size_t(cv[2])]}});
    Point p;
    for(std::size_t i = 0; i < 3; ++i)
      p[i] = b[0] * point_[std::size_t(cv[0])][i] + b[1] * point_[std::size_t(cv[1])][i] +
             b[2] * point_[std::size_t(cv[2])][i];
    return p;
  }

  /// The corner after corner i of cell face f.
  int next_corner(std::size_t f, int i) const
  {
    return i + 1 == cells_.face_begin[f + 1] ? cells_.face_begin[f] : i + 1;
  }

  static double distance(const Point& p, const Point& q)
  {
    return std::sqrt(CGAL::square(p[0] - q[0]) + CGAL::square(p[1] - q[1]) + CGAL::square(p[2] - q[2]));
  }
  double length(int a, int b) const { return distance(position_[std::size_t(a)], position_[std::size_t(b)]); }

  /// Merges the ends of the cell edges shorter than `merge_tolerance` times the mean cell
  /// edge: vertices that only round-off separates. The representative of a group is a grid
  /// point before an input vertex before a crossing.
  void merge_close_vertices()
  {
    const std::size_t n_cell_faces = cells_.number_of_faces(), nv = mesh_.number_of_vertices();
    double total_length = 0;
    for(std::size_t f = 0; f < n_cell_faces; ++f)
      for(int i = cells_.face_begin[f]; i < cells_.face_begin[f + 1]; ++i)
        total_length += length(cells_.corners[std::size_t(i)], cells_.corners[std::size_t(next_corner(f, i))]);
    const double threshold =
      options_.merge_tolerance * total_length / double(std::max<std::size_t>(1, cells_.corners.size()));
    auto rank = [&](int id) { return cells_.grid_point[std::size_t(id)] ? 0 : (std::size_t(id) < nv ? 1 : 2); };
    merged_.reset(overlay_.number_of_vertices());
    for(std::size_t f = 0; f < n_cell_faces; ++f)
      for(int i = cells_.face_begin[f]; i < cells_.face_begin[f + 1]; ++i)
      {
        const int a = cells_.corners[std::size_t(i)], b = cells_.corners[std::size_t(next_corner(f, i))];
        if(length(a, b) > threshold) continue;
        int ra = merged_.find(a), rb = merged_.find(b);
        if(ra == rb) continue;
        if(std::make_pair(rank(rb), rb) < std::make_pair(rank(ra), ra)) std::swap(ra, rb);
        merged_.attach(rb, ra);
        ++report_.merged_vertices;
      }
  }

  /// An input face under cell face f, for the messages (-1 when none is found).
  int input_face_of(std::size_t f) const
  {
    const auto it = std::find(cells_.face_of_piece.begin(), cells_.face_of_piece.end(), int(f));
    return it == cells_.face_of_piece.end() ? -1 : overlay_.piece_face[std::size_t(it - cells_.face_of_piece.begin())];
  }

  /// The faces of the cells with their corners after the merge. A face that the merge
  /// shrinks below three corners is dropped; a cell face with fewer to begin with (a +pi cone
  /// at a cell centre), or through one vertex twice (a pinched cell), is refused.
  void collect_faces()
  {
    const std::size_t n_cell_faces = cells_.number_of_faces();
    output_face_of_cell_.assign(n_cell_faces, -1);
    std::vector<int> corners;
    for(std::size_t f = 0; f < n_cell_faces; ++f)
    {
      corners.clear();
      for(int i = cells_.face_begin[f]; i < cells_.face_begin[f + 1]; ++i)
      {
        const int r = merged_.find(cells_.corners[std::size_t(i)]);
        if(corners.empty() || corners.back() != r) corners.push_back(r);
      }
      while(corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
      if(corners.size() < 3)
      {
        if(cells_.face_begin[f + 1] - cells_.face_begin[f] >= 3)
        {
          ++report_.collapsed_faces; // a sliver between vertices that the merge joined
          continue;
        }
        throw Quad_extraction_error(
          "a grid cell becomes a face with " + std::to_string(corners.size()) + " sides (near input face " +
          std::to_string(input_face_of(f)) +
          "): a +pi cone at a cell centre; the seamless layout must put +pi cones at grid edge midpoints or grid "
          "points");
      }
      std::vector<int> sorted = corners;
      std::sort(sorted.begin(), sorted.end());
      if(std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
        throw Quad_extraction_error("the face of a grid cell near input face " + std::to_string(input_face_of(f)) +
                                    " passes twice through one vertex: the cell meets the surface in a pinched region");
      output_face_of_cell_[f] = int(face_corners_.size());
      face_corners_.push_back(corners);
      face_trimmed_.push_back(cells_.trimmed[f]);
    }
  }

  /// Rewrites the faces at the border as straight-edged panels (`Border_panels::straight`);
  /// the collapses of short border edges extend the merge.
  void straighten_border_panels()
  {
    if(!(options_.border_chord_tolerance >= 0) || !(options_.min_border_edge >= 0))
      throw std::invalid_argument("the border chord tolerance and the minimum border edge must be >= 0");
    const std::size_t n_overlay = overlay_.number_of_vertices();
    std::vector<double> scale = border_grid_scale();
    const std::vector<unsigned char> rank = collapse_rank();
    Panel_border_statistics stats;
    std::vector<int> collapsed_into(n_overlay, -1);
    {
      Panel_faces panels(face_corners_, position_, scale, rank);
      panels.straighten(options_.border_chord_tolerance, stats);
      if(options_.min_border_edge > 0)
      {
        panels.collapse_short_border_edges(options_.min_border_edge, stats, collapsed_into);
        panels.straighten(options_.border_chord_tolerance, stats);
      }
    }
    for(std::size_t id = 0; id < n_overlay; ++id)
      if(collapsed_into[id] >= 0) merged_.attach(int(id), collapsed_into[id]);
    drop_removed_faces();
    report_.dropped_border_vertices = stats.dropped_border_vertices;
    report_.collapsed_border_edges = stats.collapsed_edges;
    report_.removed_border_faces = stats.removed_caps + stats.collapsed_faces;
    report_.max_border_chord_deviation = stats.max_chord_deviation;
  }

  /// The length on the surface of one grid unit along the border edges, at their vertices
  /// (the representatives of the merge): the mean over the border edges through each.
  std::vector<double> border_grid_scale()
  {
    const std::size_t nv = mesh_.number_of_vertices(), n_overlay = overlay_.number_of_vertices();
    std::vector<double> scale(n_overlay, 0.0), weight(n_overlay, 0.0);
    for(std::size_t e = 0; e < mesh_.number_of_edges(); ++e)
    {
      if(!mesh_.is_border_edge(int(e))) continue;
      const std::array<int, 4> s = mesh_.edge_faces(e);
      const Uv& A = layout_.corner_uv[std::size_t(s[0])][std::size_t((s[1] + 2) % 3)];
      const Uv& B = layout_.corner_uv[std::size_t(s[0])][std::size_t(s[1])];
      const double uv_length = std::hypot(B[0] - A[0], B[1] - A[1]);
      const double length =
        distance(point_[std::size_t(mesh_.edge_vertices[e][0])], point_[std::size_t(mesh_.edge_vertices[e][1])]);
      if(!(uv_length > 0) || !(length > 0)) continue;
      const double ratio = length / uv_length;
      auto add = [&](int id) {
        const std::size_t r = std::size_t(merged_.find(id));
        scale[r] += ratio;
        weight[r] += 1;
      };
      add(mesh_.edge_vertices[e][0]);
      add(mesh_.edge_vertices[e][1]);
      for(std::size_t c = overlay_.crossing_begin[e]; c < overlay_.crossing_begin[e + 1]; ++c) add(int(nv + c));
    }
    for(std::size_t id = 0; id < n_overlay; ++id)
      if(weight[id] > 0) scale[id] /= weight[id];
    return scale;
  }

  /// Which end of a collapsed edge stays (the lower rank): an interior grid point, a grid
  /// point on the border, an input vertex (when collapses happen, those off the grid lines
  /// left are the corners of the footprint), a grid line's crossing with a border edge.
  std::vector<unsigned char> collapse_rank() const
  {
    const std::size_t nv = mesh_.number_of_vertices(), n_overlay = overlay_.number_of_vertices();
    std::vector<unsigned char> rank(n_overlay, 3);
    for(std::size_t id = 0; id < n_overlay; ++id)
    {
      if(cells_.grid_point[id]) rank[id] = cells_.on_border[id] ? 1 : 0;
      else if(id < nv) rank[id] = 2;
    }
    return rank;
  }

  /// Drops the faces that the panels removed (left empty), and renumbers the cells' faces.
  void drop_removed_faces()
  {
    std::vector<int> new_index(face_corners_.size(), -1);
    std::size_t kept = 0;
    for(std::size_t f = 0; f < face_corners_.size(); ++f)
    {
      if(face_corners_[f].empty()) continue;
      new_index[f] = int(kept);
      if(kept != f)
      {
        face_corners_[kept] = std::move(face_corners_[f]);
        face_trimmed_[kept] = face_trimmed_[f];
      }
      ++kept;
    }
    face_corners_.resize(kept);
    face_trimmed_.resize(kept);
    for(int& f : output_face_of_cell_)
      if(f >= 0) f = new_index[std::size_t(f)];
  }

  /// The border vertices of the output: the ends of the edges with one face.
  void find_output_border()
  {
    std::unordered_map<std::uint64_t, int> edge_faces;
    for(const auto& fc : face_corners_)
      for(std::size_t i = 0; i < fc.size(); ++i)
      {
        const std::uint64_t a = std::uint64_t(fc[i]), b = std::uint64_t(fc[(i + 1) % fc.size()]);
        ++edge_faces[std::min(a, b) << 32 | std::max(a, b)];
      }
    final_on_border_.assign(overlay_.number_of_vertices(), 0);
    for(const auto& kv : edge_faces)
      if(kv.second == 1)
      {
        final_on_border_[std::size_t(kv.first >> 32)] = 1;
        final_on_border_[std::size_t(kv.first & 0xffffffffu)] = 1;
      }
  }

  /// A vertex of the output for every overlay vertex of a face, counted by where it lies.
  void add_vertices()
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    auto vpm_out =
      choose_parameter(get_parameter(np_out_, internal_np::vertex_point), get_property_map(vertex_point, quads_));
    using Out_point = typename boost::property_traits<decltype(vpm_out)>::value_type;
    const std::size_t nv = mesh_.number_of_vertices(), n_overlay = overlay_.number_of_vertices();
    out_vertex_of_.assign(n_overlay, boost::graph_traits<PolygonMesh>::null_vertex());
    incident_faces_.assign(n_overlay, 0);
    for(const auto& fc : face_corners_)
      for(int id : fc) ++incident_faces_[std::size_t(id)];
    for(std::size_t id = 0; id < n_overlay; ++id)
    {
      if(incident_faces_[id] == 0) continue;
      out_vertex_of_[id] = add_vertex(quads_);
      put(vpm_out, out_vertex_of_[id], Out_point(position_[id][0], position_[id][1], position_[id][2]));
      ++report_.vertices;
      if(final_on_border_[id])
      {
        bool on_grid_line = cells_.grid_point[id];
        if(id < nv)
          on_grid_line = on_grid_line || is_integer(layout_.vertex_uv[id][0]) || is_integer(layout_.vertex_uv[id][1]);
        else if(overlay_.kind(int(id)) == Grid_overlay::Kind::edge_crossing) on_grid_line = true;
        if(on_grid_line) ++report_.boundary_crossings;
        else ++report_.boundary_input_vertices;
      }
      else if(cells_.grid_point[id]) ++report_.grid_vertices;
    }
  }

  /// The faces of the output, counted by their sides and by where they lie, and its edges.
  void add_faces()
  {
    std::unordered_set<std::uint64_t> edge_set;
    std::vector<out_vertex> face_vertices;
    for(std::size_t f = 0; f < face_corners_.size(); ++f)
    {
      const auto& fc = face_corners_[f];
      face_vertices.clear();
      for(std::size_t i = 0; i < fc.size(); ++i)
      {
        face_vertices.push_back(out_vertex_of_[std::size_t(fc[i])]);
        const std::uint64_t a = std::uint64_t(fc[i]), b = std::uint64_t(fc[(i + 1) % fc.size()]);
        edge_set.insert(std::min(a, b) << 32 | std::max(a, b));
      }
      const out_face added = CGAL::Euler::add_face(face_vertices, quads_);
      if(added == boost::graph_traits<PolygonMesh>::null_face())
        throw Quad_extraction_error("internal error: face " + std::to_string(f) +
                                    " of the quad mesh cannot be added without making it non-manifold");
      ++report_.faces;
      ++report_.faces_by_sides[fc.size()];
      if(face_trimmed_[f]) ++report_.trimmed_faces;
      else
      {
        ++report_.interior_faces;
        // A whole cell may still touch the border at a vertex on one of its sides.
        if(fc.size() != 4 &&
           std::none_of(fc.begin(), fc.end(), [&](int id) { return final_on_border_[std::size_t(id)] != 0; }))
          ++report_.interior_non_quads;
      }
    }
    report_.edges = edge_set.size();
  }

  /// Where every cone of the layout went: a vertex of the output with its valence, or the
  /// face that contains it with its number of sides.
  void locate_cones()
  {
    for(const Cone_vertex& c : layout_.cones)
    {
      Quad_mesh_cone<vertex_descriptor> cone;
      cone.vertex = vertex_handles_[std::size_t(c.vertex)];
      cone.curvature_over_pi = 0.5 * std::round((2 * pi - c.angle_sum) / (0.5 * pi));
      const int r = merged_.find(c.vertex);
      if(incident_faces_[std::size_t(r)] > 0)
      {
        cone.is_quad_mesh_vertex = true;
        cone.valence_or_sides = std::size_t(incident_faces_[std::size_t(r)]);
        cone.at_border = final_on_border_[std::size_t(r)] != 0;
      }
      else if(overlay_.vertex_piece[std::size_t(c.vertex)] >= 0)
      {
        const int cf = cells_.face_of_piece[std::size_t(overlay_.vertex_piece[std::size_t(c.vertex)])];
        const int of = cf >= 0 ? output_face_of_cell_[std::size_t(cf)] : -1;
        if(of >= 0)
        {
          cone.valence_or_sides = face_corners_[std::size_t(of)].size();
          cone.at_border = face_trimmed_[std::size_t(of)] != 0;
        }
      }
      report_.cones.push_back(cone);
    }
  }

  const TriangleMesh& tm_;
  HalfedgeUvMap uv_;
  VertexLogScaleMap log_scale_;
  PolygonMesh& quads_;
  const Quad_extraction_options& options_;
  const NamedParametersIn& np_in_;
  const NamedParametersOut& np_out_;
  Report report_;

  std::vector<vertex_descriptor> vertex_handles_; // per vertex of the index
  Layout_mesh mesh_;
  Consistent_layout layout_;
  Grid_overlay overlay_;
  Cell_faces cells_;
  std::vector<Point> point_;    // per input vertex
  std::vector<double> u_;       // per input vertex: the log scale factor of the lifting
  std::vector<Point> position_; // per overlay vertex
  Union_find merged_;           // of the overlay vertices
  std::vector<std::vector<int>> face_corners_; // per output face: representatives of the merge
  std::vector<char> face_trimmed_;             // per output face
  std::vector<int> output_face_of_cell_;       // per cell face: the output face, or -1
  std::vector<char> final_on_border_;          // per overlay vertex: on the border of the output
  std::vector<out_vertex> out_vertex_of_;      // per overlay vertex
  std::vector<int> incident_faces_;            // per overlay vertex: the output faces through it
};

} // namespace quad_extraction
} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Extracts the quad mesh of a seamless integer-grid layout: the mesh whose edges are the
/// integer grid lines \f$u \in \mathbb{Z}\f$, \f$v \in \mathbb{Z}\f$ of the layout, drawn on
/// the input surface.
///
/// It has a vertex at every integer grid point inside the surface and where a grid line
/// crosses the input border, an edge for every grid segment, and a face for every grid cell.
/// A cell cut by the border becomes a trimmed polygon closed by the border. By default
/// (`Border_panels::straight`) it is a straight-edged panel: the border between two grid
/// line crossings is the chord wherever the input border stays within
/// `Quad_extraction_options::border_chord_tolerance` of it, and short edges at the border are
/// collapsed into the grid, so that no sliver panel remains; with `Border_panels::exact` the
/// input border vertices are all kept and the border of the quad mesh is the input's. Cuts of the layout
/// are sewn: a grid line that leaves one side of a seam continues on the other, with no
/// duplicate vertices and no T-junctions. Around a cone the faces come out as the cone's
/// position on the grid dictates: a \f$+\pi\f$ cone at a grid edge midpoint lies in a
/// triangle, a \f$-\pi\f$ cone in a hexagon at a cell centre, or at a valence-6 vertex at a
/// grid point. Every vertex lies on an input triangle.
///
/// Where grid lines meet triangle corners and edges is decided by exact predicates on the
/// layout's coordinates, so grid lines through vertices, along edges or touching the border
/// are handled like any other. Before that, the corners are made exactly consistent across
/// seams (a move of the order of \f$10^{-15}\f$ of the layout's extent).
///
/// The output is appended to `quads`; its faces are oriented like the input's, and the
/// report counts what was added.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): the remesh stage, on the corrected layout with
/// the refitted log scale; the pipeline then checks that the cones the extraction found are
/// the layout's.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`, triangulated
/// \tparam HalfedgeUvMap a readable property map from halfedges to a 2D point type with
///         `x()` and `y()`: for every non-border halfedge `h`, the uv of `target(h)` in `face(h)`
/// \tparam VertexLogScaleMap a readable property map from vertices to `double`: the log scale
///         factors \f$u\f$ of the layout (lengths \f$e^{(u_i+u_j)/2} l_{ij}\f$), up to a constant
/// \tparam PolygonMesh a model of `MutableFaceGraph` with a vertex point map
/// \tparam NamedParametersIn optional `vertex_point_map`, `vertex_index_map`, `face_index_map`
///         and `edge_index_map` of `tm`
/// \tparam NamedParametersOut optional `vertex_point_map` of `quads`
///
/// \throws Quad_extraction_error when the layout is not seamless, folds where a grid line runs, or a grid cell meets
///         the surface in a region that is not a disk; `std::invalid_argument` for a negative
///         tolerance in `options`; nothing is added to `quads` then.
template <class TriangleMesh, class HalfedgeUvMap, class VertexLogScaleMap, class PolygonMesh,
          class NamedParametersIn = parameters::Default_named_parameters,
          class NamedParametersOut = parameters::Default_named_parameters,
          std::enable_if_t<!std::is_same<std::decay_t<PolygonMesh>, Quad_extraction_options>::value, int> = 0>
Quad_mesh_extraction_report<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
extract_quad_mesh(const TriangleMesh& tm, HalfedgeUvMap uv, VertexLogScaleMap log_scale, PolygonMesh& quads,
                  const Quad_extraction_options& options = Quad_extraction_options(),
                  const NamedParametersIn& np_in = parameters::default_values(),
                  const NamedParametersOut& np_out = parameters::default_values())
{
  const internal::Stopwatch watch;
  internal::quad_extraction::Quad_mesh_extraction<TriangleMesh, HalfedgeUvMap, VertexLogScaleMap, PolygonMesh,
                                                  NamedParametersIn, NamedParametersOut>
    extraction(tm, uv, log_scale, quads, options, np_in, np_out);
  Quad_mesh_extraction_report<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> report = extraction();
  report.seconds = watch.seconds();
  return report;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// `extract_quad_mesh()` without log scale factors: the vertices are placed on the input
/// triangles with affine barycentric coordinates.
template <class TriangleMesh, class HalfedgeUvMap, class PolygonMesh,
          class NamedParametersIn = parameters::Default_named_parameters,
          class NamedParametersOut = parameters::Default_named_parameters>
Quad_mesh_extraction_report<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
extract_quad_mesh(const TriangleMesh& tm, HalfedgeUvMap uv, PolygonMesh& quads,
                  Quad_extraction_options options = Quad_extraction_options(),
                  const NamedParametersIn& np_in = parameters::default_values(),
                  const NamedParametersOut& np_out = parameters::default_values())
{
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  options.lifting = Lifting::affine;
  return extract_quad_mesh(tm, uv, CGAL::Constant_property_map<vertex_descriptor, double>(0.0), quads, options,
                           np_in, np_out);
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_EXTRACT_QUAD_MESH_H
