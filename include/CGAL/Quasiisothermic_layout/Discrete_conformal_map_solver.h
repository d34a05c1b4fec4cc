// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H

#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <CGAL/Default.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Thrown when a conformal solve cannot reach its tolerance: inconsistent target angles,
/// no flat metric with these angles, or a failed factorization. The message says which,
/// with the iteration count and the angle error reached.
struct Conformal_map_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What a conformal solve did; every model of `ConformalSolver` returns it.
struct Conformal_solve_report
{
  std::size_t iterations = 0;          ///< Newton steps taken
  /// max over vertices of |target - angle sum| at the end (radians), against the targets
  /// made consistent with Gauss-Bonnet (see `gauss_bonnet_residual`)
  double max_angle_error = 0;
  double initial_max_angle_error = 0;  ///< the same at the initial guess
  std::size_t factorizations = 0;      ///< numeric factorizations of the Hessian
  std::size_t symbolic_analyses = 0;   ///< symbolic analyses (orderings) of its pattern
  /// Back-substitutions with a factorization: the preconditioned conjugate gradient
  /// iterations that compute the Newton steps (iterative refinement included).
  std::size_t linear_solver_iterations = 0;
  /// Newton steps computed with the factorization of an earlier step's Hessian as the
  /// preconditioner, without a new factorization.
  std::size_t steps_with_earlier_factorization = 0;
  std::size_t line_search_halvings = 0;///< step halvings of the line search, over all steps
  std::size_t degenerate_triangles = 0;///< triangles that violate the triangle inequality at the end
  /// Set by `Quasiisothermic_parameterization`: the degenerate triangles of the solve on the
  /// input connectivity, and the Ptolemy flips of the intrinsic Delaunay solve that then
  /// replaced it (0 when the input connectivity sufficed).
  std::size_t degenerate_triangles_without_flips = 0;
  std::size_t intrinsic_flips = 0;                   ///< see `degenerate_triangles_without_flips`
  /// \f$\sum_i \Theta_i - \pi |F|\f$ of the given targets, accurately summed with \f$\pi\f$
  /// rounded to double, the angle sum of a triangle as the solver computes it (radians). A
  /// flat metric exists only when it vanishes; the solver subtracts it, spread evenly, from
  /// the targets.
  double gauss_bonnet_residual = 0;
  /// True when the solve stopped above `angle_tolerance()` because the angle error no
  /// longer decreased while the error of every vertex was within 4 times the round-off
  /// bound of its angle sum (or within the tolerance).
  bool stopped_at_round_off = false;
  /// The largest round-off bound of an angle sum at the end (radians), when the solve
  /// stopped at round-off (0 otherwise).
  double angle_error_bound = 0;
  double energy = 0;                   ///< the convex energy at the end
  double seconds = 0;                  ///< wall-clock time of the solve
  double factorization_seconds = 0;    ///< of which assembling and factorizing the Hessian
  double energy_seconds = 0;           ///< of which evaluating the energy, its gradient and weights
  std::string solver;                  ///< a short name of the method and its linear algebra
};

