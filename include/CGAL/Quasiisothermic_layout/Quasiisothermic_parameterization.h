// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/cut_graph.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/internal/corner_table.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// How large the grid cells of the layout are. The layout is scaled so that the grid has
/// spacing 1 (its lines are the integer lines); the spacing on the surface is given by one
/// of the two fields, else by the default rule of `grid_spacing()`.
struct Parameterization_options
{
  /// Grid spacing in mean input edge lengths (> 0), or 0.
  double spacing_in_mean_edge_lengths = 0;
  /// About this many grid cells (> 0), or 0. Excludes `spacing_in_mean_edge_lengths`.
  std::size_t cells = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The grid spacing \f$h\f$ on the surface (a 3D length) for `options`:
/// - `cells` = N: \f$h = \sqrt{A/N}\f$ with \f$A\f$ the surface area, i.e. about N cells;
/// - `spacing_in_mean_edge_lengths` = H: \f$h = H\,\bar l\f$ (\f$\bar l\f$ the mean edge length);
/// - default: \f$h = \max(1.5\,\bar l, \sqrt{A/1000})\f$: about a thousand cells, but no cell
///   narrower than one and a half triangles, which the remesher could not resolve.
inline double grid_spacing(double surface_area, double mean_edge_length, const Parameterization_options& options)
{
  if(options.cells > 0 && options.spacing_in_mean_edge_lengths > 0)
    throw std::invalid_argument("give either a grid spacing or a cell count, not both");
  if(options.cells > 0) return std::sqrt(surface_area / double(options.cells));
  if(options.spacing_in_mean_edge_lengths > 0) return options.spacing_in_mean_edge_lengths * mean_edge_length;
  return std::max(1.5 * mean_edge_length, std::sqrt(surface_area / 1000.0));
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The weight of a vertex in the projective (circumcircle preserving) interpolation of SSP
/// 2008, Sec. 5: a point with barycentric coordinates \f$b_i\f$ in a surface triangle maps to
/// \f$\sum_i b_i w_i \tilde p_i / \sum_i b_i w_i\f$, where \f$\tilde p_i\f$ are the corner
/// coordinates and \f$w_i = e^{-u_i}\f$ with \f$u\f$ the log scale of the layout
/// (\f$\tilde l_{ij} = e^{(u_i+u_j)/2} l_{ij}\f$). Equivalently, the homogeneous texture
/// coordinate of corner \f$i\f$ is \f$w_i(\tilde x_i, \tilde y_i, 1)\f$, linearly interpolated.
/// This map takes the circumcircle of every triangle to the circumcircle of its image, so it
/// is continuous across edges; the affine one (all \f$w_i = 1\f$) is not in that sense.
inline double projective_weight(double log_scale) { return std::exp(-log_scale); }

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `Quasiisothermic_parameterization::parameterize()` did.
struct Parameterization_report
{
  Boundary_angles_summary boundary;
  Gauss_bonnet_balance gauss_bonnet;
  Conformal_solve_report conformal;
  std::size_t cones = 0;
  std::size_t seam_edges = 0;
  double surface_area = 0;        ///< 3D area of the mesh
  double mean_edge_length = 0;    ///< of the input
  double grid_spacing = 0;        ///< the spacing on the surface, a 3D length
  double parameter_area = 0;      ///< area of the layout after scaling: about the number of cells
  double layout_scale = 0;        ///< the scale applied to the laid-out flat metric
  std::size_t flipped_triangles = 0;  ///< faces with non-positive signed area in the layout
  double max_boundary_alignment_error = 0; ///< max over boundary edges of |alpha - alpha~| mod pi
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A quasiisothermic parameterization of a triangulated disk (Sechelmann, R&ouml;rig, Bobenko
/// 2012, Sec. 4): a discrete conformal map to the plane with cones, whose parameter lines meet
/// every boundary edge at exactly the angle of the principal curvature line.
///
/// The steps, each with its own function in the package:
/// 1. the boundary angles \f$\theta_j\f$ from \f$\alpha\f$ on the boundary edges
///    (`compute_boundary_angles()`), checked with the cones against Gauss-Bonnet
///    (`check_gauss_bonnet()`);
/// 2. the conformal solve with angle sums \f$2\pi\f$ at ordinary interior vertices,
///    \f$2\pi - k\pi\f$ at cones, \f$\theta_j\f$ on the boundary (the `ConformalSolver`);
/// 3. the cut graph: shortest paths from the cones to the boundary (`compute_cut_graph()`);
/// 4. a breadth-first layout of the cut disk with the new lengths, started with one boundary
///    edge at its angle \f$\alpha\f$ from the \f$v\f$ axis: by construction every boundary
///    edge then meets the \f$v\f$ axis at its \f$\alpha\f$;
/// 5. a uniform scaling such that the grid of spacing `grid_spacing()` on the surface has
///    spacing 1 in the layout.
///
/// Across a cut from a \f$\pm\pi\f$ cone the two sides differ by a rotation by \f$\pi\f$ and a
/// translation; the translation is not yet rounded to the grid (the seamless correction is a
/// separate step).
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`: a triangulated disk,
///         oriented (the orientation gives the normal of the \f$\alpha\f$ convention)
/// \tparam ConformalSolver a model of `ConformalSolver`.
///         <b>%Default:</b> `Discrete_conformal_map_solver<TriangleMesh>`
template <class TriangleMesh, class ConformalSolver = Discrete_conformal_map_solver<TriangleMesh>>
class Quasiisothermic_parameterization
{
public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using Cone_type = Cone<vertex_descriptor>;

  explicit Quasiisothermic_parameterization(Parameterization_options options = Parameterization_options(),
                                            ConformalSolver solver = ConformalSolver())
    : options_(options), solver_(std::move(solver))
  {}

  ConformalSolver& conformal_solver() { return solver_; }
  const Parameterization_options& options() const { return options_; }

  /// Computes the parameterization.
  ///
  /// \tparam EdgeAngleMap a readable property map from edges to `double`: the line angle
  ///         \f$\alpha\f$ of every edge (`compute_curvature_line_angles()`)
  /// \tparam HalfedgeUVMap a writable property map from halfedges to a 2D point type
  ///         constructible from two doubles: receives, for every non-border halfedge `h`,
  ///         the corner of `target(h)` in `face(h)`, in grid units (grid lines at integers)
  /// \tparam VertexLogScaleMap a writable property map from vertices to `double`: receives
  ///         \f$u\f$ with \f$|uv(i) - uv(j)| = e^{(u_i+u_j)/2}\,l_{ij}\f$ in the scaled layout
  ///         (for `projective_weight()`)
  /// \tparam EdgeSeamMap a read-write property map from edges to `bool`: receives the cut graph
  /// \tparam NamedParameters optional `vertex_point_map`
  ///
  /// \param cones interior vertices with their curvature in units of \f$\pi\f$ (at most 1, not 0)
  ///
  /// \throws std::invalid_argument when the mesh is not a triangulated disk or a cone is
  ///         invalid (boundary vertex, repeated vertex, curvature 0 or above pi);
  ///         `Gauss_bonnet_error` when the cones do not make up the curvature the boundary
  ///         requires; whatever the `ConformalSolver` throws when it fails
  ///         (`Conformal_map_error`). Nothing is written to the output maps then.
  template <class EdgeAngleMap, class HalfedgeUVMap, class VertexLogScaleMap, class EdgeSeamMap,
            class NamedParameters = parameters::Default_named_parameters>
  Parameterization_report parameterize(const TriangleMesh& tm, EdgeAngleMap alpha, const std::vector<Cone_type>& cones,
                                       HalfedgeUVMap uv, VertexLogScaleMap log_scale, EdgeSeamMap seam,
                                       const NamedParameters& np = parameters::default_values())
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    using Point_2 = typename boost::property_traits<HalfedgeUVMap>::value_type;
    const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
    const double pi = internal::pi;

    internal::check_triangulated_disk(tm);
    const internal::Corner_table<TriangleMesh> mesh(tm);
    const std::size_t n = mesh.number_of_vertices(), ne = mesh.number_of_edges(), nf = mesh.number_of_faces();
    const auto vim = CGAL::get_initialized_vertex_index_map(tm);
    const auto eim = CGAL::get_initialized_edge_index_map(tm);

    Parameterization_report report;
    report.cones = cones.size();

    // Cones: interior, distinct, curvature in {..., -2, -1, 1}.
    std::vector<double> target(n, 2 * pi);
    {
      std::set<std::size_t> seen;
      for(const Cone_type& c : cones)
      {
        const std::size_t i = get(vim, c.vertex);
        if(i >= n) throw std::invalid_argument("a cone refers to a vertex that is not in the mesh");
        const std::string where = "cone at vertex " + std::to_string(i);
        if(mesh.on_boundary[i]) throw std::invalid_argument(where + " is on the boundary; cones must be interior vertices");
        if(!seen.insert(i).second) throw std::invalid_argument(where + " is given twice");
        if(c.curvature_over_pi == 0) throw std::invalid_argument(where + " has curvature 0, which is no cone");
        if(c.curvature_over_pi > 1)
          throw std::invalid_argument(where + " has curvature " + std::to_string(c.curvature_over_pi) +
                                      " pi; a cone angle must stay positive (curvature at most pi)");
        target[i] = 2 * pi - c.curvature_over_pi * pi;
      }
    }

    // Boundary angles and Gauss-Bonnet.
    std::vector<double> theta(n, 0.0);
    report.boundary = compute_boundary_angles(tm, alpha, boost::make_iterator_property_map(theta.begin(), vim),
                                              parameters::vertex_point_map(vpm));
    report.gauss_bonnet = check_gauss_bonnet(report.boundary, cones);
    for(std::size_t i = 0; i < n; ++i)
      if(mesh.on_boundary[i]) target[i] = theta[i];

    // Input lengths and area.
    std::vector<double> length(ne);
    for(std::size_t e = 0; e < ne; ++e)
    {
      const auto& p = get(vpm, vertex_of(mesh, e, 0));
      const auto& q = get(vpm, vertex_of(mesh, e, 1));
      length[e] = std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
      report.mean_edge_length += length[e] / double(ne);
    }
    for(std::size_t f = 0; f < nf; ++f)
    {
      const auto& a = get(vpm, mesh.vertex_handles[mesh.corner_vertex[f][0]]);
      const auto& b = get(vpm, mesh.vertex_handles[mesh.corner_vertex[f][1]]);
      const auto& c = get(vpm, mesh.vertex_handles[mesh.corner_vertex[f][2]]);
      report.surface_area += std::sqrt(CGAL::to_double(CGAL::squared_area(a, b, c)));
    }

    // The conformal solve.
    std::vector<double> u(n, 0.0);
    report.conformal = solver_.solve(tm, boost::make_iterator_property_map(length.begin(), eim),
                                     boost::make_iterator_property_map(target.begin(), vim),
                                     boost::make_iterator_property_map(u.begin(), vim));
    double mean_u = 0;
    for(double x : u) mean_u += x / double(n);
    for(double& x : u) x -= mean_u;

    // The cut graph and the layout of the cut disk.
    std::vector<char> cut(ne, 0);
    report.seam_edges = compute_cut_graph(tm, cones, boost::make_iterator_property_map(cut.begin(), eim),
                                          parameters::vertex_point_map(vpm));
    std::vector<std::array<std::array<double, 2>, 3>> corner;
    lay_out(mesh, length, u, cut, alpha, corner);

    // Scale to grid units.
    report.grid_spacing = grid_spacing(report.surface_area, report.mean_edge_length, options_);
    double flat_area = 0;
    for(std::size_t f = 0; f < nf; ++f) flat_area += std::abs(signed_area(corner[f]));
    const double cells = report.surface_area / (report.grid_spacing * report.grid_spacing);
    report.layout_scale = std::sqrt(cells / flat_area);
    for(auto& c : corner)
      for(auto& p : c)
      {
        p[0] *= report.layout_scale;
        p[1] *= report.layout_scale;
      }
    for(std::size_t f = 0; f < nf; ++f)
    {
      const double a = signed_area(corner[f]);
      report.parameter_area += std::abs(a);
      if(!(a > 0)) ++report.flipped_triangles;
    }
    const double shift = std::log(report.layout_scale); // lengths scale by exp(shift)

    // Boundary alignment, then the output maps.
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        if(mesh.across[f][k][0] >= 0) continue;
        const auto& p = corner[f][(k + 2) % 3];
        const auto& q = corner[f][k];
        const double a = internal::line_angle(q[0] - p[0], q[1] - p[1]);
        const double expected = get(alpha, edge(mesh.face_halfedges[f][k], tm));
        report.max_boundary_alignment_error =
          std::max(report.max_boundary_alignment_error, internal::line_angle_distance(a, expected));
      }
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k) put(uv, mesh.face_halfedges[f][k], Point_2(corner[f][k][0], corner[f][k][1]));
    for(std::size_t i = 0; i < n; ++i) put(log_scale, mesh.vertex_handles[i], u[i] + shift);
    for(std::size_t e = 0; e < ne; ++e) put(seam, mesh.edge_handles[e], cut[e] != 0);
    return report;
  }

private:
  static auto vertex_of(const internal::Corner_table<TriangleMesh>& mesh, std::size_t e, int end)
  {
    return mesh.vertex_handles[mesh.edge_vertices[e][end]];
  }

  static double signed_area(const std::array<std::array<double, 2>, 3>& c)
  {
    return 0.5 * ((c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[1][1] - c[0][1]) * (c[2][0] - c[0][0]));
  }

  // Breadth-first layout of the disk cut along `cut`, with the lengths exp((u_i+u_j)/2) l_ij.
  // The first face is the one of the first boundary edge, placed at its alpha.
  template <class EdgeAngleMap>
  static void lay_out(const internal::Corner_table<TriangleMesh>& mesh, const std::vector<double>& length,
                      const std::vector<double>& u, const std::vector<char>& cut, EdgeAngleMap alpha,
                      std::vector<std::array<std::array<double, 2>, 3>>& corner)
  {
    const std::size_t nf = mesh.number_of_faces();
    std::vector<double> new_length(length.size());
    for(std::size_t e = 0; e < length.size(); ++e)
      new_length[e] = length[e] * std::exp(0.5 * (u[mesh.edge_vertices[e][0]] + u[mesh.edge_vertices[e][1]]));
    corner.assign(nf, {});
    std::vector<char> placed(nf, 0);

    // Places corner (k+1) of f from corners (k+2) = a and k = b (a -> b -> c counterclockwise).
    auto place_third = [&](std::size_t f, int k) {
      const int a = (k + 2) % 3, b = k, c = (k + 1) % 3;
      std::array<double, 3> l{new_length[mesh.opposite_edge[f][0]], new_length[mesh.opposite_edge[f][1]],
                              new_length[mesh.opposite_edge[f][2]]};
      std::array<double, 3> angle, cot;
      internal::triangle_angles_from_lengths(l, angle, cot);
      const double ratio = l[b] / l[c]; // |ac| / |ab|
      const double dx = corner[f][b][0] - corner[f][a][0], dy = corner[f][b][1] - corner[f][a][1];
      const double cs = std::cos(angle[a]), sn = std::sin(angle[a]);
      corner[f][c] = {corner[f][a][0] + ratio * (cs * dx - sn * dy), corner[f][a][1] + ratio * (sn * dx + cs * dy)};
    };

    std::size_t start_face = nf;
    int start_k = 0;
    for(std::size_t f = 0; f < nf && start_face == nf; ++f)
      for(int k = 0; k < 3; ++k)
        if(mesh.across[f][k][0] < 0)
        {
          start_face = f;
          start_k = k;
          break;
        }
    // Halfedge start_k runs from corner (k+2) to corner k; in the plane it makes the angle
    // alpha with the v axis: direction (sin alpha, cos alpha).
    {
      const std::size_t f = start_face;
      const int k = start_k;
      const double a = get(alpha, mesh.edge_handles[mesh.opposite_edge[f][(k + 1) % 3]]);
      const double l = new_length[mesh.opposite_edge[f][(k + 1) % 3]];
      corner[f][(k + 2) % 3] = {0, 0};
      corner[f][k] = {l * std::sin(a), l * std::cos(a)};
      place_third(f, k);
      placed[f] = 1;
    }
    std::deque<std::size_t> queue{start_face};
    while(!queue.empty())
    {
      const std::size_t f = queue.front();
      queue.pop_front();
      for(int k = 0; k < 3; ++k)
      {
        const int g = mesh.across[f][k][0], m = mesh.across[f][k][1];
        if(g < 0 || placed[g] || cut[mesh.opposite_edge[f][(k + 1) % 3]]) continue;
        // The other side of halfedge k of f is halfedge m of g: it runs from corner k of f
        // (corner m+2 of g) to corner k+2 of f (corner m of g).
        corner[g][(m + 2) % 3] = corner[f][k];
        corner[g][m] = corner[f][(k + 2) % 3];
        place_third(std::size_t(g), m);
        placed[g] = 1;
        queue.push_back(std::size_t(g));
      }
    }
  }

  Parameterization_options options_;
  ConformalSolver solver_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H
