// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/cut_graph.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/handle_loops.h>
#include <CGAL/Quasiisothermic_layout/internal/holonomy_constrained_solve.h>
#include <CGAL/Quasiisothermic_layout/internal/intrinsic_delaunay.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/surface_topology.h>

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/squared_distance_3.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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
/// - default: \f$h = \max(\bar l, \sqrt{A/1000})\f$: about a thousand cells, but no cell
///   narrower than an input edge, finer than the input can say where the curvature lines run.
inline double grid_spacing(double surface_area, double mean_edge_length, const Parameterization_options& options)
{
  if(options.cells > 0 && options.spacing_in_mean_edge_lengths > 0)
    throw std::invalid_argument("give either a grid spacing or a cell count, not both");
  if(options.cells > 0) return std::sqrt(surface_area / double(options.cells));
  if(options.spacing_in_mean_edge_lengths > 0) return options.spacing_in_mean_edge_lengths * mean_edge_length;
  return std::max(mean_edge_length, std::sqrt(surface_area / 1000.0));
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

namespace internal {

// The linear algebra of a model of `ConformalSolver`: its optional `Solver_traits` type, or
// the package's default.
template <class Solver>
typename Solver::Solver_traits conformal_solver_traits(int);
template <class Solver>
Default_sparse_cholesky_solver_traits conformal_solver_traits(long);
template <class Solver>
using Conformal_solver_traits = decltype(conformal_solver_traits<Solver>(0));

// Whether a model of `ConformalSolver` gives access to its traits object (the optional
// `Solver_traits& solver_traits()`).
template <class Solver>
auto has_solver_traits_object(int)
  -> std::is_same<decltype(std::declval<Solver&>().solver_traits()), Conformal_solver_traits<Solver>&>;
template <class Solver>
std::false_type has_solver_traits_object(long);
template <class Solver>
constexpr bool has_solver_traits_object_v = decltype(has_solver_traits_object<Solver>(0))::value;

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The handles of a surface of genus \f$g \ge 1\f$: the \f$2g\f$ handle loops of the cut
/// graph and the holonomy of the metric along them. The holonomy of a loop is measured as
/// the turning of the edges it crosses in the development of its strip of faces; the
/// curvature lines ask for a multiple of \f$\pi\f$ (their own turning against those
/// edges). The residual is the holonomy minus that target: nonzero for the conformal
/// metric in general, down to the solver's tolerance after the constrained solve.
struct Handle_holonomy_report
{
  long long genus = 0;          ///< of the surface
  std::size_t loops = 0;        ///< handle loops: \f$2g\f$
  std::size_t cut_edges = 0;    ///< edges the handle loops add to the cut graph
  std::vector<std::size_t> cut_edge_indices; ///< those edges, by their index in the edge index map
  std::vector<std::size_t> loop_faces; ///< per loop: the number of faces it passes
  std::vector<double> residual_before; ///< per loop, radians: of the conformal metric with the cones
  std::vector<double> residual_after;  ///< per loop, radians: after the constrained solve
  /// Per loop: the smallest distance to a half-integer of the field's turning per face over
  /// \f$\pi\f$. Near 0 the field turns by about \f$\pi/2\f$ within a face (near an
  /// umbilic), where the loop's target is ambiguous.
  std::vector<double> field_margin;
  /// Per loop: the multiple of \f$\pi\f$ by which the target differs from the field's own
  /// (the correction is kept below \f$\pi/2\f$): 0 when the grid follows the field
  /// along the loop, else the field turns by that many half-turns against the grid there,
  /// which only more cones could avoid.
  std::vector<long long> field_winding_over_pi;
  std::size_t iterations = 0;     ///< Newton steps of the constrained solve
  std::size_t factorizations = 0; ///< its sparse factorizations
  std::size_t flips = 0;          ///< its intrinsic Delaunay flips (the metric's triangulation)
  double max_deformation = 0;     ///< largest change of a log edge length beyond the conformal one
  double seconds = 0;             ///< its time
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `Quasiisothermic_parameterization::parameterize()` did.
struct Parameterization_report
{
  Boundary_angles_summary boundary; ///< the boundary angles \f$\theta_j\f$
  Gauss_bonnet_balance gauss_bonnet; ///< the cones against the boundary
  Conformal_solve_report conformal;  ///< what the conformal solver did
  Handle_holonomy_report handles;    ///< the handle loops and their holonomy (genus at least 1)
  std::size_t cones = 0;             ///< the number of cones
  std::size_t seam_edges = 0;        ///< interior edges of the cut graph
  double surface_area = 0;        ///< 3D area of the mesh
  double mean_edge_length = 0;    ///< of the input
  double grid_spacing = 0;        ///< the spacing on the surface, a 3D length
  double parameter_area = 0;      ///< area of the layout after scaling: about the number of cells
  double layout_scale = 0;        ///< the scale applied to the laid-out flat metric
  std::size_t flipped_triangles = 0;  ///< faces with non-positive signed area in the layout
  double max_boundary_alignment_error = 0; ///< max over boundary edges of |alpha - alpha~| mod pi
  /// Largest distance between the positions one vertex gets in the faces of one wedge (a fan
  /// between cut or boundary edges) when the layout is developed face by face, in grid
  /// units: round-off for a flat metric.
  double max_layout_closure_error = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A quasiisothermic parameterization of a connected triangulated surface (Sechelmann,
/// R&ouml;rig, Bobenko 2012, Sec. 4; the paper's disks, and surfaces with holes, closed or
/// with handles): a discrete conformal map to the plane with cones, whose parameter lines
/// meet every boundary edge at exactly the angle of the principal curvature line.
///
/// The steps, each with its own function in the package:
/// 1. the boundary angles \f$\theta_j\f$ from \f$\alpha\f$ on the boundary edges
///    (`compute_boundary_angles()`), checked with the cones against Gauss-Bonnet
///    (`check_gauss_bonnet()`);
/// 2. the cut graph: shortest paths that join the boundary loops (on a closed surface, the
///    cones) into a tree, and from the other cones to it (`compute_cut_graph()`); on a
///    surface of genus \f$g \ge 1\f$, the \f$2g\f$ handle loops of a tree-cotree
///    decomposition grown from that tree;
/// 3. the conformal solve with angle sums \f$2\pi\f$ at ordinary interior vertices,
///    \f$2\pi - k\pi\f$ at cones, \f$\theta_j\f$ on the boundary (the `ConformalSolver`).
///    When it fails, or its metric has triangles that violate the triangle inequality (the
///    angles admit no flat metric on this connectivity; typical for a cone of angle
///    \f$3\pi\f$ at a vertex of low valence, or for slivers), the solve is repeated on an
///    intrinsic triangulation of the same vertices kept Delaunay by Ptolemy flips
///    (Gillespie, Springborn, Crane 2021; Campen et al. 2021). When every edge may flip,
///    that metric exists for any angles that satisfy Gauss-Bonnet; here the cut and
///    boundary edges do not flip (the output is the input mesh with its cut), so a triangle
///    next to them can stay degenerate: the cut is then sought again around such a cut edge,
///    and one next to the boundary is an error (`split_boundary_slivers()` removes its
///    usual cause beforehand). `Conformal_solve_report::intrinsic_flips` says whether the
///    flips were needed. On a surface with handles, the metric is then changed until its
///    holonomy along every handle loop is the one the curvature lines ask for, up to a
///    multiple of \f$\pi\f$ (`Handle_holonomy_report`; the user's manual says how), on the
///    intrinsic Delaunay triangulations of its iterates (the cut edges do not flip);
/// 4. a breadth-first layout of the cut disk with the new lengths, started with one boundary
///    edge (on a closed surface, one cut edge) at its angle \f$\alpha\f$ from the \f$v\f$
///    axis: by construction every boundary
///    edge then meets the \f$v\f$ axis at its \f$\alpha\f$. Every corner of the input gets
///    the position of its vertex in the fan of faces between cut or boundary edges it lies in
///    (after flips, the input triangles are drawn straight between these positions);
/// 5. a uniform scaling such that the grid of spacing `grid_spacing()` on the surface has
///    spacing 1 in the layout.
///
/// Across a cut the two sides differ by a rotation by a multiple of \f$\pi/2\f$ (by \f$\pi\f$
/// from a \f$\pm\pi\f$ cone; across a cut between boundary loops, by the turning of the
/// loops it separates) and a translation; the translation is not yet rounded to the grid (the
/// seamless correction is a separate step).
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): in the layout stage, after the cones; a layout
/// with cuts then goes to `make_seamless()`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`: a connected
///         triangulated surface, oriented (the orientation gives the normal of the \f$\alpha\f$ convention)
/// \tparam ConformalSolver a model of `ConformalSolver`. The intrinsic Delaunay solve of
///         step 3 factorizes with its linear algebra: its traits object when it has
///         `solver_traits()`, else a default-constructed `Solver_traits` when it has that
///         type, else `Default_sparse_cholesky_solver_traits`.
///         <b>%Default:</b> `Discrete_conformal_map_solver<TriangleMesh>`
template <class TriangleMesh, class ConformalSolver = Discrete_conformal_map_solver<TriangleMesh>>
class Quasiisothermic_parameterization
{
public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor; ///< the vertex type
  using Cone_type = Cone<vertex_descriptor>; ///< a cone at a vertex of the mesh

  /// A parameterization with the grid of `options` and the conformal solver `solver`.
  explicit Quasiisothermic_parameterization(Parameterization_options options = Parameterization_options(),
                                            ConformalSolver solver = ConformalSolver())
    : options_(options), solver_(std::move(solver))
  {}

  ConformalSolver& conformal_solver() { return solver_; }             ///< the conformal solver
  const Parameterization_options& options() const { return options_; } ///< the grid options

  /// Computes the parameterization.
  ///
  /// \tparam EdgeAngleMap a readable property map from edges to `double`: the line angle
  ///         \f$\alpha\f$ of every edge (`compute_curvature_line_angles()`)
  /// \tparam HalfedgeUVMap a writable property map from halfedges to a 2D point type
  ///         constructible from two doubles: receives, for every non-border halfedge `h`,
  ///         the corner of `target(h)` in `face(h)`, in grid units (grid lines at integers)
  /// \tparam VertexLogScaleMap a writable property map from vertices to `double`: receives
  ///         \f$u\f$ with \f$|uv(i) - uv(j)| = e^{(u_i+u_j)/2}\,l_{ij}\f$ in the scaled layout
  ///         (for `projective_weight()`); after intrinsic flips this holds on the edges of
  ///         the intrinsic triangulation, where \f$l_{ij}\f$ are their Ptolemy lengths
  /// \tparam EdgeSeamMap a read-write property map from edges to `bool`: receives the cut graph
  /// \tparam NamedParameters optional `vertex_point_map`
  ///
  /// \param tm the mesh
  /// \param alpha the line angles
  /// \param cones interior vertices with their curvature in units of \f$\pi\f$ (at most 1, not 0)
  /// \param uv receives the layout
  /// \param log_scale receives the log scale factors
  /// \param seam receives the cut graph: `true` on its edges
  /// \param np optional `vertex_point_map`
  ///
  /// \throws std::invalid_argument when the mesh is not one connected surface or a cone is
  ///         invalid (boundary vertex, repeated vertex, curvature 0 or above pi);
  ///         `Gauss_bonnet_error` when the cones do not make up the curvature the boundary
  ///         requires; `Conformal_map_error` when the `ConformalSolver` fails on a mesh with
  ///         edges of zero length, when the intrinsic Delaunay solve fails too (it keeps
  ///         degenerate triangles next to the edges that may not flip), when the
  ///         holonomy-constrained solve of a surface with handles fails,
  ///         or when the layout does not close up. Nothing is written to the output maps then.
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

    // Edges numbered by the edge index map, as the conformal solver and the cut graph see them.
    const auto vim = CGAL::get_initialized_vertex_index_map(tm);
    const auto eim = CGAL::get_initialized_edge_index_map(tm);
    const internal::Indexed_triangle_mesh mesh =
      internal::make_indexed_triangle_mesh(tm, parameters::vertex_point_map(vpm).edge_index_map(eim));
    const Surface_topology topology = internal::check_connected_surface(mesh);
    const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, parameters::edge_index_map(eim));
    const std::size_t n = mesh.number_of_vertices(), ne = mesh.number_of_edges(), nf = mesh.number_of_faces();

    Parameterization_report report;
    report.cones = cones.size();
    report.handles.genus = topology.genus;
    std::vector<int> cone_vertices;
    for(const Cone_type& c : cones) cone_vertices.push_back(int(get(vim, c.vertex)));

    // Cones: interior, distinct, curvature in {..., -2, -1, 1}.
    std::vector<double> target(n, 2 * pi);
    {
      std::set<std::size_t> seen;
      for(const Cone_type& c : cones)
      {
        const std::size_t i = get(vim, c.vertex);
        if(i >= n) throw std::invalid_argument("a cone refers to a vertex that is not in the mesh");
        const std::string where = "cone at vertex " + std::to_string(i);
        if(mesh.on_border[i]) throw std::invalid_argument(where + " is on the boundary; cones must be interior vertices");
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
      if(mesh.on_border[i]) target[i] = theta[i];

    // Input lengths and area.
    std::vector<double> length(ne);
    for(std::size_t e = 0; e < ne; ++e)
    {
      const auto& p = get(vpm, handles.vertex_handles[std::size_t(mesh.edge_vertices[e][0])]);
      const auto& q = get(vpm, handles.vertex_handles[std::size_t(mesh.edge_vertices[e][1])]);
      length[e] = std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
      report.mean_edge_length += length[e] / double(ne);
    }
    for(std::size_t f = 0; f < nf; ++f)
    {
      const auto& a = get(vpm, handles.vertex_handles[std::size_t(mesh.corner_vertex[f][0])]);
      const auto& b = get(vpm, handles.vertex_handles[std::size_t(mesh.corner_vertex[f][1])]);
      const auto& c = get(vpm, handles.vertex_handles[std::size_t(mesh.corner_vertex[f][2])]);
      report.surface_area += std::sqrt(CGAL::to_double(CGAL::squared_area(a, b, c)));
    }

    bool positive_lengths = true;
    std::vector<double> log_length(ne);
    for(std::size_t e = 0; e < ne; ++e)
    {
      positive_lengths = positive_lengths && length[e] > 0 && std::isfinite(length[e]);
      log_length[e] = std::log(length[e]);
    }

    // The conformal solve on the mesh as it is. Where it fails, or ends with triangles that
    // violate the triangle inequality (then no layout of the new lengths closes up: there is
    // no flat metric with these angles on this connectivity), solve again on an intrinsic
    // triangulation kept Delaunay by Ptolemy flips.
    std::vector<double> u(n, 0.0);
    std::string failure;
    try
    {
      report.conformal = solver_.solve(tm, boost::make_iterator_property_map(length.begin(), eim),
                                       boost::make_iterator_property_map(target.begin(), vim),
                                       boost::make_iterator_property_map(u.begin(), vim));
    }
    catch(const Conformal_map_error& e)
    {
      if(!positive_lengths) throw;
      failure = e.what();
    }
    report.conformal.degenerate_triangles_without_flips = report.conformal.degenerate_triangles;
    const bool need_flips = !failure.empty() || report.conformal.degenerate_triangles > 0;

    // The cut graph: shortest paths from the cones to the boundary. Its edges, like those of
    // the boundary, do not flip; should a triangle next to a cut edge stay degenerate, the
    // paths are sought again around that edge.
    std::vector<char> cut(ne, 0), avoid(ne, 0);
    internal::Handle_loops handle_loops;
    internal::Intrinsic_triangulation input_triangulation(mesh, log_length, cut);
    internal::Intrinsic_triangulation triangulation = input_triangulation;
    const internal::Stopwatch flip_watch;
    for(int attempt = 0;; ++attempt)
    {
      report.seam_edges = internal::compute_cut_graph_avoiding(tm, cones, boost::make_iterator_property_map(cut.begin(), eim),
                                                               vpm, avoid);
      if(topology.genus > 0)
      {
        handle_loops = internal::compute_handle_loops(mesh, topology.genus, cut, cone_vertices, length);
        report.seam_edges += handle_loops.cut_edges.size();
      }
      input_triangulation = internal::Intrinsic_triangulation(mesh, log_length, cut);
      triangulation = input_triangulation;
      if(!need_flips) break;
      if(topology.genus > 0)
      {
        // The holonomy-constrained solve flips as it goes, from the input metric.
        std::fill(u.begin(), u.end(), 0.0);
        break;
      }
      // From the input metric: the degenerate solution can be arbitrarily far from the flat one.
      std::fill(u.begin(), u.end(), 0.0);
      internal::Intrinsic_solve_result flipped;
      try
      {
        flipped = solve_with_intrinsic_flips(triangulation, target, u);
      }
      catch(const std::runtime_error& e)
      {
        throw Conformal_map_error((failure.empty() ? std::string() : failure + "; ") + e.what());
      }
      report.conformal.iterations += flipped.iterations;
      report.conformal.line_search_halvings += flipped.line_search_halvings;
      report.conformal.factorizations += flipped.factorizations;
      report.conformal.max_angle_error = flipped.max_angle_error;
      report.conformal.energy = flipped.energy;
      report.conformal.degenerate_triangles = flipped.degenerate_triangles;
      report.conformal.intrinsic_flips = triangulation.flips;
      if(flipped.degenerate_triangles == 0) break;
      bool rerouted = false;
      for(int e : flipped.cut_edges_at_degenerate_triangles)
        if(!avoid[std::size_t(e)])
        {
          avoid[std::size_t(e)] = 1;
          rerouted = true;
        }
      if(!rerouted || attempt == 3)
        throw Conformal_map_error(
          "the discrete conformal map has no flat metric with these angles even with intrinsic Delaunay flips: " +
          std::to_string(flipped.degenerate_triangles) + " triangles stay degenerate next to " +
          std::to_string(flipped.boundary_edges_at_degenerate_triangles) + " boundary and " +
          std::to_string(flipped.cut_edges_at_degenerate_triangles.size()) + " cut edges, which may not flip");
    }
    if(need_flips && topology.genus == 0)
    {
      report.conformal.solver += (report.conformal.solver.empty() ? "" : ", then ");
      report.conformal.solver += "intrinsic Delaunay (Ptolemy flips)";
      report.conformal.seconds += flip_watch.seconds();
    }
    if(topology.genus > 0) meet_handle_holonomy(mesh, handles, alpha, handle_loops, target, triangulation, u, report);
    double mean_u = 0;
    for(double x : u) mean_u += x / double(n);
    for(double& x : u) x -= mean_u;

    // The layout of the cut disk, started with the first boundary edge (on a closed surface
    // the first cut edge) at its alpha; the corners of the input take the positions of their
    // wedges.
    int start_edge = -1;
    for(std::size_t f = 0; f < nf && start_edge < 0; ++f)
      for(int k = 0; k < 3 && start_edge < 0; ++k)
        if(mesh.face_across(int(f), k) < 0) start_edge = mesh.side_edge[f][std::size_t(k)];
    const bool closed = start_edge < 0;
    for(std::size_t e = 0; e < ne && start_edge < 0; ++e)
      if(cut[e]) start_edge = int(e);
    if(start_edge < 0)
      throw Gauss_bonnet_error("a closed surface has no layout in the plane without cones");
    std::vector<std::array<std::array<double, 2>, 3>> flat_corner, corner;
    internal::lay_out_intrinsic(triangulation, u, start_edge, get(alpha, handles.edge_handles[std::size_t(start_edge)]),
                                flat_corner);
    const double closure = internal::corners_by_wedge(input_triangulation, triangulation, flat_corner, corner);

    // On a closed surface the start edge alone fixes the rotation of the layout, and its
    // alpha may be off (the cut edges start at cones, near umbilics): the layout is turned
    // to fit the line angles of all edges at once.
    if(closed) turn_to_fit_line_angles(mesh, handles, alpha, corner, flat_corner);

    // Scale to grid units.
    report.grid_spacing = grid_spacing(report.surface_area, report.mean_edge_length, options_);
    double flat_area = 0;
    for(const auto& c : flat_corner) flat_area += std::abs(signed_area(c));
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
    report.max_layout_closure_error = closure * report.layout_scale;
    if(!(report.max_layout_closure_error <= 1e-6 * std::sqrt(std::max(1.0, report.parameter_area))))
      throw Conformal_map_error("the layout does not close up around the vertices (corners of one vertex differ by " +
                                std::to_string(report.max_layout_closure_error) + " grid units)");

    // Boundary alignment, then the output maps.
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        if(mesh.face_across(int(f), k) >= 0) continue;
        const auto& p = corner[f][(k + 2) % 3];
        const auto& q = corner[f][k];
        const double a = internal::line_angle(q[0] - p[0], q[1] - p[1]);
        const double expected = get(alpha, handles.edge_handles[std::size_t(mesh.side_edge[f][std::size_t(k)])]);
        report.max_boundary_alignment_error =
          std::max(report.max_boundary_alignment_error, internal::line_angle_distance(a, expected));
      }
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
        put(uv, handles.side_halfedges[3 * f + std::size_t(k)], Point_2(corner[f][k][0], corner[f][k][1]));
    for(std::size_t i = 0; i < n; ++i) put(log_scale, handles.vertex_handles[i], u[i] + shift);
    for(std::size_t e = 0; e < ne; ++e) put(seam, handles.edge_handles[e], cut[e] != 0);
    return report;
  }

private:
  // Calls `f` with the linear algebra of the conformal solver: its traits object when it
  // gives access to it, else one of its `Solver_traits` type, else the default.
  template <class Function>
  auto with_solver_traits(const Function& f)
  {
    if constexpr(internal::has_solver_traits_object_v<ConformalSolver>)
      return f(solver_.solver_traits());
    else
    {
      internal::Conformal_solver_traits<ConformalSolver> traits;
      return f(traits);
    }
  }

  // The solve on the intrinsic triangulation.
  internal::Intrinsic_solve_result solve_with_intrinsic_flips(internal::Intrinsic_triangulation& triangulation,
                                                              const std::vector<double>& target, std::vector<double>& u)
  {
    return with_solver_traits([&](auto& traits) {
      return internal::solve_conformal_with_intrinsic_flips(traits, triangulation, target, u, 1e-10, 100);
    });
  }

  // On a surface with handles: the holonomy the field asks of every handle loop, and the
  // solve that gives the metric of `triangulation` and `u` (the conformal one on entry)
  // those holonomies along with the angle sums `target`.
  template <class EdgeAngleMap>
  void meet_handle_holonomy(const internal::Indexed_triangle_mesh& mesh,
                            const internal::Indexed_triangle_mesh_descriptors<TriangleMesh>& handles, EdgeAngleMap alpha,
                            const internal::Handle_loops& loops, const std::vector<double>& target,
                            internal::Intrinsic_triangulation& triangulation, std::vector<double>& u,
                            Parameterization_report& report)
  {
    const internal::Stopwatch watch;
    const std::size_t nf = mesh.number_of_faces(), ne = mesh.number_of_edges();
    std::vector<double> input_angle(3 * nf), edge_alpha(ne);
    {
      const std::vector<double> zero(mesh.number_of_vertices(), 0.0);
      std::array<double, 3> x, angle, cot;
      for(std::size_t f = 0; f < nf; ++f)
      {
        triangulation.face_angles(f, zero, x, angle, cot);
        for(int k = 0; k < 3; ++k) input_angle[3 * f + std::size_t(k)] = angle[std::size_t(k)];
      }
    }
    std::vector<double> conformal_angle(3 * nf);
    {
      std::array<double, 3> x, angle, cot;
      for(std::size_t f = 0; f < nf; ++f)
      {
        triangulation.face_angles(f, u, x, angle, cot);
        for(int k = 0; k < 3; ++k) conformal_angle[3 * f + std::size_t(k)] = angle[std::size_t(k)];
      }
    }
    for(std::size_t e = 0; e < ne; ++e) edge_alpha[e] = get(alpha, handles.edge_handles[e]);
    std::vector<std::vector<internal::Loop_turn>> turns;
    std::vector<double> loop_target;
    Handle_holonomy_report& h = report.handles;
    for(const internal::Dual_loop& loop : loops.dual_loops)
    {
      turns.push_back(internal::loop_turns(mesh.side_edge, loop));
      double margin = 0;
      loop_target.push_back(internal::field_aligned_turning(turns.back(), loop, input_angle, edge_alpha, &margin));
      h.field_margin.push_back(margin);
      // The grid continues across the cut for any multiple of pi: the one nearest the
      // conformal metric's, so that the correction stays below pi/2. Another than the
      // field's own leaves the field winding against the grid along the loop.
      const double conformal_turning = internal::loop_turning(turns.back(), conformal_angle);
      const double winding = std::round((conformal_turning - loop_target.back()) / internal::pi);
      loop_target.back() += winding * internal::pi;
      h.field_winding_over_pi.push_back((long long)winding);
      h.loop_faces.push_back(loop.faces.size());
    }
    h.loops = turns.size();
    h.cut_edges = loops.cut_edges.size();
    h.cut_edge_indices.assign(loops.cut_edges.begin(), loops.cut_edges.end());
    internal::Holonomy_solve_result solved;
    try
    {
      solved = with_solver_traits([&](auto& traits) {
        return internal::solve_conformal_with_holonomy(traits, triangulation, target, loops.dual_loops, loop_target, u,
                                                       1e-10, 50);
      });
    }
    catch(const std::runtime_error& e)
    {
      throw Conformal_map_error(e.what());
    }
    h.residual_before = solved.residual_before;
    h.residual_after = solved.residual_after;
    h.iterations = solved.iterations;
    h.factorizations = solved.factorizations;
    h.seconds = watch.seconds();
    h.flips = solved.flips;
    report.conformal.intrinsic_flips += solved.flips;
    report.conformal.solver += (report.conformal.solver.empty() ? "" : ", then ");
    report.conformal.solver += "holonomy-constrained Newton";
    if(solved.flips > 0) report.conformal.solver += " (intrinsic Delaunay flips)";
    h.max_deformation = solved.max_deformation;
    report.conformal.max_angle_error = solved.max_angle_error;
    report.conformal.degenerate_triangles = 0; // the solve accepts no step that leaves one
  }

  // Rotates the layout by the angle that best fits the line angles of the edges: the
  // length-weighted mean of the doubled misfits (alpha is a line angle, defined modulo pi).
  template <class EdgeAngleMap>
  static void turn_to_fit_line_angles(const internal::Indexed_triangle_mesh& mesh,
                                      const internal::Indexed_triangle_mesh_descriptors<TriangleMesh>& handles,
                                      EdgeAngleMap alpha, std::vector<std::array<std::array<double, 2>, 3>>& corner,
                                      std::vector<std::array<std::array<double, 2>, 3>>& flat_corner)
  {
    std::complex<double> misfit = 0;
    for(std::size_t f = 0; f < corner.size(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        const auto& p = corner[f][std::size_t((k + 2) % 3)];
        const auto& q = corner[f][std::size_t(k)];
        const double a = internal::line_angle(q[0] - p[0], q[1] - p[1]);
        const double expected = get(alpha, handles.edge_handles[std::size_t(mesh.side_edge[f][std::size_t(k)])]);
        misfit += std::hypot(q[0] - p[0], q[1] - p[1]) * std::polar(1.0, 2 * (a - expected));
      }
    if(std::abs(misfit) == 0) return;
    // The line angle is measured from the v axis clockwise (tan alpha = du/dv): turning the
    // layout counterclockwise by t lowers every line angle by t.
    const double t = 0.5 * std::arg(misfit);
    const double c = std::cos(t), s = std::sin(t);
    for(auto* corners : {&corner, &flat_corner})
      for(auto& triangle : *corners)
        for(auto& p : triangle) p = {c * p[0] - s * p[1], s * p[0] + c * p[1]};
  }

  static double signed_area(const std::array<std::array<double, 2>, 3>& c)
  {
    return 0.5 * ((c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[1][1] - c[0][1]) * (c[2][0] - c[0][0]));
  }

  Parameterization_options options_;
  ConformalSolver solver_;

};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_PARAMETERIZATION_H