namespace internal {

// Whether a sparse matrix type exposes its Eigen matrix, so that the values of a fixed
// sparsity pattern can be written in place (CGAL::Eigen_sparse_matrix does).
template <class M, class = void> struct Has_eigen_sparse_storage : std::false_type {};
template <class M>
struct Has_eigen_sparse_storage<M, std::void_t<decltype(std::declval<M&>().eigen_object().valuePtr()),
                                               decltype(std::declval<M&>().eigen_object().innerIndexPtr())>>
  : std::true_type {};

// The accurately summed sum_i theta_i - pi * faces, with pi rounded to double as the
// solver's triangles add up to it (Neumaier's compensated summation; pi * faces as an
// exact two-term product).
inline double gauss_bonnet_residual(const std::vector<double>& theta, std::size_t faces)
{
  const double pi = internal::pi;
  double sum = 0, compensation = 0;
  auto add = [&](double v) {
    const double t = sum + v;
    compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  };
  for(double t : theta) add(t);
  const double product = pi * double(faces);
  add(-product);
  add(-std::fma(pi, double(faces), -product));
  return sum + compensation;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The discrete conformal map of Springborn, Schr&ouml;der and Pinkall (2008): finds log
/// scale factors \f$u\f$ per vertex such that the metric with edge lengths
/// \f$\tilde l_{ij} = e^{(u_i+u_j)/2} l_{ij}\f$ has a prescribed angle sum \f$\Theta_i\f$ at
/// every vertex.
///
/// It minimises the convex energy of SSP 2008 (whose gradient is
/// \f$\Theta_i - \sum\f$ angles at \f$i\f$, whose Hessian is the cotangent Laplacian of the new
/// metric) by Newton's method with a backtracking line search on the energy itself, which
/// involves Milnor's Lobachevsky function. Triangles that violate the triangle inequality
/// during the iteration get the angles \f$(\pi, 0, 0)\f$, which keeps the energy convex and
/// \f$C^1\f$. With every angle prescribed the energy is invariant under \f$u \mapsto u + c\f$;
/// the solver keeps the \f$u\f$ of one vertex at its initial value and factorizes the
/// reduced, positive definite Hessian. Its sparsity pattern is the same in every step, so a
/// solver traits model that keeps the symbolic analysis (`Sparse_cholesky_solver_traits`)
/// orders it once; when the traits' matrix is a `CGAL::Eigen_sparse_matrix`, the solver
/// assembles it once and then only rewrites its values.
///
/// Each Newton step \f$H s = -\nabla E\f$ is solved by conjugate gradients preconditioned with
/// a Cholesky factorization: first with the factorization of an earlier step's Hessian
/// (a few back-substitutions cost much less than a factorization, and near the solution
/// the Hessian changes little), and when that does not converge within a few iterations,
/// with a new factorization of the current Hessian. With the current factorization the
/// iterations are an iterative refinement of the step against the assembled Hessian. The
/// residual of a step becomes the next angle error (at the vertex of fixed \f$u\f$, minus the
/// sum of the residual), so the steps are solved until both are at most
/// \f$\max(\min(10^{-2}, \epsilon_k)\,\epsilon_k,\ \tau/10)\f$, with \f$\epsilon_k\f$ the
/// current angle error and \f$\tau\f$ the tolerance: the convergence stays quadratic.
///
/// The targets must satisfy Gauss-Bonnet; their residual (of the order of the round-off of
/// \f$\pi\f$ times the number of triangles) is subtracted from the targets, spread evenly,
/// because an inconsistent remainder would otherwise collect at the vertex of fixed \f$u\f$.
///
/// The iteration stops when the largest angle error is at most `angle_tolerance()`. When the
/// tolerance lies below what double precision can resolve on the mesh (large meshes, or
/// triangles so thin that their cotangents amplify the round-off of the lengths), the solve
/// also stops once the error no longer decreases while it is within a bound of the
/// round-off of the angle sums at the current scale factors; the report says so
/// (`Conformal_solve_report::stopped_at_round_off`, `angle_error_bound`).
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` whose faces are triangles
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d` for symmetric
///         positive definite matrices. <b>%Default:</b> `Default_sparse_cholesky_solver_traits`
///         (CHOLMOD's supernodal Cholesky when `CGAL_QISO_USE_CHOLMOD` is defined, Eigen's
///         `SimplicialLDLT` otherwise, both keeping the symbolic analysis).
///         `CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<...>>` works too, but redoes the
///         ordering in every factorization.
///
/// \cgalModels `ConformalSolver`
template <class TriangleMesh, class SolverTraits = CGAL::Default>
class Discrete_conformal_map_solver
{
public:
  /// The linear algebra: `SolverTraits`, or `Default_sparse_cholesky_solver_traits`.
  using Solver_traits = typename CGAL::Default::Get<SolverTraits, Default_sparse_cholesky_solver_traits>::type;
  /// The vertex type of the mesh.
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;

  /// \param angle_tolerance stop when every angle sum is within this of its target (radians)
  /// \param max_iterations give up (throw) after this many Newton steps
  /// \param traits the linear algebra
  explicit Discrete_conformal_map_solver(double angle_tolerance = 1e-10, std::size_t max_iterations = 50,
                                         Solver_traits traits = Solver_traits())
    : tolerance_(angle_tolerance), max_iterations_(max_iterations), traits_(std::move(traits))
  {}

  /// The largest angle sum error at which the solve stops (radians).
  double angle_tolerance() const { return tolerance_; }
  /// The largest number of Newton steps.
  std::size_t max_iterations() const { return max_iterations_; }
  /// The linear algebra, for example to read its counters. The intrinsic Delaunay solve of
  /// `Quasiisothermic_parameterization` factorizes with it too.
  Solver_traits& solver_traits() { return traits_; }

  /// The largest number of preconditioned conjugate gradient iterations with the
  /// factorization of an earlier step before the solver factorizes the current Hessian
  /// (it also does so as soon as the rate of convergence observed so far would need more).
  /// A back-substitution costs a few percent of a factorization of a mesh Laplacian.
  /// 0 factorizes the Hessian in every Newton step. <b>%Default:</b> 20.
  std::size_t max_iterations_with_earlier_factorization() const { return max_reuse_iterations_; }
  /// Sets `max_iterations_with_earlier_factorization()`.
  void set_max_iterations_with_earlier_factorization(std::size_t k) { max_reuse_iterations_ = k; }

  /// A short description for reports: the method and the linear algebra.
  std::string name() const
  {
    return "SSP 2008 Newton, " + internal::Solver_traits_name<Solver_traits>::get();
  }

  /// Solves for the log scale factors.
  ///
  /// \tparam EdgeLengthMap a readable property map from edges to `double`: the original lengths
  /// \tparam VertexAngleMap a readable property map from vertices to `double`: the target angle sums
  /// \tparam VertexLogScaleMap a read-write property map from vertices to `double`: read as
  ///         the initial guess, written with the solution
  ///
  /// The targets must satisfy Gauss-Bonnet, \f$\sum_i \Theta_i = \pi |F|\f$ (equivalently
  /// \f$\sum_{interior}(2\pi-\Theta_i) + \sum_{boundary}(\pi-\Theta_j) = 2\pi\chi\f$).
  ///
  /// \throws Conformal_map_error when the targets violate Gauss-Bonnet, a factorization
  ///         fails, or the tolerance is not reached within `max_iterations()` steps.
  template <class EdgeLengthMap, class VertexAngleMap, class VertexLogScaleMap>
  Conformal_solve_report solve(const TriangleMesh& tm, EdgeLengthMap lengths, VertexAngleMap target_angle_sums,
                               VertexLogScaleMap log_scale)
  {
    // Of the index, the solve keeps the faces and the vertices: the rest is released before
    // the factorizations.
    std::vector<std::array<int, 3>> corner_vertex, side_edge;
    std::vector<vertex_descriptor> vertex_handles;
    std::vector<double> log_length, target, u;
    {
      internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm);
      internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh);
      log_length.resize(mesh.number_of_edges());
      for(std::size_t e = 0; e < log_length.size(); ++e)
      {
        const double l = get(lengths, handles.edge_handles[e]);
        if(!(l > 0) || !std::isfinite(l))
          throw Conformal_map_error("edge " + std::to_string(e) + " has length " + std::to_string(l) +
                                    "; the conformal map needs positive lengths");
        log_length[e] = std::log(l);
      }
      target.resize(mesh.number_of_vertices());
      u.resize(mesh.number_of_vertices());
      for(std::size_t i = 0; i < target.size(); ++i)
      {
        target[i] = get(target_angle_sums, handles.vertex_handles[i]);
        u[i] = get(log_scale, handles.vertex_handles[i]);
      }
      corner_vertex = std::move(mesh.corner_vertex);
      side_edge = std::move(mesh.side_edge);
      vertex_handles = std::move(handles.vertex_handles);
    }
    const Conformal_solve_report report =
      solve_on_sides(corner_vertex, side_edge, std::move(log_length), std::move(target), u);
    for(std::size_t i = 0; i < u.size(); ++i) put(log_scale, vertex_handles[i], u[i]);
    return report;
  }

