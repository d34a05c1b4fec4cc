// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_PLACE_CONES_AT_UMBILICS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_PLACE_CONES_AT_UMBILICS_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/Inserted_vertex.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Dense>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <set>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of `place_cones_at_umbilics()`.
struct Umbilic_placement_parameters
{
  /// An umbilic whose largest barycentric coordinate in its triangle exceeds `1 -
  /// vertex_snap` is taken to be at that corner: the cone moves to the corner's vertex.
  double vertex_snap = 0.15;
  /// Otherwise, one whose smallest barycentric coordinate is below `edge_snap` is taken to be
  /// on the opposite edge, which is split there; else its triangle is split into three. The
  /// snapping keeps the new triangles from being slivers.
  double edge_snap = 0.15;
  /// The triangle of an umbilic is searched among those this many rings of edges around the
  /// cone's vertex.
  std::size_t search_rings = 3;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `place_cones_at_umbilics()` did.
template <class VertexDescriptor>
struct Umbilic_placement_report
{
  std::vector<Inserted_vertex<VertexDescriptor>> inserted; ///< the new vertices, each carrying a cone
  std::size_t face_splits = 0;    ///< umbilics inside a triangle, which was split into three
  std::size_t edge_splits = 0;    ///< umbilics on an interior edge, which was split
  std::size_t moved_to_corner = 0; ///< cones moved to the vertex at their umbilic
  std::size_t already_at_corner = 0; ///< cones that were at the vertex at their umbilic already
  std::size_t kept = 0;           ///< located cones left where they were (negative, or off the mesh)
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Moves every cone of positive curvature (angle \f$\pi\f$: a lemon or monstar) whose umbilic
/// was located (`Curvature_line_cones::umbilics`) onto it, by inserting a vertex there: a cone at a vertex near the umbilic, but not on it, leaves an
/// error in the layout's angles that decays only like \f$1/r\f$ around it (on a 3000-vertex
/// ellipsoid cap the mean modulus halves). The umbilic, a point of the tangent plane of the
/// cone's vertex, is projected onto the nearest triangle around it, which is split into three
/// at that point; near an edge, the edge is split (with its two triangles), and near a corner
/// the cone moves to the corner's vertex (`Umbilic_placement_parameters`). New vertices lie
/// on the input's triangles, so the surface does not change; they are added after the
/// existing ones. Cones of negative curvature stay where they are (an angle of \f$3\pi\f$
/// spread over the three or four triangles of a new vertex makes them degenerate), and so do
/// cones whose umbilic projects outside the triangles around them.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): with `Cone_placement::umbilic` (the default),
/// right after `detect_curvature_line_cones()`; the inserted vertices get curvatures from
/// `interpolate_principal_curvatures()` and their edges their \f$\alpha\f$.
///
/// \tparam TriangleMesh a model of `MutableFaceGraph` and `FaceListGraph` (triangles)
/// \tparam NamedParameters optional `vertex_point_map` (writable)
///
/// \param tm the mesh, modified
/// \param cones the cones, whose vertices are updated
/// \param umbilics the located umbilics, `Curvature_line_cones::umbilics`
/// \param settings the snapping of umbilics to edges and corners
/// \param np optional `vertex_point_map`
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Umbilic_placement_report<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
place_cones_at_umbilics(TriangleMesh& tm,
                        std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
                        const std::vector<Located_umbilic<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& umbilics,
                        const Umbilic_placement_parameters& settings = {},
                        const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_property_map(vertex_point, tm));
  using Point = typename boost::property_traits<decltype(vpm)>::value_type;
  auto position = [&](vertex_descriptor v) {
    const Point& p = get(vpm, v);
    return Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  };

