// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_OPTIMIZE_S_ISOTHERMIC_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_OPTIMIZE_S_ISOTHERMIC_H

#include <CGAL/Quasiisothermic_layout/Closeness_energy.h>
#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/Least_squares_optimizer.h>
#include <CGAL/Quasiisothermic_layout/S_isothermic_energies.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/s_isothermic_geometry.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
/// The largest and the root-mean-square value of a set of residuals.
struct Residual_statistics
{
  double max = 0;        ///< the largest absolute value
  double rms = 0;        ///< the root mean square
  std::size_t count = 0; ///< the number of residuals
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The S-isothermic residuals of a mesh, each relative to the local mean edge length:
/// planarity (the distance of the diagonals of a quad, the largest distance to the
/// plane fit of a larger polygon), incircle (the Pitot defect of a quad) and touch (the
/// distance between the two faces' touching points on an edge).
struct S_isothermic_residuals
{
  /// \name On inner quads
  /// Quads with no border edge; touch on the edges of inner quads whose other face is a
  /// triangle or a quad with no border edge either.
  /// @{
  Residual_statistics planarity; ///< planarity of the inner quads
  Residual_statistics incircle;  ///< incircle (Pitot) defect of the inner quads
  Residual_statistics touch;     ///< touch defect on their edges
  /// @}
  /// \name On all faces
  /// Planarity of faces with 4 or more vertices, incircle of quads, touch on all interior
  /// edges between triangles or quads.
  /// @{
  Residual_statistics all_planarity; ///< planarity of every face of 4 or more vertices
  Residual_statistics all_incircle;  ///< incircle defect of every quad
  Residual_statistics all_touch;     ///< touch defect on every interior edge between triangles or quads
  /// @}
  std::size_t inner_quads = 0; ///< the number of inner quads
};

namespace internal {

struct Residual_accumulator
{
  double max = 0, squares = 0;
  std::size_t count = 0;
  void add(double r)
  {
    r = std::abs(r);
    max = std::max(max, r);
    squares += r * r;
    ++count;
  }
  Residual_statistics statistics() const
  {
    return {max, count ? std::sqrt(squares / double(count)) : 0.0, count};
  }
};

template <class PolygonMesh, class VertexPointMap>
double mean_edge_length(const PolygonMesh& pm, const VertexPointMap& vpm)
{
  double sum = 0;
  std::size_t n = 0;
  for(auto e : edges(pm))
  {
    const auto &p = get(vpm, source(halfedge(e, pm), pm)), &q = get(vpm, target(halfedge(e, pm), pm));
    sum += std::sqrt(CGAL::square(CGAL::to_double(p.x() - q.x())) + CGAL::square(CGAL::to_double(p.y() - q.y())) +
                     CGAL::square(CGAL::to_double(p.z() - q.z())));
    ++n;
  }
  return n ? sum / double(n) : 1.0;
}

template <class PolygonMesh>
bool is_inner_quad(typename boost::graph_traits<PolygonMesh>::face_descriptor f, const PolygonMesh& pm)
{
  return face_size(f, pm) == 4 && !has_border_edge(f, pm);
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Measures the S-isothermic residuals of `pm` (see `S_isothermic_residuals`).
///
/// \tparam PolygonMesh a model of `FaceListGraph` and `EdgeListGraph`
/// \param pm the mesh
/// \param np optional `vertex_point_map`
template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
S_isothermic_residuals measure_s_isothermic_residuals(const PolygonMesh& pm,
                                                      const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using internal::Vec3;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, pm));
  auto position = [&](auto v) {
    const auto& p = get(vpm, v);
    return Vec3<double>{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  internal::Residual_accumulator planarity, incircle, touch, all_planarity, all_incircle, all_touch;
  S_isothermic_residuals result;
  for(auto f : faces(pm))
  {
    std::vector<Vec3<double>> p;
    for(auto v : vertices_around_face(halfedge(f, pm), pm)) p.push_back(position(v));
    const bool inner = internal::is_inner_quad(f, pm);
    if(inner) ++result.inner_quads;
    if(p.size() == 4)
    {
      const double d = internal::quad_diagonal_distance(p.data()), pitot = internal::quad_pitot(p.data());
      all_planarity.add(d);
      all_incircle.add(pitot);
      if(inner)
      {
        planarity.add(d);
        incircle.add(pitot);
      }
    }
    else if(p.size() > 4)
    {
      std::vector<double> distances(p.size());
      internal::polygon_plane_distances(p.data(), int(p.size()), distances.data());
      double largest = 0;
      for(double d : distances) largest = std::max(largest, std::abs(d));
      all_planarity.add(largest);
    }
  }
  for(auto e : edges(pm))
  {
    const auto h = halfedge(e, pm), o = opposite(h, pm);
    if(is_border(h, pm) || is_border(o, pm)) continue;
    const std::size_t left = internal::face_size(face(h, pm), pm), right = internal::face_size(face(o, pm), pm);
    if(left > 4 || right > 4) continue;
    const Vec3<double> p[6] = {position(source(h, pm)),        position(target(h, pm)),
                               position(source(prev(h, pm), pm)), position(target(next(h, pm), pm)),
                               position(source(prev(o, pm), pm)), position(target(next(o, pm), pm))};
    const double t = internal::touching_point_distance(p, left == 3, right == 3);
    all_touch.add(t);
    if((left == 4 || right == 4) && !internal::has_border_edge(face(h, pm), pm) &&
       !internal::has_border_edge(face(o, pm), pm))
      touch.add(t);
  }
  result.planarity = planarity.statistics();
  result.incircle = incircle.statistics();
  result.touch = touch.statistics();
  result.all_planarity = all_planarity.statistics();
  result.all_incircle = all_incircle.statistics();
  result.all_touch = all_touch.statistics();
  return result;
}

/// \ingroup PkgQuasiisothermicLayoutRef
/// The options of `optimize_s_isothermic()`. The weights are the \f$\lambda\f$ of paper
/// eq. (6); every residual is dimensionless, so the defaults do not depend on the scale of
/// the mesh.
struct S_isothermic_options
{
  double planarity_weight = 1; ///< weight of `Planarity_energy`, a constraint
  double incircle_weight = 1;  ///< weight of `Incircle_energy`, a constraint
  double touch_weight = 1;     ///< weight of `Touching_incircles_energy`, a constraint
  /// The initial weight of the closeness term; it decays by `closeness_decay` per
  /// iteration down to `closeness_floor` times itself.
  double closeness_weight = 1;
  double closeness_decay = 0.1; ///< factor on the soft weights after every iteration
  double closeness_floor = 0;   ///< the smallest soft weight, a fraction of the initial one
  /// The initial weight of the displacement term (`Displacement_energy`), which keeps
  /// vertices from sliding along the surface where nothing asks them to; it decays with
  /// the closeness term. 0 leaves it out.
  double displacement_weight = 1;
  /// The weight of the optional fairness term (`Fairness_energy`); 0 leaves it out. It
  /// decays with the closeness term.
  double fairness_weight = 0;
  /// The faces asked for touching incircles: all of them by default. For a quad mesh cut
  /// out of a layout (`extract_quad_mesh()`), whose border faces are the cells trimmed by
  /// the boundary, `Incircle_faces::inner` leaves those to planarity: measured on the
  /// bundled meshes through `qiso` (whose default it is), the result then stays 0.03 to
  /// 0.8% of the bounding-box diagonal off the input instead of 0.9 to 1.5%.
  Incircle_faces incircle_faces = Incircle_faces::all;
  /// How `Planarity_energy` measures a quad.
  Planarity_measure planarity_measure = Planarity_measure::diagonal_distance;
  /// Border vertices within this many local edge lengths of the input's border follow it.
  double boundary_curve_distance = 0.05;
  /// The largest number of Levenberg–Marquardt iterations.
  int max_iterations = 60;
  /// Converged when every planarity, incircle and touch residual is below this.
  double constraint_tolerance = 1e-11;
  /// A face is counted as having an incircle when it has one within this tolerance
  /// (relative to its radius), see `compute_incircles()`.
  double incircle_tolerance = 1e-5;
  /// Further energies of the user, over the same variables: coordinate \f$k\f$ of vertex
  /// \f$v\f$ is `x[3 * get(vertex_index_map, v) + k]`. They are minimized together with the
  /// S-isothermic terms, with their own weights and roles.
  Energy_sum additional_energies;
};

/// \ingroup PkgQuasiisothermicLayoutRef
/// What `optimize_s_isothermic()` did.
struct S_isothermic_report
{
  std::size_t vertices = 0;    ///< vertices of the mesh
  std::size_t faces = 0;       ///< its faces
  std::size_t quads = 0;       ///< its quads
  std::size_t inner_quads = 0; ///< its quads with no border edge
  std::size_t vertices_on_boundary_curve = 0; ///< border vertices that follow the reference's border curve
  S_isothermic_residuals before; ///< the residuals of the input mesh
  S_isothermic_residuals after;  ///< the residuals of the result
  /// The largest distance of a vertex to the reference surface before, over the diagonal
  /// of the reference's bounding box.
  double max_distance_before = 0;
  double max_distance_after = 0; ///< the same after
  /// The largest displacement of a vertex, over the same diagonal.
  double max_displacement = 0;
  double reference_bbox_diagonal = 0; ///< that diagonal
  /// Faces with an incircle within `S_isothermic_options::incircle_tolerance` after.
  std::size_t faces_with_incircle = 0;
  Least_squares_optimizer_report optimization; ///< what the optimizer did, with the energy history
  double seconds = 0; ///< wall-clock time

  /// Empty when the optimisation converged, or ended with every inner-quad residual at most
  /// 1e-4 and the mesh within 0.05 bounding-box diagonals of the reference; otherwise one
  /// sentence saying how far it got. A quad mesh far from a curvature-line net (of a scanned
  /// surface, say) cannot become S-isothermic near the surface, and the mesh alone does not
  /// show it.
  std::string warning() const
  {
    const double worst = std::max({after.planarity.max, after.incircle.max, after.touch.max});
    if(optimization.converged || (worst <= 1e-4 && max_distance_after <= 0.05)) return std::string();
    char text[320];
    std::snprintf(text, sizeof text,
                  "the S-isothermic optimisation stopped (%s) with inner-quad residuals up to %.1e, the mesh up to "
                  "%.2g bounding-box diagonals off the input: it found no S-isothermic mesh near the surface",
                  optimization.stop_reason.c_str(), worst, max_distance_after);
    return text;
  }
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Moves the vertices of the polygon mesh `pm` so that it becomes S-isothermic (paper
/// Sec. 5): planar quads (`Planarity_energy`), each with an incircle (`Incircle_energy`),
/// the incircles of neighbouring faces touching (`Touching_incircles_energy`), while
/// staying close to the reference triangle surface (`Closeness_energy`, its border
/// vertices on the reference's border curve).
///
/// The three S-isothermic terms are constraints; closeness and a displacement term
/// (`Displacement_energy`, which keeps vertices from sliding along the surface where
/// nothing asks them to) are soft: their weights decay over the Levenberg–Marquardt
/// iterations (`Least_squares_optimizer`), so that the early steps find an S-isothermic
/// mesh near the input and the last ones satisfy the conditions to
/// `constraint_tolerance`. Border vertices therefore end near the border curve, not on
/// it exactly: an S-isothermic mesh has about as many conditions as unknowns inside, and
/// its border is where its freedom lies. Triangles (at cones of index +1/2) take part
/// with their incircles; faces with more than four vertices are kept planar.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): the optimize stage, on a copy of the quad mesh
/// with the input triangle mesh as the reference and the pipeline's solver traits; then
/// `compute_incircles()` on the result, and `S_isothermic_report::warning()` among the
/// pipeline's warnings.
///
/// \tparam PolygonMesh a model of `FaceListGraph` and `EdgeListGraph` with a writable
///         vertex point map
/// \tparam TriangleMesh a model of `FaceListGraph` with triangle faces
/// \param pm the quad mesh, optimized in place
/// \param reference the surface to stay close to
/// \param options the weights of the terms, the iteration and the user's further energies
/// \param np_pm optional `vertex_point_map`, `vertex_index_map` and `geom_traits` of `pm`, and
///        `sparse_linear_solver`, a model of `SparseLinearAlgebraWithFactorTraits_d` for the
///        normal equations (<b>%Default:</b> `Default_sparse_cholesky_solver_traits`)
/// \param np_reference optional `vertex_point_map` of `reference`
template <class PolygonMesh, class TriangleMesh, class NamedParameters1 = parameters::Default_named_parameters,
          class NamedParameters2 = parameters::Default_named_parameters>
S_isothermic_report optimize_s_isothermic(PolygonMesh& pm, const TriangleMesh& reference,
                                          const S_isothermic_options& options = S_isothermic_options(),
                                          const NamedParameters1& np_pm = parameters::default_values(),
                                          const NamedParameters2& np_reference = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Traits = typename GetGeomTraits<PolygonMesh, NamedParameters1>::type;
  using Point = typename boost::property_traits<
    typename GetVertexPointMap<PolygonMesh, NamedParameters1>::type>::value_type;
  const internal::Stopwatch watch;
  const auto vpm = choose_parameter(get_parameter(np_pm, internal_np::vertex_point), get_property_map(vertex_point, pm));
  const auto vim = CGAL::get_initialized_vertex_index_map(pm, np_pm);
  const auto rpm = choose_parameter(get_parameter(np_reference, internal_np::vertex_point),
                                    get_const_property_map(vertex_point, reference));

  S_isothermic_report report;
  report.vertices = std::size_t(num_vertices(pm));
  for(auto f : faces(pm))
  {
    ++report.faces;
    if(internal::face_size(f, pm) == 4) ++report.quads;
  }
  if(report.faces == 0) throw std::invalid_argument("optimize_s_isothermic: the mesh has no face");
  {
    std::vector<char> seen(report.vertices, 0);
    for(auto v : vertices(pm))
    {
      const std::size_t i = std::size_t(get(vim, v));
      if(i >= report.vertices || seen[i])
        throw std::invalid_argument("optimize_s_isothermic: the vertex indices are not 0 to n-1 (a Surface_mesh with "
                                    "removed elements needs collect_garbage() first)");
      seen[i] = 1;
    }
  }

  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for(auto v : vertices(reference))
  {
    const auto& p = get(rpm, v);
    const double c[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    for(int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
  }
  report.reference_bbox_diagonal = std::sqrt(CGAL::square(hi[0] - lo[0]) + CGAL::square(hi[1] - lo[1]) +
                                             CGAL::square(hi[2] - lo[2]));
  if(!(report.reference_bbox_diagonal > 0))
    throw std::invalid_argument("optimize_s_isothermic: the reference surface has no extent");

  const auto np_positions = parameters::vertex_point_map(vpm).vertex_index_map(vim);
  const Closeness_energy<Traits> closeness(pm, reference, options.boundary_curve_distance, np_positions, np_reference);
  report.vertices_on_boundary_curve = closeness.number_of_vertices_on_boundary_curve();

  Eigen::VectorXd x(Eigen::Index(3 * report.vertices));
  for(auto v : vertices(pm))
  {
    const auto& p = get(vpm, v);
    const Eigen::Index i = Eigen::Index(get(vim, v));
    x[3 * i] = CGAL::to_double(p.x());
    x[3 * i + 1] = CGAL::to_double(p.y());
    x[3 * i + 2] = CGAL::to_double(p.z());
  }
  auto max_distance = [&](const Eigen::VectorXd& y) {
    double d = 0;
    for(Eigen::Index i = 0; i < y.size() / 3; ++i)
      d = std::max(d, closeness.distance_to_surface(typename Traits::Point_3(y[3 * i], y[3 * i + 1], y[3 * i + 2])));
    return d / report.reference_bbox_diagonal;
  };
  report.before = measure_s_isothermic_residuals(pm, np_positions);
  report.inner_quads = report.before.inner_quads;
  report.max_distance_before = max_distance(x);

  Energy_sum sum;
  sum.add(Planarity_energy(pm, options.planarity_measure, np_positions), options.planarity_weight,
          Term_role::constraint, "planarity");
  sum.add(Incircle_energy(pm, np_positions, options.incircle_faces), options.incircle_weight, Term_role::constraint,
          "incircle");
  sum.add(Touching_incircles_energy(pm, np_positions, options.incircle_faces), options.touch_weight,
          Term_role::constraint, "touch");
  sum.add(closeness, options.closeness_weight, Term_role::soft, "closeness");
  if(options.displacement_weight > 0)
    sum.add(Displacement_energy(pm, np_positions), options.displacement_weight, Term_role::soft, "displacement");
  if(options.fairness_weight > 0)
    sum.add(Fairness_energy(pm, np_positions), options.fairness_weight, Term_role::soft, "fairness");
  sum.append(options.additional_energies);

  Least_squares_optimizer_options lm;
  lm.method = sum.has_only_least_squares_terms() ? Least_squares_optimizer_options::Method::levenberg_marquardt
                                                 : Least_squares_optimizer_options::Method::lbfgs;
  lm.max_iterations = options.max_iterations;
  lm.constraint_tolerance = options.constraint_tolerance;
  lm.soft_weight_decay = options.closeness_decay;
  lm.soft_weight_floor = options.closeness_floor;
  lm.variable_block_size = 3;
  lm.variable_scale = internal::mean_edge_length(pm, vpm);
  using Solver_traits = typename GetSolver<NamedParameters1, Default_sparse_cholesky_solver_traits>::type;
  Least_squares_optimizer<Solver_traits> optimizer(
    lm, choose_parameter<Solver_traits>(get_parameter(np_pm, internal_np::sparse_linear_solver)));
  const Eigen::VectorXd x_before = x;
  report.optimization = optimizer(sum, x);
  for(Eigen::Index i = 0; i < x.size() / 3; ++i)
    report.max_displacement = std::max(report.max_displacement, (x.segment<3>(3 * i) - x_before.segment<3>(3 * i)).norm());
  report.max_displacement /= report.reference_bbox_diagonal;

  for(auto v : vertices(pm))
  {
    const Eigen::Index i = Eigen::Index(get(vim, v));
    put(vpm, v, Point(x[3 * i], x[3 * i + 1], x[3 * i + 2]));
  }
  report.after = measure_s_isothermic_residuals(pm, np_positions);
  report.max_distance_after = max_distance(x);
  report.faces_with_incircle = compute_incircles(pm, options.incircle_tolerance, np_positions).size();
  report.seconds = watch.seconds();
  return report;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_OPTIMIZE_S_ISOTHERMIC_H