  /// The same over arrays: `corner_vertex[f][k]` is corner `k` of face `f`,
  /// `opposite_edge[f][k]` the edge opposite it, `log_length[e]` the log of the length of
  /// edge `e`, `target[i]` the angle sum at vertex `i`; `u` is the initial guess and the result.
  Conformal_solve_report solve(const std::vector<std::array<int, 3>>& corner_vertex,
                               const std::vector<std::array<int, 3>>& opposite_edge, std::vector<double> log_length,
                               std::vector<double> target, std::vector<double>& u)
  {
    std::vector<std::array<int, 3>> side_edge(opposite_edge.size());
    for(std::size_t f = 0; f < side_edge.size(); ++f)
      for(std::size_t k = 0; k < 3; ++k) side_edge[f][k] = opposite_edge[f][(k + 1) % 3];
    return solve_on_sides(corner_vertex, side_edge, std::move(log_length), std::move(target), u);
  }

private:
  using Matrix = typename Solver_traits::Matrix;
  using Vector = typename Solver_traits::Vector;
  using NT = typename Solver_traits::NT;

  // The solve on the arrays of an `internal::Indexed_triangle_mesh`: `side_edge[f][k]` is
  // the edge from corner k + 2 to corner k.
  Conformal_solve_report solve_on_sides(const std::vector<std::array<int, 3>>& corner_vertex,
                                        const std::vector<std::array<int, 3>>& side_edge, std::vector<double> log_length,
                                        std::vector<double> target, std::vector<double>& u)
  {
    const internal::Stopwatch watch;
    const double pi = internal::pi;
    const std::size_t n = target.size(), faces = corner_vertex.size();
    Conformal_solve_report report;
    report.solver = name();
    if(n < 3 || faces == 0) throw Conformal_map_error("the conformal map needs at least one triangle");

    report.gauss_bonnet_residual = internal::gauss_bonnet_residual(target, faces);
    if(!(std::abs(report.gauss_bonnet_residual) <= 1e-9 * (1 + double(faces))))
    {
      double target_sum = 0;
      for(double t : target) target_sum += t;
      std::ostringstream s;
      s << "the target angle sums violate Gauss-Bonnet: they add up to " << target_sum / pi << " pi, the "
        << faces << " triangles need " << faces << " pi";
      throw Conformal_map_error(s.str());
    }

    // Edges as vertex pairs, for the Hessian.
    Newton_system system;
    system.n = n;
    system.gauge = int(n) - 1; // keeps its u; unknown j < gauge is vertex j, j >= gauge is j + 1
    system.edge_vertices.assign(log_length.size(), {-1, -1});
    for(std::size_t f = 0; f < faces; ++f)
      for(int k = 0; k < 3; ++k)
        system.edge_vertices[side_edge[f][k]] = {corner_vertex[f][(k + 2) % 3], corner_vertex[f][k]};

    internal::Conformal_energy energy(corner_vertex, side_edge, std::move(log_length), std::move(target));
    energy.set_target_correction(report.gauss_bonnet_residual / double(n));

    internal::Conformal_evaluation current, trial;
    auto evaluate = [&](const std::vector<double>& at, internal::Conformal_evaluation& out) {
      const internal::Stopwatch step_watch;
      energy.evaluate(at, out, true);
      report.energy_seconds += step_watch.seconds();
    };
    evaluate(u, current);
    auto max_error = [](const internal::Conformal_evaluation& e) {
      double m = 0;
      for(double g : e.gradient) m = std::max(m, std::abs(g));
      return m;
    };
    report.initial_max_angle_error = max_error(current);
    double error = report.initial_max_angle_error;

    const std::size_t analyses_before = counted_analyses(), factorizations_before = counted_factorizations();
    std::size_t own_factorizations = 0;
    std::vector<double> candidate(n), rhs(n), direction(n);
    while(error > tolerance_)
    {
      if(report.iterations >= max_iterations_) fail(report, error, "did not converge");
      ++report.iterations;

      // The Newton step: (H + shift) s = -gradient over the unknowns (gauge entry 0).
      for(std::size_t i = 0; i < n; ++i) rhs[i] = int(i) == system.gauge ? 0.0 : -current.gradient[i];
      const double residual_target = std::max(std::min(1e-2, error) * error, 0.1 * tolerance_);
      bool solved = false;
      if(system.factorized && max_reuse_iterations_ > 0)
      {
        const Pcg_result r =
          system.conjugate_gradients(traits_, current.edge_weight, rhs, residual_target, max_reuse_iterations_, true,
                                     direction);
        report.linear_solver_iterations += r.iterations;
        solved = r.converged;
        if(solved) ++report.steps_with_earlier_factorization;
      }
      // A new factorization, with a growing diagonal shift should it fail.
      for(int attempt = 0; !solved; ++attempt)
      {
        const internal::Stopwatch factorization_watch;
        system.factorize(traits_, current.edge_weight, attempt, own_factorizations);
        report.factorization_seconds += factorization_watch.seconds();
        if(!system.factorized) fail(report, error, "the Hessian could not be factorized");
        const Pcg_result r =
          system.conjugate_gradients(traits_, current.edge_weight, rhs, residual_target, max_refinements, false, direction);
        report.linear_solver_iterations += r.iterations;
        solved = r.converged || r.iterations > 0; // unconverged: the best step the refinements reached
        attempt = system.attempt;
      }

      double slope = 0; // directional derivative of the energy along the step
      for(std::size_t i = 0; i < n; ++i) slope += current.gradient[i] * direction[i];
      if(!(slope < 0))
      {
        // Not a descent direction (round-off at convergence, or a bad factorization): fall
        // back to steepest descent, which the line search can always shorten.
        for(std::size_t i = 0; i < n; ++i) direction[i] = int(i) == system.gauge ? 0 : -current.gradient[i];
        slope = 0;
        for(std::size_t i = 0; i < n; ++i) slope -= direction[i] * direction[i];
      }

      // Backtracking (Armijo) on the energy. Near the minimum the decrease is below the
      // round-off of the energy sum; there the step is accepted if it lowers the error.
      double t = 1;
      bool accepted = false;
      for(int halving = 0; halving < 60; ++halving)
      {
        for(std::size_t i = 0; i < n; ++i) candidate[i] = u[i] + t * direction[i];
        evaluate(candidate, trial);
        const double decrease = trial.energy - current.energy;
        const double noise = 1e-13 * current.energy_magnitude;
        if(std::isfinite(trial.energy) &&
           (decrease <= 1e-4 * t * slope || (std::abs(decrease) <= noise && max_error(trial) < error)))
        {
          accepted = true;
          break;
        }
        t *= 0.5;
        ++report.line_search_halvings;
        // Within the round-off of the energy, halving further cannot help.
        if(std::abs(decrease) <= noise && halving == 2 && at_round_off(energy, u, current.gradient, report)) break;
      }
      if(report.stopped_at_round_off) break;
      if(!accepted)
      {
        if(at_round_off(energy, u, current.gradient, report)) break;
        fail(report, error, "the line search found no decrease of the energy");
      }
      u.swap(candidate);
      std::swap(current, trial);
      const double previous = error;
      error = max_error(current);
      // Stalled: no longer (at least linearly) converging, near the round-off of the angles.
      if(error > tolerance_ && error > 0.5 * previous && at_round_off(energy, u, current.gradient, report)) break;
    }

    if(!report.stopped_at_round_off) report.angle_error_bound = 0;
    report.max_angle_error = error;
    report.energy = current.energy;
    report.degenerate_triangles = current.degenerate_triangles;
    if constexpr(internal::Has_factorization_counters<Solver_traits>::value)
    {
      report.symbolic_analyses = counted_analyses() - analyses_before;
      report.factorizations = counted_factorizations() - factorizations_before;
    }
    else
    {
      report.symbolic_analyses = own_factorizations; // the traits recompute everything
      report.factorizations = own_factorizations;
    }
    report.seconds = watch.seconds();
    return report;
  }