  Umbilic_placement_report<vertex_descriptor> report;
  std::set<vertex_descriptor> cone_vertices;
  for(const auto& c : cones) cone_vertices.insert(c.vertex);
  for(const auto& located : umbilics)
  {
    auto cone = std::find_if(cones.begin(), cones.end(), [&](const auto& c) { return c.vertex == located.cone_vertex; });
    if(cone == cones.end()) continue;
    if(cone->curvature_over_pi <= 0)
    {
      // An angle of 3 pi or more needs many triangles around it; a new vertex has three or four.
      ++report.kept;
      continue;
    }
    const Eigen::Vector3d q(located.point[0], located.point[1], located.point[2]);

    // The triangles within a few rings of the cone's vertex; the one the umbilic projects
    // into, nearest to it.
    std::set<vertex_descriptor> ring{cone->vertex}, frontier{cone->vertex};
    for(std::size_t r = 0; r < settings.search_rings; ++r)
    {
      std::set<vertex_descriptor> next_frontier;
      for(vertex_descriptor v : frontier)
        for(vertex_descriptor w : vertices_around_target(halfedge(v, tm), tm))
          if(ring.insert(w).second) next_frontier.insert(w);
      frontier.swap(next_frontier);
    }
    std::set<face_descriptor> candidates;
    for(vertex_descriptor v : ring)
      for(face_descriptor f : faces_around_target(halfedge(v, tm), tm))
        if(f != boost::graph_traits<TriangleMesh>::null_face()) candidates.insert(f);
    face_descriptor best = boost::graph_traits<TriangleMesh>::null_face();
    std::array<double, 3> best_weights{};
    double best_distance = std::numeric_limits<double>::infinity();
    for(face_descriptor f : candidates)
    {
      const halfedge_descriptor h = halfedge(f, tm);
      const Eigen::Vector3d a = position(source(h, tm)), b = position(target(h, tm)), c = position(target(next(h, tm), tm));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double twice_area_squared = n.squaredNorm();
      if(!(twice_area_squared > 0)) continue;
      // Barycentric coordinates of the projection of q onto the triangle's plane.
      const double wa = n.dot((b - q).cross(c - q)) / twice_area_squared;
      const double wb = n.dot((c - q).cross(a - q)) / twice_area_squared;
      const double wc = 1 - wa - wb;
      if(std::min({wa, wb, wc}) < -1e-9) continue;
      const double distance = std::abs(n.dot(q - a)) / std::sqrt(twice_area_squared);
      if(distance < best_distance)
      {
        best_distance = distance;
        best = f;
        best_weights = {wa, wb, wc};
      }
    }
    if(best == boost::graph_traits<TriangleMesh>::null_face())
    {
      ++report.kept;
      continue;
    }
    const halfedge_descriptor h = halfedge(best, tm);
    const std::array<vertex_descriptor, 3> corner{source(h, tm), target(h, tm), target(next(h, tm), tm)};
    // The corner opposite edge k is k; corner k's edge opposite is (k+1, k+2).
    const int largest = int(std::max_element(best_weights.begin(), best_weights.end()) - best_weights.begin());
    const int smallest = int(std::min_element(best_weights.begin(), best_weights.end()) - best_weights.begin());
    std::array<double, 3> w = best_weights;
    for(double& x : w) x = std::max(0.0, x);
    auto moved_to = [&](vertex_descriptor v) {
      cone_vertices.erase(cone->vertex);
      cone->vertex = v;
      cone_vertices.insert(v);
    };
    if(w[largest] >= 1 - settings.vertex_snap)
    {
      const vertex_descriptor v = corner[std::size_t(largest)];
      if(v == cone->vertex)
      {
        ++report.already_at_corner;
        continue;
      }
      if(is_border(v, tm) || cone_vertices.count(v))
      {
        ++report.kept;
        continue;
      }
      moved_to(v);
      ++report.moved_to_corner;
      continue;
    }
    halfedge_descriptor to_new;
    if(w[smallest] < settings.edge_snap)
    {
      // On the edge opposite the smallest weight: corner[smallest+1] -> corner[smallest+2].
      w[smallest] = 0;
      const halfedge_descriptor e = smallest == 0 ? next(h, tm) : smallest == 1 ? next(next(h, tm), tm) : h;
      if(is_border_edge(e, tm))
      {
        ++report.kept;
        continue;
      }
      // split_edge(e) inserts a vertex between source and target of e; then both faces,
      // now quadrilaterals, are cut from the new vertex to their opposite corner.
      to_new = Euler::split_edge(e, tm);
      const std::array<halfedge_descriptor, 2> sides{to_new, opposite(e, tm)};
      for(halfedge_descriptor side : sides) Euler::split_face(side, next(next(side, tm), tm), tm);
      ++report.edge_splits;
    }
    else
    {
      to_new = Euler::add_center_vertex(h, tm);
      ++report.face_splits;
    }
    const double total = w[0] + w[1] + w[2];
    for(double& x : w) x /= total;
    const Eigen::Vector3d p = w[0] * position(corner[0]) + w[1] * position(corner[1]) + w[2] * position(corner[2]);
    const vertex_descriptor v = target(to_new, tm);
    put(vpm, v, Point(p.x(), p.y(), p.z()));
    report.inserted.push_back({v, corner, w});
    moved_to(v);
  }
  return report;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_PLACE_CONES_AT_UMBILICS_H
