// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_BOUNDARY_ANGLES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_BOUNDARY_ANGLES_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Thrown when a set of cones cannot satisfy the Gauss-Bonnet relation with the boundary
/// angles, or a cone is not a valid interior vertex.
struct Gauss_bonnet_error : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The boundary angles of one boundary loop, walked with the surface on its left.
struct Boundary_loop_angles
{
  std::size_t vertices = 0; ///< its vertices
  /// \f$\sum_j (\pi - \theta_j)\f$ over the loop: its turning in the layout, a multiple of
  /// \f$\pi\f$ (every edge keeps its line angle, so the loop closes up modulo \f$\pi\f$)
  double boundary_curvature = 0;
  int boundary_curvature_over_pi = 0; ///< the same, an integer multiple of pi
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The boundary conditions of a curvature-aligned layout (paper Sec. 4.2) and their
/// Gauss-Bonnet bookkeeping (Sec. 4.3).
struct Boundary_angles_summary
{
  /// Every boundary loop, in the order of their first border halfedge.
  std::vector<Boundary_loop_angles> loops;
  std::size_t boundary_vertices = 0; ///< the number of boundary vertices
  double min_angle = 0;  ///< the smallest interior angle \f$\theta_j\f$
  double max_angle = 0;  ///< the largest \f$\theta_j\f$
  double mean_angle = 0; ///< the mean \f$\theta_j\f$
  /// max over boundary vertices of |theta_j - surface angle sum at j|; at most pi/2
  double max_deviation_from_surface = 0;
  /// \f$\sum_j (\pi - \theta_j)\f$: the total geodesic curvature of the boundary in the layout
  double boundary_curvature = 0;
  /// the same, an integer multiple of pi: the sum over the loops
  int boundary_curvature_over_pi = 0;
  int euler_characteristic = 0;       ///< V - E + F; \f$2 - b\f$ for genus 0 with \f$b\f$ loops
  /// \f$2\chi - \f$ `boundary_curvature_over_pi`: the total cone curvature, in units of pi,
  /// that Gauss-Bonnet requires in the interior
  int required_cone_curvature_over_pi = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The interior angle that the layout must have at a boundary vertex, given the line
/// angles of its incoming and outgoing boundary edges (the boundary walked with the
/// surface on the left) and the surface angle sum there.
///
/// An edge with line angle \f$\alpha\f$ has the direction \f$\pi/2 - \alpha\f$ (mod
/// \f$\pi\f$) in the plane (\f$\tan\alpha = \Delta u/\Delta v\f$). The exterior turn from the
/// incoming to the outgoing edge is therefore \f$\alpha_{in} - \alpha_{out}\f$ and the interior
/// angle \f$\theta = \pi + \alpha_{out} - \alpha_{in}\f$, both modulo \f$\pi\f$. Of these
/// representatives, the positive one closest to `surface_angle_sum` is returned.
inline double boundary_interior_angle(double alpha_in, double alpha_out, double surface_angle_sum)
{
  const double pi = internal::pi;
  const double d = alpha_out - alpha_in;
  const double r = d - pi * std::floor(d / pi); // in [0, pi)
  double theta = r + pi * std::round((surface_angle_sum - r) / pi);
  if(theta <= 0) theta += pi * std::ceil((1e-300 - theta) / pi);
  return theta;
}

namespace internal {

/// The angle at target(h) in face(h), from the vertex points.
template <class TriangleMesh, class VertexPointMap>
double corner_angle(typename boost::graph_traits<TriangleMesh>::halfedge_descriptor h, const TriangleMesh& tm,
                    VertexPointMap vpm)
{
  const auto& o = get(vpm, target(h, tm));
  const auto& a = get(vpm, source(h, tm));
  const auto& b = get(vpm, target(next(h, tm), tm));
  const double ax = CGAL::to_double(a.x()) - CGAL::to_double(o.x()), ay = CGAL::to_double(a.y()) - CGAL::to_double(o.y()),
               az = CGAL::to_double(a.z()) - CGAL::to_double(o.z());
  const double bx = CGAL::to_double(b.x()) - CGAL::to_double(o.x()), by = CGAL::to_double(b.y()) - CGAL::to_double(o.y()),
               bz = CGAL::to_double(b.z()) - CGAL::to_double(o.z());
  const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz);
}

template <class TriangleMesh, class VertexPointMap>
double surface_angle_sum(typename boost::graph_traits<TriangleMesh>::vertex_descriptor v, const TriangleMesh& tm,
                         VertexPointMap vpm)
{
  double sum = 0;
  for(auto h : CGAL::halfedges_around_target(halfedge(v, tm), tm))
    if(!is_border(h, tm)) sum += corner_angle(h, tm, vpm);
  return sum;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Computes the interior angle \f$\theta_j\f$ of every boundary vertex that makes every
/// boundary edge meet the \f$v\f$ axis of the layout at its line angle \f$\alpha\f$ (paper
/// Sec. 4.2): `boundary_interior_angle()` of the two boundary edges at the vertex, with the
/// representative closest to the surface angle sum. A layout with these boundary angles and
/// one boundary edge placed at its \f$\alpha\f$ has every boundary edge at its \f$\alpha\f$.
/// Every boundary loop is walked with the surface on its left and reported on its own
/// (`Boundary_angles_summary::loops`); Gauss-Bonnet takes their total with
/// \f$\chi = 2 - b\f$ on a surface of genus 0 with \f$b\f$ loops. A closed surface has no
/// boundary vertex, and its cones must make up \f$2\pi\chi\f$.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): its `required_cone_curvature_over_pi` is the
/// total the automatic cones must have (`detect_curvature_line_cones()`), and
/// `Quasiisothermic_parameterization` computes the angles again for its conformal map.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`, oriented
/// \tparam EdgeAngleMap a readable property map from edges to `double`: \f$\alpha\f$ (eq. 1)
/// \tparam VertexAngleMap a writable property map from vertices to `double`; only boundary
///         vertices are written
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \returns the statistics of the angles and the cone curvature that Gauss-Bonnet requires.
template <class TriangleMesh, class EdgeAngleMap, class VertexAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
Boundary_angles_summary compute_boundary_angles(const TriangleMesh& tm, EdgeAngleMap alpha, VertexAngleMap theta,
                                                const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const double pi = internal::pi;

  Boundary_angles_summary s;
  s.min_angle = std::numeric_limits<double>::infinity();
  s.max_angle = -s.min_angle;
  double sum = 0;
  const auto him = CGAL::get_initialized_halfedge_index_map(tm);
  std::vector<char> walked(num_halfedges(tm), 0);
  for(auto first : halfedges(tm))
  {
    if(!is_border(first, tm) || walked[get(him, first)]) continue;
    Boundary_loop_angles loop;
    for(auto h : CGAL::halfedges_around_face(first, tm))
    {
      walked[get(him, h)] = 1;
      // The border halfedge h runs against the surface-on-the-left walk; the boundary edge
      // that arrives at v = source(h) in that walk is edge(h), the one leaving it is edge(prev(h)).
      const auto v = source(h, tm);
      const double a_in = get(alpha, edge(h, tm)), a_out = get(alpha, edge(prev(h, tm), tm));
      const double surface = internal::surface_angle_sum(v, tm, vpm);
      const double t = boundary_interior_angle(a_in, a_out, surface);
      put(theta, v, t);
      ++loop.vertices;
      s.min_angle = std::min(s.min_angle, t);
      s.max_angle = std::max(s.max_angle, t);
      sum += t;
      s.max_deviation_from_surface = std::max(s.max_deviation_from_surface, std::abs(t - surface));
      loop.boundary_curvature += pi - t;
    }
    loop.boundary_curvature_over_pi = int(std::lround(loop.boundary_curvature / pi));
    s.boundary_vertices += loop.vertices;
    s.boundary_curvature += loop.boundary_curvature;
    s.boundary_curvature_over_pi += loop.boundary_curvature_over_pi;
    s.loops.push_back(loop);
  }
  if(s.boundary_vertices == 0) s.min_angle = s.max_angle = 0;
  s.mean_angle = s.boundary_vertices ? sum / double(s.boundary_vertices) : 0;
  s.euler_characteristic = int((long long)num_vertices(tm) - (long long)num_edges(tm) + (long long)num_faces(tm));
  s.required_cone_curvature_over_pi = 2 * s.euler_characteristic - s.boundary_curvature_over_pi;
  return s;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Sets the line angles \f$\alpha\f$ of the boundary edges of a disk whose principal
/// directions are nowhere defined (a spherical cap: every direction is principal), so that
/// the layout needs no cone: the boundary alignment is then free, and the boundary angles
/// take the surface's angle sums less the total Gaussian curvature of the interior, spread
/// over the boundary vertices in proportion to their share of its length. The layout is
/// then the conformal map that carries all the curvature to the boundary evenly (a
/// hemisphere becomes a round disk), its grid turned to agree best, on doubled angles
/// weighted by edge length, with the angles `alpha` had.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): when the directions are defined on less
/// than 1% of the area (`compute_curvature_line_confidence()`); the cones are then none.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`, oriented
/// \tparam EdgeAngleMap a read-write property map from edges to `double`; only boundary
///         edges are written
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \returns false, with `alpha` unchanged, when the mesh is not a disk (one boundary loop) or
///          the curvature is too large for the boundary to take it (a change of more than
///          \f$\pi/2\f$ of an angle)
template <class TriangleMesh, class EdgeAngleMap, class NamedParameters = parameters::Default_named_parameters>
bool set_free_boundary_line_angles(const TriangleMesh& tm, EdgeAngleMap alpha,
                                   const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const double pi = internal::pi;

  // The loop, walked with the surface on the left: along the border halfedges backwards;
  // the vertex between loop[k] (in) and loop[k + 1] (out) is source(loop[k]).
  std::vector<halfedge_descriptor> loop;
  std::size_t border_halfedges = 0;
  for(halfedge_descriptor h : halfedges(tm))
    if(is_border(h, tm))
    {
      ++border_halfedges;
      if(loop.empty())
        for(halfedge_descriptor g = h;;)
        {
          loop.push_back(g);
          g = prev(g, tm);
          if(g == h) break;
        }
    }
  const long long chi = (long long)num_vertices(tm) - (long long)num_edges(tm) + (long long)num_faces(tm);
  if(loop.empty() || loop.size() != border_halfedges || chi != 1) return false;

  const std::size_t n = loop.size();
  auto length = [&](halfedge_descriptor h) {
    const auto& a = get(vpm, source(h, tm));
    const auto& b = get(vpm, target(h, tm));
    return std::hypot(CGAL::to_double(a.x()) - CGAL::to_double(b.x()), CGAL::to_double(a.y()) - CGAL::to_double(b.y()),
                      CGAL::to_double(a.z()) - CGAL::to_double(b.z()));
  };
  std::vector<double> edge_length(n), surface(n);
  double total_length = 0, boundary_turn = 0;
  for(std::size_t k = 0; k < n; ++k)
  {
    edge_length[k] = length(loop[k]);
    total_length += edge_length[k];
    surface[k] = internal::surface_angle_sum(source(loop[k], tm), tm, vpm);
    boundary_turn += pi - surface[k];
  }
  if(!(total_length > 0)) return false;
  const double interior_curvature = 2 * pi - boundary_turn;

  std::vector<double> free_alpha(n, 0.0);
  for(std::size_t k = 0; k < n; ++k)
  {
    const double share = 0.5 * (edge_length[k] + edge_length[(k + 1) % n]) / total_length;
    const double theta = surface[k] - share * interior_curvature;
    if(!(std::abs(theta - surface[k]) < pi / 2) || !(theta > 0)) return false;
    if(k + 1 < n) free_alpha[k + 1] = free_alpha[k] + theta - pi;
  }
  std::complex<double> agreement = 0;
  for(std::size_t k = 0; k < n; ++k)
    agreement += edge_length[k] * std::polar(1.0, 2 * (get(alpha, edge(loop[k], tm)) - free_alpha[k]));
  const double turn = 0.5 * std::arg(agreement);
  for(std::size_t k = 0; k < n; ++k) put(alpha, edge(loop[k], tm), internal::wrap_to_half_pi(free_alpha[k] + turn));
  return true;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The discrete Gauss-Bonnet relation of the layout metric (paper eq. 5),
/// \f$\sum_{interior}(2\pi - \Theta_i) + \sum_{boundary}(\pi - \theta_j) = 2\pi\chi\f$,
/// with the cones as the only interior curvature.
struct Gauss_bonnet_balance
{
  int cone_curvature_over_pi = 0;     ///< the total curvature of the cones, over pi
  int required_cone_curvature_over_pi = 0; ///< the total the boundary requires, over pi
  /// left side minus right side, radians; round-off when the cones fit
  double residual = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Checks the cones against the boundary angles.
///
/// \throws Gauss_bonnet_error when the total curvature of the cones differs from the one
///         the boundary requires; the message gives both and the difference.
template <class VertexDescriptor>
Gauss_bonnet_balance check_gauss_bonnet(const Boundary_angles_summary& boundary,
                                        const std::vector<Cone<VertexDescriptor>>& cones)
{
  const double pi = internal::pi;
  Gauss_bonnet_balance b;
  b.cone_curvature_over_pi = total_curvature_over_pi(cones);
  b.required_cone_curvature_over_pi = boundary.required_cone_curvature_over_pi;
  b.residual = b.cone_curvature_over_pi * pi + boundary.boundary_curvature - 2 * pi * boundary.euler_characteristic;
  if(b.cone_curvature_over_pi != b.required_cone_curvature_over_pi)
  {
    std::ostringstream s;
    s << "Gauss-Bonnet fails: ";
    if(boundary.loops.empty())
      s << "on a closed surface of Euler characteristic " << boundary.euler_characteristic;
    else
    {
      s << "the boundary angles turn by " << boundary.boundary_curvature_over_pi << " pi";
      if(boundary.loops.size() > 1)
      {
        s << " (";
        for(std::size_t k = 0; k < boundary.loops.size(); ++k)
          s << (k ? ", " : "") << boundary.loops[k].boundary_curvature_over_pi;
        s << " pi on its " << boundary.loops.size() << " loops; Euler characteristic " << boundary.euler_characteristic << ")";
      }
    }
    s << ", so the cones must add up to a curvature of " << b.required_cone_curvature_over_pi << " pi, but the "
      << cones.size() << " cone" << (cones.size() == 1 ? "" : "s") << " given add up to " << b.cone_curvature_over_pi
      << " pi (residual " << b.residual / pi << " pi)";
    throw Gauss_bonnet_error(s.str());
  }
  return b;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_BOUNDARY_ANGLES_H