  // Iterations of refinement with the current factorization.
  static constexpr std::size_t max_refinements = 20;
  // Stop at round-off when the error is within this multiple of the round-off bound.
  static constexpr double round_off_margin = 4;

  struct Pcg_result
  {
    bool converged = false;
    std::size_t iterations = 0; // back-substitutions
  };

  // The reduced Hessian (+ shift on the diagonal) of one Newton step, its factorization, and
  // the preconditioned conjugate gradients on it. Vectors are over all n vertices, with 0
  // at the gauge vertex.
  struct Newton_system
  {
    std::size_t n = 0;
    int gauge = 0;
    std::vector<std::array<int, 2>> edge_vertices;
    double shift = 0;        // of the factorization in use; the products use it too
    int attempt = 0;         // of the factorization in use
    bool factorized = false; // a factorization is in use

    // The matrix of a traits with Eigen storage, assembled once; then only its values change.
    std::unique_ptr<Matrix> matrix;
    std::vector<std::array<std::ptrdiff_t, 2>> edge_slot; // positions of (a,b) and (b,a) in the values
    std::vector<std::ptrdiff_t> diagonal_slot;            // per unknown
    std::unique_ptr<Vector> in, out;                      // for the back-substitutions
    std::vector<double> r, z, p, q, x;

