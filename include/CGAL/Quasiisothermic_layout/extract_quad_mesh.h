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
/// a cone off the half-integer points), folded or degenerate triangles in the layout, or a
/// grid cell that the surface does not meet in a disk. The message names the element.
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

/// Rewrites the faces at the border as straight-edged panels (`Border_panels::straight`).
/// `merged`: the vertex merge of the extraction, extended by the collapses.
template <class Report>
void straighten_border_panels(const Layout_mesh& mesh, const Consistent_layout& layout, const Grid_overlay& overlay,
                              const Cell_faces& cells, const std::vector<std::array<double, 3>>& point,
                              const std::vector<std::array<double, 3>>& position, const Quad_extraction_options& options,
                              internal::Union_find& merged, std::vector<std::vector<int>>& face_corners,
                              std::vector<char>& face_trimmed, std::vector<int>& output_face_of_cell, Report& report)
{
  if(!(options.border_chord_tolerance >= 0) || !(options.min_border_edge >= 0))
    throw std::invalid_argument("the border chord tolerance and the minimum border edge must be >= 0");
  const std::size_t nv = mesh.number_of_vertices(), n_overlay = overlay.number_of_vertices();
  // The length on the surface of one grid unit along every border edge, at its vertices.
  std::vector<double> scale(n_overlay, 0.0), weight(n_overlay, 0.0);
  for(std::size_t e = 0; e < mesh.number_of_edges(); ++e)
  {
    if(!mesh.is_border_edge(int(e))) continue;
    const std::array<int, 4> s = mesh.edge_faces(e);
    const Uv& A = layout.corner_uv[std::size_t(s[0])][std::size_t((s[1] + 2) % 3)];
    const Uv& B = layout.corner_uv[std::size_t(s[0])][std::size_t(s[1])];
    const double uv_length = std::hypot(B[0] - A[0], B[1] - A[1]);
    const auto& p = point[std::size_t(mesh.edge_vertices[e][0])];
    const auto& q = point[std::size_t(mesh.edge_vertices[e][1])];
    const double length = std::sqrt(CGAL::square(p[0] - q[0]) + CGAL::square(p[1] - q[1]) + CGAL::square(p[2] - q[2]));
    if(!(uv_length > 0) || !(length > 0)) continue;
    const double ratio = length / uv_length;
    auto add = [&](int id) {
      const std::size_t r = std::size_t(merged.find(id));
      scale[r] += ratio;
      weight[r] += 1;
    };
    add(mesh.edge_vertices[e][0]);
    add(mesh.edge_vertices[e][1]);
    for(std::size_t c = overlay.crossing_begin[e]; c < overlay.crossing_begin[e + 1]; ++c) add(int(nv + c));
  }
  for(std::size_t id = 0; id < n_overlay; ++id)
    if(weight[id] > 0) scale[id] /= weight[id];
  // Which end of a collapsed edge stays: an interior grid point, a grid point on the border,
  // an input vertex (when collapses happen, those off the grid lines left are the corners of
  // the footprint), a grid line's crossing with a border edge.
  std::vector<unsigned char> rank(n_overlay, 3);
  for(std::size_t id = 0; id < n_overlay; ++id)
  {
    if(cells.grid_point[id]) rank[id] = cells.on_border[id] ? 1 : 0;
    else if(id < nv) rank[id] = 2;
  }

  Panel_border_statistics stats;
  std::vector<int> collapsed_into(n_overlay, -1);
  {
    Panel_faces panels(face_corners, position, scale, rank);
    panels.straighten(options.border_chord_tolerance, stats);
    if(options.min_border_edge > 0)
    {
      panels.collapse_short_border_edges(options.min_border_edge, stats, collapsed_into);
      panels.straighten(options.border_chord_tolerance, stats);
    }
  }
  for(std::size_t id = 0; id < n_overlay; ++id)
    if(collapsed_into[id] >= 0) merged.attach(int(id), collapsed_into[id]);

  // Drop the removed faces.
  std::vector<int> new_index(face_corners.size(), -1);
  std::size_t kept = 0;
  for(std::size_t f = 0; f < face_corners.size(); ++f)
  {
    if(face_corners[f].empty()) continue;
    new_index[f] = int(kept);
    if(kept != f)
    {
      face_corners[kept] = std::move(face_corners[f]);
      face_trimmed[kept] = face_trimmed[f];
    }
    ++kept;
  }
  face_corners.resize(kept);
  face_trimmed.resize(kept);
  for(int& f : output_face_of_cell)
    if(f >= 0) f = new_index[std::size_t(f)];
  report.dropped_border_vertices = stats.dropped_border_vertices;
  report.collapsed_border_edges = stats.collapsed_edges;
  report.removed_border_faces = stats.removed_caps + stats.collapsed_faces;
  report.max_border_chord_deviation = stats.max_chord_deviation;
}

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
/// \throws Quad_extraction_error when the layout is not seamless, folds, or a grid cell meets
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
  using namespace internal::quad_extraction;
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using out_vertex = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  using out_face = typename boost::graph_traits<PolygonMesh>::face_descriptor;

  const internal::Stopwatch watch;
  auto vpm_out = choose_parameter(get_parameter(np_out, internal_np::vertex_point), get_property_map(vertex_point, quads));
  using Out_point = typename boost::property_traits<decltype(vpm_out)>::value_type;

  Quad_mesh_extraction_report<vertex_descriptor> report;
  std::vector<vertex_descriptor> vertex_handles;
  const Layout_mesh mesh = make_layout_mesh(tm, uv, np_in, vertex_handles);
  const Consistent_layout layout = make_consistent_layout(mesh, options.seam_tolerance, options.border_snap_tolerance);
  const Grid_overlay overlay = build_grid_overlay(mesh, layout);
  const Cell_faces cells = extract_cell_faces(mesh, layout, overlay);
  report.seam_edges = layout.seam_edges;
  report.snapped_border_vertices = layout.snapped_border_vertices;
  report.slit_segments = cells.slit_segments;
  report.max_uv_rounding = layout.max_uv_change;

  // Positions of the vertices of the quad mesh.
  const std::size_t nv = mesh.number_of_vertices(), n_overlay = overlay.number_of_vertices();
  std::vector<std::array<double, 3>> point(nv);
  std::vector<double> u(nv, 0.0);
  for(std::size_t v = 0; v < nv; ++v)
  {
    point[v] = {{mesh.points[v].x(), mesh.points[v].y(), mesh.points[v].z()}};
    if(options.lifting == Lifting::projective) u[v] = CGAL::to_double(get(log_scale, vertex_handles[v]));
    if(!std::isfinite(u[v]))
      throw Quad_extraction_error("the log scale factor of vertex " + std::to_string(v) + " is not finite");
  }
  std::vector<std::array<double, 3>> position(n_overlay);
  for(std::size_t id = 0; id < n_overlay; ++id)
  {
    if(!cells.kept[id]) continue;
    switch(overlay.kind(int(id)))
    {
    case Grid_overlay::Kind::mesh_vertex: position[id] = point[id]; break;
    case Grid_overlay::Kind::edge_crossing:
    {
      const Edge_crossing& c = overlay.crossing(int(id));
      const std::array<int, 4> s = mesh.edge_faces(std::size_t(overlay.edge_of_crossing(int(id))));
      const int a = mesh.corner_vertex[std::size_t(s[0])][std::size_t((s[1] + 2) % 3)];
      const int b = mesh.corner_vertex[std::size_t(s[0])][std::size_t(s[1])];
      const std::array<double, 2> w =
        projective_surface_barycentric<2>({{1 - c.lambda, c.lambda}}, {{u[std::size_t(a)], u[std::size_t(b)]}});
      for(int i = 0; i < 3; ++i) position[id][std::size_t(i)] = w[0] * point[std::size_t(a)][std::size_t(i)] + w[1] * point[std::size_t(b)][std::size_t(i)];
      break;
    }
    case Grid_overlay::Kind::face_point:
    {
      const std::size_t q = overlay.face_point_index(int(id));
      const std::size_t f = std::size_t(overlay.face_point_face[q]);
      const auto& g = overlay.face_point_grid[q];
      const std::array<double, 3> beta = layout_barycentric(layout.corner_uv[f], Uv{{double(g[0]), double(g[1])}});
      const auto& cv = mesh.corner_vertex[f];
      const std::array<double, 3> b = projective_surface_barycentric<3>(
        beta, {{u[std::size_t(cv[0])], u[std::size_t(cv[1])], u[std::size_t(cv[2])]}});
      for(int i = 0; i < 3; ++i)
        position[id][std::size_t(i)] = b[0] * point[std::size_t(cv[0])][std::size_t(i)] +
                                       b[1] * point[std::size_t(cv[1])][std::size_t(i)] +
                                       b[2] * point[std::size_t(cv[2])][std::size_t(i)];
      break;
    }
    }
  }

  // Merge the vertices that only round-off separates.
  auto length = [&](int a, int b) {
    const auto &p = position[std::size_t(a)], &q = position[std::size_t(b)];
    return std::sqrt(CGAL::square(p[0] - q[0]) + CGAL::square(p[1] - q[1]) + CGAL::square(p[2] - q[2]));
  };
  const std::size_t n_cell_faces = cells.number_of_faces();
  double total_length = 0;
  for(std::size_t f = 0; f < n_cell_faces; ++f)
    for(int i = cells.face_begin[f]; i < cells.face_begin[f + 1]; ++i)
    {
      const int j = i + 1 == cells.face_begin[f + 1] ? cells.face_begin[f] : i + 1;
      total_length += length(cells.corners[std::size_t(i)], cells.corners[std::size_t(j)]);
    }
  const double threshold =
    options.merge_tolerance * total_length / double(std::max<std::size_t>(1, cells.corners.size()));
  // The representative of a merged group: a grid point before an input vertex before a crossing.
  auto rank = [&](int id) { return cells.grid_point[std::size_t(id)] ? 0 : (std::size_t(id) < nv ? 1 : 2); };
  internal::Union_find merged(n_overlay);
  for(std::size_t f = 0; f < n_cell_faces; ++f)
    for(int i = cells.face_begin[f]; i < cells.face_begin[f + 1]; ++i)
    {
      const int j = i + 1 == cells.face_begin[f + 1] ? cells.face_begin[f] : i + 1;
      const int a = cells.corners[std::size_t(i)], b = cells.corners[std::size_t(j)];
      if(length(a, b) > threshold) continue;
      int ra = merged.find(a), rb = merged.find(b);
      if(ra == rb) continue;
      if(std::make_pair(rank(rb), rb) < std::make_pair(rank(ra), ra)) std::swap(ra, rb);
      merged.attach(rb, ra);
      ++report.merged_vertices;
    }

  // The faces, after the merge.
  auto input_face_of = [&](std::size_t f) {
    const auto it = std::find(cells.face_of_piece.begin(), cells.face_of_piece.end(), int(f));
    return it == cells.face_of_piece.end() ? -1 : overlay.piece_face[std::size_t(it - cells.face_of_piece.begin())];
  };
  std::vector<std::vector<int>> face_corners;
  std::vector<int> output_face_of_cell(n_cell_faces, -1);
  std::vector<char> face_trimmed;
  std::vector<int> corners;
  for(std::size_t f = 0; f < n_cell_faces; ++f)
  {
    corners.clear();
    for(int i = cells.face_begin[f]; i < cells.face_begin[f + 1]; ++i)
    {
      const int r = merged.find(cells.corners[std::size_t(i)]);
      if(corners.empty() || corners.back() != r) corners.push_back(r);
    }
    while(corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
    if(corners.size() < 3)
    {
      if(cells.face_begin[f + 1] - cells.face_begin[f] >= 3)
      {
        ++report.collapsed_faces; // a sliver between vertices that the merge joined
        continue;
      }
      throw Quad_extraction_error(
        "a grid cell becomes a face with " + std::to_string(corners.size()) + " sides (near input face " +
        std::to_string(input_face_of(f)) +
        "): a +pi cone at a cell centre; the seamless layout must put +pi cones at grid edge midpoints or grid points");
    }
    std::vector<int> sorted = corners;
    std::sort(sorted.begin(), sorted.end());
    if(std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw Quad_extraction_error("the face of a grid cell near input face " +
                                  std::to_string(input_face_of(f)) +
                                  " passes twice through one vertex: the cell meets the surface in a pinched region");
    output_face_of_cell[f] = int(face_corners.size());
    face_corners.push_back(corners);
    face_trimmed.push_back(cells.trimmed[f]);
  }

  if(options.border == Border_panels::straight)
    straighten_border_panels(mesh, layout, overlay, cells, point, position, options, merged,
                             face_corners, face_trimmed, output_face_of_cell, report);

  // Border vertices of the output: ends of edges with one face.
  std::unordered_map<std::uint64_t, int> edge_faces;
  for(const auto& fc : face_corners)
    for(std::size_t i = 0; i < fc.size(); ++i)
    {
      const std::uint64_t a = std::uint64_t(fc[i]), b = std::uint64_t(fc[(i + 1) % fc.size()]);
      ++edge_faces[std::min(a, b) << 32 | std::max(a, b)];
    }
  std::vector<char> final_on_border(n_overlay, 0);
  for(const auto& kv : edge_faces)
    if(kv.second == 1)
    {
      final_on_border[std::size_t(kv.first >> 32)] = 1;
      final_on_border[std::size_t(kv.first & 0xffffffffu)] = 1;
    }
  // The output mesh.
  std::vector<out_vertex> out_vertex_of(n_overlay, boost::graph_traits<PolygonMesh>::null_vertex());
  std::vector<int> incident_faces(n_overlay, 0);
  for(const auto& fc : face_corners)
    for(int id : fc) ++incident_faces[std::size_t(id)];
  for(std::size_t id = 0; id < n_overlay; ++id)
  {
    if(incident_faces[id] == 0) continue;
    out_vertex_of[id] = add_vertex(quads);
    put(vpm_out, out_vertex_of[id], Out_point(position[id][0], position[id][1], position[id][2]));
    ++report.vertices;
    if(final_on_border[id])
    {
      bool on_grid_line = cells.grid_point[id];
      if(id < nv) on_grid_line = on_grid_line || is_integer(layout.vertex_uv[id][0]) || is_integer(layout.vertex_uv[id][1]);
      else if(overlay.kind(int(id)) == Grid_overlay::Kind::edge_crossing) on_grid_line = true;
      if(on_grid_line) ++report.boundary_crossings;
      else ++report.boundary_input_vertices;
    }
    else if(cells.grid_point[id]) ++report.grid_vertices;
  }
  std::unordered_set<std::uint64_t> edge_set;
  std::vector<out_vertex> face_vertices;
  for(std::size_t f = 0; f < face_corners.size(); ++f)
  {
    const auto& fc = face_corners[f];
    face_vertices.clear();
    for(std::size_t i = 0; i < fc.size(); ++i)
    {
      face_vertices.push_back(out_vertex_of[std::size_t(fc[i])]);
      const std::uint64_t a = std::uint64_t(fc[i]), b = std::uint64_t(fc[(i + 1) % fc.size()]);
      edge_set.insert(std::min(a, b) << 32 | std::max(a, b));
    }
    const out_face added = CGAL::Euler::add_face(face_vertices, quads);
    if(added == boost::graph_traits<PolygonMesh>::null_face())
      throw Quad_extraction_error("internal error: face " + std::to_string(f) +
                                  " of the quad mesh cannot be added without making it non-manifold");
    ++report.faces;
    ++report.faces_by_sides[fc.size()];
    if(face_trimmed[f]) ++report.trimmed_faces;
    else
    {
      ++report.interior_faces;
      // A whole cell may still touch the border at a vertex on one of its sides.
      if(fc.size() != 4 && std::none_of(fc.begin(), fc.end(), [&](int id) { return final_on_border[std::size_t(id)] != 0; }))
        ++report.interior_non_quads;
    }
  }
  report.edges = edge_set.size();

  // Where the cones went.
  for(const Cone_vertex& c : layout.cones)
  {
    Quad_mesh_cone<vertex_descriptor> cone;
    cone.vertex = vertex_handles[std::size_t(c.vertex)];
    cone.curvature_over_pi = 0.5 * std::round((2 * internal::pi - c.angle_sum) / (0.5 * internal::pi));
    const int r = merged.find(c.vertex);
    if(incident_faces[std::size_t(r)] > 0)
    {
      cone.is_quad_mesh_vertex = true;
      cone.valence_or_sides = std::size_t(incident_faces[std::size_t(r)]);
      cone.at_border = final_on_border[std::size_t(r)] != 0;
    }
    else if(overlay.vertex_piece[std::size_t(c.vertex)] >= 0)
    {
      const int cf = cells.face_of_piece[std::size_t(overlay.vertex_piece[std::size_t(c.vertex)])];
      const int of = cf >= 0 ? output_face_of_cell[std::size_t(cf)] : -1;
      if(of >= 0)
      {
        cone.valence_or_sides = face_corners[std::size_t(of)].size();
        cone.at_border = face_trimmed[std::size_t(of)] != 0;
      }
    }
    report.cones.push_back(cone);
  }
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
