// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>

#include <CGAL/assertions.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Weights of the distortion that the seamless correction minimises. The correction is a
/// map from the input layout to the output one; per triangle its Jacobian splits into a
/// conformal distortion (the anti-conformal part, weight 1), a rotation, and a change of
/// scale. A rotation turns the parameter lines against the curvature lines, i.e. adds to the
/// modulus \f$Q\f$ directly, hence its large weight; a change of scale only changes the size
/// of the quads. Much larger rotation weights make the system stiff.
struct Seamless_layout_parameters
{
  double rotation_weight = 100.0; ///< weight of the rotation of a triangle
  double scale_weight = 0.1;      ///< weight of its change of scale
  /// The cones are put on the combination of admissible half-integer points (four
  /// candidates per cone) of least energy when there are at most this many combinations,
  /// else greedily, the cone nearest to an admissible point first.
  std::size_t max_rounding_combinations = 4096;
  /// At most this many re-solves with larger weights on the triangles the correction folds.
  std::size_t max_unfolding_rounds = 8;
  /// At most this many sweeps of the local untangling of the folds left after them: a vertex
  /// of a folded triangle off the boundary and the cones moves into the kernel of its star,
  /// or towards the centroid of its neighbours when that folds fewer of its triangles.
  std::size_t max_untangling_sweeps = 50;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `make_seamless()` did. Lengths are in grid units (grid lines at integers).
struct Seamless_layout_report
{
  std::size_t seam_edges = 0;   ///< interior edges of the cut graph
  std::size_t transitions = 0;  ///< distinct transition maps (one per chain of the cut graph)
  std::size_t cones = 0;        ///< cones placed on half-integer points
  std::size_t rounded_translations = 0; ///< transitions rounded on their own (not implied by the cones)
  /// Largest seam defect before and after: over every cut edge and both its endpoints, the
  /// distance between the coordinates of one side and the image of the other side under the
  /// nearest map "rotation by a multiple of pi/2, then an integer translation".
  double max_seam_defect_before = 0;
  double max_seam_defect = 0; ///< the seam defect after the correction: round-off
  double max_rotation_defect_before = 0; ///< largest deviation of a transition's rotation from k pi/2 (radians)
  double max_cone_offset = 0;   ///< largest distance of a cone from its half-integer point after the correction
  /// Largest change of direction of a boundary edge (radians): they are kept fixed.
  double max_boundary_direction_change = 0;
  /// false: the boundary rows, nearly dependent, were met only up to the penalty of the
  /// solver, see `max_boundary_direction_change`
  bool boundary_directions_exact = true;
  double max_displacement = 0;  ///< largest move of a corner
  /// Conformal distortion added, the modulus of the Beltrami coefficient
  /// \f$|\mu| = (\sigma_1-\sigma_2)/(\sigma_1+\sigma_2)\f$ of the correction per triangle:
  /// area-weighted mean and max.
  double mean_conformal_distortion = 0;
  double max_conformal_distortion = 0; ///< the largest \f$|\mu|\f$ of a triangle
  double max_rotation = 0;      ///< largest rotation of a triangle by the correction (radians)
  double min_scale = 1; ///< the smallest scale change of a triangle
  double max_scale = 1; ///< the largest scale change of a triangle
  std::size_t flipped_triangles_before = 0; ///< triangles of non-positive area before the correction
  std::size_t flipped_triangles = 0;        ///< the same after
  /// Of those, the ones a grid line meets. The others lie inside one grid cell each, where the
  /// quad mesh does not depend on their shape; the quad extraction needs this one to be 0.
  std::size_t flipped_triangles_meeting_grid_lines = 0;
  /// Re-solves with larger weights on folded triangles (see `Seamless_layout_parameters`).
  std::size_t unfolding_rounds = 0;
  std::size_t untangled_vertices = 0; ///< moves of the local untangling of the folds left
  double seconds = 0; ///< wall-clock time
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Thrown by `make_seamless()` and `refit_log_scale()` when their linear algebra fails: a
/// factorization or a solve of the solver traits fails, or the rounded integer constraints
/// are inconsistent (the grid would stay discontinuous across the cut).
struct Seamless_layout_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

// The correction itself, which fills and throws the types above.
#include <CGAL/Quasiisothermic_layout/internal/seamless_correction.h>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Makes a layout with cones seamless on the integer grid (the paper's "rectification"):
/// across every cut edge the texture coordinates of the two sides then differ by a rotation
/// by a multiple of \f$\pi/2\f$ (\f$\pi\f$ for the cones of a curvature line field) and an
/// integer translation, so the integer grid lines continue across the cut and the quad
/// mesh closes up. Every cone of odd curvature then sits on a half-integer point, chosen for
/// clean faces: a \f$+\pi\f$ cone at the midpoint of a grid edge (\f$2c\f$ of odd coordinate
/// sum), where the quad mesh gets a triangle; a \f$-\pi\f$ cone at a cell centre or a grid vertex
/// (\f$2c\f$ of even sum), a hexagon or a valence-6 vertex.
///
/// Method. The unknowns are the coordinates of the wedges of the cut mesh (the fans of
/// corners between cut edges) and one translation per chain of the cut graph; the energy is
/// the distortion of the correction relative to the input triangles
/// (`Seamless_layout_parameters`), a sparse quadratic form. The transitions, with the
/// rotations of the input rounded to multiples of \f$\pi/2\f$, are substituted: around every
/// vertex each wedge is the image of the vertex's first wedge under the transitions crossed,
/// so the remaining unknowns are one point per vertex and the translations (one point stays
/// fixed: the gauge). What stays linear is few rows: the crossings that close up around
/// cones and branchings of the cut graph, and every boundary edge kept at the direction it
/// has in the input (for a `Quasiisothermic_parameterization`, its \f$\alpha\f$). These are
/// solved by the method of multipliers on one sparse factorisation of \f$H + \rho C^T C\f$
/// (with the default solver traits CHOLMOD's supernodal Cholesky, ordered by nested
/// dissection, when available), each step refining against the exact system, to round-off
/// in both the stationarity and the rows; dependent rows (a straight boundary between two
/// cut ends) need no special case. Fixing a set of unknowns to integer values then costs a small dense
/// Schur complement from the responses of the system to them, the cones' computed in the
/// same block solve as the minimiser, and a free translation of the whole layout is solved
/// with it: the cones go to the combination of admissible points (the four nearest to each)
/// of least added energy, or greedily when there are too many combinations; then the
/// translations the cones do not determine are rounded the same way. The transitions hold
/// exactly by construction: the seam defect is round-off.
///
/// Folds. A triangle folded in the input (a sliver the conformal map turned over) is fitted
/// to its mirror image across its longest side. Where the correction folds triangles, their
/// weights grow tenfold and it is solved again (`Seamless_layout_parameters::max_unfolding_rounds`,
/// the weights bounded so that the system keeps the accuracy the rounding needs); the folds
/// left are untangled locally, vertices moving into the kernel of their star
/// (`Seamless_layout_parameters::max_untangling_sweeps`). `Seamless_layout_report::flipped_triangles`
/// counts what stays folded, and `Seamless_layout_report::flipped_triangles_meeting_grid_lines`
/// what of it the quad extraction cannot take.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): when the parameterization has cuts, with the
/// cones it was made with and the pipeline's solver traits; then `refit_log_scale()`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` (triangles)
/// \tparam HalfedgeUVMap a read-write property map from halfedges to a 2D point type
///         constructible from two `double`: the corner of `target(h)` in `face(h)`, in grid
///         units; the corners of one wedge must agree
/// \tparam EdgeSeamMap a readable property map from edges to `bool`: the cut graph
/// \tparam NamedParameters optional `sparse_linear_solver`: a model of
///         `SparseLinearAlgebraWithFactorTraits_d` for the symmetric positive definite system
///         of the correction. <b>%Default:</b> `Default_sparse_cholesky_solver_traits`. The
///         package's models select their factorization and apply it to the lower triangle
///         (`Cholmod_supernodal_solver_traits` with an ordering of the 2x2 blocks of the
///         system, solving several right sides at once); any other model is used through its
///         `Matrix`, `factor()` and `linear_solver()`, one right side at a time.
///
/// \param tm the mesh
/// \param uv the layout, corrected in place
/// \param seam the cut graph (`true` on its edges)
/// \param cones the cones of the layout (interior vertices on the cut graph)
/// \param settings the weights of the distortion, the limits of the rounding and of the
///        unfolding
/// \param np optional `sparse_linear_solver`
///
/// \pre `is_triangle_mesh(tm)`; the cones are distinct vertices of `tm`
///
/// \throws std::invalid_argument when the corner coordinates do not match the cut graph, a
///         cone is on the boundary or not on the cut graph, or a transition is not a rotation
///         by a multiple of pi/2; `Seamless_layout_error` when the system cannot be solved or
///         the rounded integer constraints are inconsistent. `uv` is unchanged then.
template <class TriangleMesh, class HalfedgeUVMap, class EdgeSeamMap,
          class NamedParameters = parameters::Default_named_parameters>
Seamless_layout_report
make_seamless(const TriangleMesh& tm, HalfedgeUVMap uv, EdgeSeamMap seam,
              const std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
              const Seamless_layout_parameters& settings = Seamless_layout_parameters(),
              const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Solver_traits = typename GetSolver<NamedParameters, Default_sparse_cholesky_solver_traits>::type;
  CGAL_precondition(is_triangle_mesh(tm));
  const internal::Stopwatch watch;
  const Solver_traits traits = choose_parameter<Solver_traits>(get_parameter(np, internal_np::sparse_linear_solver));
  internal::Seamless_correction<TriangleMesh, HalfedgeUVMap, EdgeSeamMap, Solver_traits> correction(tm, uv, seam, settings,
                                                                                                    traits);
  Seamless_layout_report report = correction(cones);
  report.seconds = watch.seconds();
  return report;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Fits log scale factors to a layout: the \f$u\f$ that satisfy
/// \f$|uv_i - uv_j| = e^{(u_i+u_j)/2}\,l_{ij}\f$ in least squares over the edges, i.e.
/// \f$u_i + u_j = 2\log(|uv_i - uv_j| / l_{ij})\f$, with \f$l_{ij}\f$ the edge lengths of
/// the mesh. After `make_seamless()` they describe the corrected layout, e.g. for the
/// projective lifting of `extract_quad_mesh()`; on the layout of a discrete conformal map
/// (where the relation holds on every edge) they are its log scale factors.
///
/// The normal matrix sums \f$\left(\begin{smallmatrix}1&1\\1&1\end{smallmatrix}\right)\f$
/// over the edges: the signless Laplacian of the edge graph, positive definite as a
/// triangle mesh is not bipartite, and well conditioned, as every vertex lies on triangles
/// (odd cycles) of its own. It is solved by conjugate gradients from the values in
/// `log_scale` (a correction changes them little), and by a factorization with the solver
/// traits should they not converge. Edges of zero length in the layout or on the surface
/// are left out.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): after `make_seamless()`, so that the
/// projective lifting of `extract_quad_mesh()` reads log scale factors of the corrected layout.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`
/// \tparam HalfedgeUVMap a readable property map from halfedges to a 2D point type: for every
///         non-border halfedge `h`, the corner of `target(h)` in `face(h)`
/// \tparam VertexLogScaleMap a read-write property map from vertices to `double`: the start
///         values in, the fitted \f$u\f$ out
/// \tparam NamedParameters optional `vertex_point_map`; optional `sparse_linear_solver`, a
///         model of `SparseLinearAlgebraWithFactorTraits_d` (<b>%Default:</b>
///         `Default_sparse_cholesky_solver_traits`)
///
/// \returns the root mean square of the residuals \f$u_i + u_j - 2\log(|uv_i - uv_j| / l_{ij})\f$
///          over the edges, 0 when no edge has a length
///
/// \throws Seamless_layout_error when the system cannot be solved; `log_scale` is unchanged then
template <class TriangleMesh, class HalfedgeUVMap, class VertexLogScaleMap,
          class NamedParameters = parameters::Default_named_parameters>
double refit_log_scale(const TriangleMesh& tm, HalfedgeUVMap uv, VertexLogScaleMap log_scale,
                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Solver_traits = typename GetSolver<NamedParameters, Default_sparse_cholesky_solver_traits>::type;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);

  // One equation u_i + u_j = 2 log(|uv edge| / |surface edge|) per edge.
  const int n = static_cast<int>(num_vertices(tm));
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  struct Equation
  {
    int i, j;
    double right_side;
  };
  std::vector<Equation> equations;
  for(auto e : edges(tm))
  {
    auto h = halfedge(e, tm);
    if(is_border(h, tm)) h = opposite(h, tm);
    const auto &p = get(uv, prev(h, tm)), &q = get(uv, h);
    const double flat =
      std::hypot(CGAL::to_double(q.x()) - CGAL::to_double(p.x()), CGAL::to_double(q.y()) - CGAL::to_double(p.y()));
    const double surface =
      std::sqrt(CGAL::to_double(CGAL::squared_distance(get(vpm, source(h, tm)), get(vpm, target(h, tm)))));
    if(!(flat > 0) || !(surface > 0)) continue;
    const int i = int(get(vim, source(h, tm))), j = int(get(vim, target(h, tm)));
    const double right_side = 2 * std::log(flat / surface);
    equations.push_back({i, j, right_side});
    for(int a : {i, j})
    {
      b[a] += right_side;
      for(int c : {i, j}) triplets.emplace_back(a, c, 1.0);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets.begin(), triplets.end());

  Eigen::VectorXd u(n);
  for(auto v : vertices(tm)) u[int(get(vim, v))] = CGAL::to_double(get(log_scale, v));
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-13);
  cg.setMaxIterations(std::max(200, n / 100));
  cg.compute(A);
  if(cg.info() == Eigen::Success) u = cg.solveWithGuess(b, u);
  if(cg.info() != Eigen::Success || !u.allFinite())
  {
    Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
    lower.makeCompressed();
    internal::Solver_traits_factorization<Solver_traits> factorization(
      choose_parameter<Solver_traits>(get_parameter(np, internal_np::sparse_linear_solver)));
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 1);
    if(!factorization.factorize(internal::Lower_triangle(n, n, lower.nonZeros(), lower.outerIndexPtr(),
                                                         lower.innerIndexPtr(), lower.valuePtr())) ||
       !factorization.solve_add(b, x) || !x.allFinite())
      throw Seamless_layout_error("the log scale of the layout cannot be fitted");
    u = x.col(0);
  }
  double sum = 0;
  for(const Equation& q : equations)
  {
    const double r = u[q.i] + u[q.j] - q.right_side;
    sum += r * r;
  }
  for(auto v : vertices(tm)) put(log_scale, v, u[int(get(vim, v))]);
  return equations.empty() ? 0 : std::sqrt(sum / double(equations.size()));
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H