    int unknown(int v) const { return v < gauge ? v : v - 1; }
    std::size_t unknowns() const { return n - 1; }

    // y = (H + shift) x, H the cotangent Laplacian without the gauge row and column.
    void multiply(const std::vector<double>& w, const std::vector<double>& xv, std::vector<double>& y) const
    {
      for(std::size_t i = 0; i < n; ++i) y[i] = shift * xv[i];
      for(std::size_t e = 0; e < w.size(); ++e)
      {
        const int a = edge_vertices[e][0], b = edge_vertices[e][1];
        const double d = w[e] * (xv[a] - xv[b]);
        y[a] += d;
        y[b] -= d;
      }
      y[gauge] = 0;
    }

    void assemble(const std::vector<double>& w, Matrix& H) const
    {
      std::vector<double> diagonal(n, shift);
      for(std::size_t e = 0; e < w.size(); ++e)
      {
        const int a = edge_vertices[e][0], b = edge_vertices[e][1];
        diagonal[a] += w[e];
        diagonal[b] += w[e];
        if(a == gauge || b == gauge) continue; // zero weights are stored too: a fixed pattern
        H.add_coef(std::size_t(unknown(a)), std::size_t(unknown(b)), -w[e]);
        H.add_coef(std::size_t(unknown(b)), std::size_t(unknown(a)), -w[e]);
      }
      for(std::size_t i = 0; i < n; ++i)
        if(int(i) != gauge) H.add_coef(std::size_t(unknown(int(i))), std::size_t(unknown(int(i))), diagonal[i]);
    }

    // Writes the compressed storage of the reduced Laplacian's pattern (diagonal and the
    // two entries of every edge without the gauge vertex, sorted within each outer index;
    // repeated vertex pairs share an entry) and remembers where each coefficient goes.
    void build_pattern(std::size_t edges)
    {
      auto& M = matrix->eigen_object(); // empty and compressed
      using Storage_index = typename std::remove_reference_t<decltype(M)>::StorageIndex;
      const std::size_t N = unknowns();
      std::vector<std::size_t> start(N + 1, 0);
      for(std::size_t j = 0; j < N; ++j) start[j + 1] = 1; // the diagonal
      for(std::size_t e = 0; e < edges; ++e)
      {
        const int a = edge_vertices[e][0], b = edge_vertices[e][1];
        if(a == gauge || b == gauge) continue;
        ++start[std::size_t(unknown(a)) + 1];
        ++start[std::size_t(unknown(b)) + 1];
      }
      for(std::size_t j = 0; j < N; ++j) start[j + 1] += start[j];
      // (inner index, owner) per entry; owner 2e + side for edges, -1 - j for diagonals.
      std::vector<std::pair<int, std::ptrdiff_t>> entry(start[N]);
      std::vector<std::size_t> fill(start.begin(), start.end() - 1);
      for(std::size_t j = 0; j < N; ++j) entry[fill[j]++] = {int(j), -1 - std::ptrdiff_t(j)};
      for(std::size_t e = 0; e < edges; ++e)
      {
        const int a = edge_vertices[e][0], b = edge_vertices[e][1];
        if(a == gauge || b == gauge) continue;
        entry[fill[std::size_t(unknown(b))]++] = {unknown(a), std::ptrdiff_t(2 * e)};
        entry[fill[std::size_t(unknown(a))]++] = {unknown(b), std::ptrdiff_t(2 * e + 1)};
      }
      edge_slot.assign(edges, {-1, -1});
      diagonal_slot.assign(N, -1);
      std::vector<Storage_index> outer(N + 1, 0), inner;
      inner.reserve(entry.size());
      for(std::size_t j = 0; j < N; ++j)
      {
        std::sort(entry.begin() + std::ptrdiff_t(start[j]), entry.begin() + std::ptrdiff_t(start[j + 1]));
        for(std::size_t k = start[j]; k < start[j + 1]; ++k)
        {
          if(k == start[j] || entry[k].first != entry[k - 1].first) inner.push_back(Storage_index(entry[k].first));
          const std::ptrdiff_t position = std::ptrdiff_t(inner.size()) - 1, owner = entry[k].second;
          if(owner < 0) diagonal_slot[std::size_t(-1 - owner)] = position;
          else edge_slot[std::size_t(owner / 2)][std::size_t(owner % 2)] = position;
        }
        outer[j + 1] = Storage_index(inner.size());
      }
      M.resizeNonZeros(Eigen::Index(inner.size()));
      std::copy(outer.begin(), outer.end(), M.outerIndexPtr());
      std::copy(inner.begin(), inner.end(), M.innerIndexPtr());
      std::fill(M.valuePtr(), M.valuePtr() + inner.size(), 0.0);
    }

    void refill(const std::vector<double>& w)
    {
      auto& M = matrix->eigen_object();
      auto* values = M.valuePtr();
      std::fill(values, values + M.nonZeros(), 0.0);
      for(std::size_t j = 0; j < unknowns(); ++j) values[diagonal_slot[j]] = shift;
      for(std::size_t e = 0; e < w.size(); ++e)
      {
        const int a = edge_vertices[e][0], b = edge_vertices[e][1];
        if(a != gauge) values[diagonal_slot[std::size_t(unknown(a))]] += w[e];
        if(b != gauge) values[diagonal_slot[std::size_t(unknown(b))]] += w[e];
        if(a == gauge || b == gauge) continue;
        values[edge_slot[e][0]] -= w[e];
        values[edge_slot[e][1]] -= w[e];
      }
    }

    // Factorizes H(w) + shift, with shift 0 at attempt 0 and then growing: on failure (a
    // nearly singular metric, e.g. many degenerate triangles) with the next attempts, up to 3.
    void factorize(Solver_traits& traits, const std::vector<double>& w, int first_attempt, std::size_t& count)
    {
      factorized = false;
      double mean_diagonal = 0;
      for(double v : w) mean_diagonal += 2 * std::abs(v);
      mean_diagonal = std::max(mean_diagonal / double(n), 1e-300);
      for(attempt = first_attempt; attempt < 4 && !factorized; ++attempt)
      {
        shift = attempt == 0 ? 0.0 : 1e-10 * std::pow(1e3, attempt - 1) * mean_diagonal;
        NT D = 1;
        ++count;
        if constexpr(internal::Has_eigen_sparse_storage<Matrix>::value)
        {
          if(!matrix)
          {
            matrix = std::make_unique<Matrix>(static_cast<int>(unknowns()));
            build_pattern(w.size());
          }
          refill(w);
          factorized = traits.factor(*matrix, D);
        }
        else
        {
          Matrix H(static_cast<int>(unknowns()));
          assemble(w, H);
          factorized = traits.factor(H, D);
        }
        if(factorized) break;
      }
    }

    // z = M^-1 r with the factorization in use.
    bool precondition(Solver_traits& traits, const std::vector<double>& rv, std::vector<double>& zv)
    {
      if(!in)
      {
        in = std::make_unique<Vector>(static_cast<int>(unknowns()));
        out = std::make_unique<Vector>(static_cast<int>(unknowns()));
      }
      for(std::size_t i = 0, j = 0; i < n; ++i)
        if(int(i) != gauge) (*in)[j++] = rv[i];
      if(!traits.linear_solver(*in, *out)) return false;
      for(std::size_t i = 0, j = 0; i < n; ++i)
      {
        zv[i] = int(i) == gauge ? 0.0 : double((*out)[j++]);
        if(!std::isfinite(zv[i])) return false;
      }
      return true;
    }

    // Preconditioned conjugate gradients on (H(w) + shift) s = b from s = 0, until the max
    // norm of the true residual is at most `target` or after `max_iterations`
    // back-substitutions; with `predict`, also as soon as the rate of convergence so far
    // would need more. `s` holds the last iterate either way (0 when none succeeded).
    Pcg_result conjugate_gradients(Solver_traits& traits, const std::vector<double>& w, const std::vector<double>& b,
                                   double target, std::size_t max_iterations, bool predict, std::vector<double>& s)
    {
      Pcg_result result;
      r = b;
      z.resize(n);
      p.resize(n);
      q.resize(n);
      std::fill(s.begin(), s.end(), 0.0);
      auto dot = [this](const std::vector<double>& a, const std::vector<double>& c) {
        double sum = 0;
        for(std::size_t i = 0; i < n; ++i) sum += a[i] * c[i];
        return sum;
      };
      // The residual becomes the next angle error at every unknown, and its sum (negated)
      // that at the gauge vertex, whose angle sum the others determine.
      auto residual_norm = [this](const std::vector<double>& a) {
        double m = 0, sum = 0;
        for(std::size_t i = 0; i < n; ++i)
        {
          m = std::max(m, std::abs(a[i]));
          sum += a[i];
        }
        return std::max(m, std::abs(sum));
      };
      const double initial_residual = residual_norm(r);
      if(initial_residual <= target)
      {
        result.converged = true;
        return result;
      }
      double rz = 0;
      for(std::size_t k = 0; k < max_iterations; ++k)
      {
        if(!precondition(traits, r, z)) break;
        ++result.iterations;
        const double rz_new = dot(r, z);
        if(!(rz_new > 0)) break;
        if(k == 0) p = z;
        else
        {
          const double beta = rz_new / rz;
          for(std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
        }
        rz = rz_new;
        multiply(w, p, q);
        const double pq = dot(p, q);
        if(!(pq > 0)) break;
        const double alpha = rz / pq;
        for(std::size_t i = 0; i < n; ++i)
        {
          s[i] += alpha * p[i];
          r[i] -= alpha * q[i];
        }
        const double residual = residual_norm(r);
        if(residual > target && predict && k >= 1)
        {
          // Give up early when the observed rate of convergence would need more than
          // `max_iterations` in all.
          const double rate = std::pow(residual / initial_residual, 1.0 / double(k + 1));
          if(!(rate < 1) || double(k + 1) + std::log(target / residual) / std::log(rate) > double(max_iterations)) break;
        }
        if(residual <= target)
        {
          // The recursively updated residual drifts from the true one; check the latter.
          multiply(w, s, q);
          for(std::size_t i = 0; i < n; ++i) r[i] = b[i] - q[i];
          if(residual_norm(r) <= target)
          {
            result.converged = true;
            return result;
          }
        }
      }
      return result;
    }
  };

  // Whether every angle sum error is within the tolerance or a small multiple of its
  // round-off bound at u; records the largest bound in the report.
  bool at_round_off(const internal::Conformal_energy& energy, const std::vector<double>& u,
                    const std::vector<double>& gradient, Conformal_solve_report& report) const
  {
    const std::vector<double> bound = energy.angle_error_round_off_bounds(u);
    bool within = true;
    report.angle_error_bound = 0;
    for(std::size_t i = 0; i < bound.size(); ++i)
    {
      report.angle_error_bound = std::max(report.angle_error_bound, bound[i]);
      within = within && std::abs(gradient[i]) <= std::max(tolerance_, round_off_margin * bound[i]);
    }
    report.stopped_at_round_off = within;
    return within;
  }

  std::size_t counted_analyses() const
  {
    if constexpr(internal::Has_factorization_counters<Solver_traits>::value) return traits_.symbolic_analyses();
    else return 0;
  }
  std::size_t counted_factorizations() const
  {
    if constexpr(internal::Has_factorization_counters<Solver_traits>::value) return traits_.numeric_factorizations();
    else return 0;
  }

  [[noreturn]] void fail(const Conformal_solve_report& report, double error, const std::string& why) const
  {
    std::ostringstream s;
    s << "the discrete conformal map " << why << " after " << report.iterations << " Newton steps (max angle error "
      << error << " rad, tolerance " << tolerance_ << "): the target angles admit no flat metric on this mesh, or the "
      << "mesh is too degenerate";
    throw Conformal_map_error(s.str());
  }

  double tolerance_;
  std::size_t max_iterations_;
  std::size_t max_reuse_iterations_ = 20;
  Solver_traits traits_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H
