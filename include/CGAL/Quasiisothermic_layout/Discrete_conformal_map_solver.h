// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H

#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/internal/corner_table.h>

#include <CGAL/Default.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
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
  double max_angle_error = 0;          ///< max over vertices of |target - angle sum| at the end (radians)
  double initial_max_angle_error = 0;  ///< the same at the initial guess
  std::size_t factorizations = 0;      ///< numeric factorizations of the Hessian
  std::size_t symbolic_analyses = 0;   ///< symbolic analyses (orderings) of its pattern
  std::size_t line_search_halvings = 0;///< step halvings of the line search, over all steps
  std::size_t degenerate_triangles = 0;///< triangles that violate the triangle inequality at the end
  /// Set by `Quasiisothermic_parameterization`: the degenerate triangles of the solve on the
  /// input connectivity, and the Ptolemy flips of the intrinsic Delaunay solve that then
  /// replaced it (0 when the input connectivity sufficed).
  std::size_t degenerate_triangles_without_flips = 0;
  std::size_t intrinsic_flips = 0;                   ///< see `degenerate_triangles_without_flips`
  double energy = 0;                   ///< the convex energy at the end
  double seconds = 0;                  ///< wall-clock time of the solve
  std::string solver;                  ///< a short name of the method and its linear algebra
};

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
/// orders it once.
///
/// The iteration stops when the largest angle error is at most `angle_tolerance()`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` whose faces are triangles
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d` for symmetric
///         positive definite matrices. <b>%Default:</b> `Default_sparse_cholesky_solver_traits`
///         (CHOLMOD's supernodal Cholesky when `CGAL_QISO_USE_CHOLMOD` is defined, Eigen's
///         `SimplicialLDLT` otherwise, both keeping the symbolic analysis).
///         `CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<...>>` works too, but redoes the
///         ordering in every step.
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
  /// The linear algebra, for example to read its counters.
  Solver_traits& solver_traits() { return traits_; }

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
    const internal::Corner_table<TriangleMesh> mesh(tm);
    std::vector<double> log_length(mesh.number_of_edges()), target(mesh.number_of_vertices()),
      u(mesh.number_of_vertices());
    for(std::size_t e = 0; e < log_length.size(); ++e)
    {
      const double l = get(lengths, mesh.edge_handles[e]);
      if(!(l > 0) || !std::isfinite(l))
        throw Conformal_map_error("edge " + std::to_string(e) + " has length " + std::to_string(l) +
                                  "; the conformal map needs positive lengths");
      log_length[e] = std::log(l);
    }
    for(std::size_t i = 0; i < target.size(); ++i)
    {
      target[i] = get(target_angle_sums, mesh.vertex_handles[i]);
      u[i] = get(log_scale, mesh.vertex_handles[i]);
    }
    const Conformal_solve_report report = solve(mesh.corner_vertex, mesh.opposite_edge, std::move(log_length),
                                                std::move(target), u);
    for(std::size_t i = 0; i < u.size(); ++i) put(log_scale, mesh.vertex_handles[i], u[i]);
    return report;
  }

  /// The same over arrays: `corner_vertex[f][k]` is corner `k` of face `f`,
  /// `opposite_edge[f][k]` the edge opposite it, `log_length[e]` the log of the length of
  /// edge `e`, `target[i]` the angle sum at vertex `i`; `u` is the initial guess and the result.
  Conformal_solve_report solve(const std::vector<std::array<int, 3>>& corner_vertex,
                               const std::vector<std::array<int, 3>>& opposite_edge, std::vector<double> log_length,
                               std::vector<double> target, std::vector<double>& u)
  {
    const auto start = std::chrono::steady_clock::now();
    const double pi = 3.14159265358979323846;
    const std::size_t n = target.size(), faces = corner_vertex.size();
    Conformal_solve_report report;
    report.solver = name();
    if(n < 3 || faces == 0) throw Conformal_map_error("the conformal map needs at least one triangle");

    double target_sum = 0;
    for(double t : target) target_sum += t;
    const double imbalance = target_sum - pi * double(faces);
    if(std::abs(imbalance) > 1e-9 * (1 + double(faces)))
    {
      std::ostringstream s;
      s << "the target angle sums violate Gauss-Bonnet: they add up to " << target_sum / pi << " pi, the "
        << faces << " triangles need " << faces << " pi";
      throw Conformal_map_error(s.str());
    }

    // Edges as vertex pairs, for the Hessian pattern.
    std::vector<std::array<int, 2>> edge_vertices(log_length.size(), {-1, -1});
    for(std::size_t f = 0; f < faces; ++f)
      for(int k = 0; k < 3; ++k)
        edge_vertices[opposite_edge[f][k]] = {corner_vertex[f][(k + 1) % 3], corner_vertex[f][(k + 2) % 3]};

    internal::Conformal_energy energy(corner_vertex, opposite_edge, std::move(log_length), std::move(target));

    // Gauge: the vertex `gauge` keeps its u; unknown j < gauge is vertex j, j >= gauge is j + 1.
    const int gauge = int(n) - 1;
    const std::size_t unknowns = n - 1;

    internal::Conformal_evaluation current, trial;
    energy.evaluate(u, current, true);
    auto max_error = [](const internal::Conformal_evaluation& e) {
      double m = 0;
      for(double g : e.gradient) m = std::max(m, std::abs(g));
      return m;
    };
    report.initial_max_angle_error = max_error(current);
    double error = report.initial_max_angle_error;

    const std::size_t analyses_before = counted_analyses(), factorizations_before = counted_factorizations();
    std::size_t own_factorizations = 0;
    std::vector<double> candidate(n);
    while(error > tolerance_)
    {
      if(report.iterations >= max_iterations_) fail(report, error, "did not converge");
      ++report.iterations;

      // Newton direction from the reduced Hessian (cotangent Laplacian).
      typename Solver_traits::Vector rhs(static_cast<int>(unknowns)), step(static_cast<int>(unknowns));
      for(std::size_t i = 0, j = 0; i < n; ++i)
        if(int(i) != gauge) rhs[j++] = -current.gradient[i];
      double shift = 0;
      bool solved = false;
      for(int attempt = 0; attempt < 4 && !solved; ++attempt)
      {
        typename Solver_traits::Matrix H(static_cast<int>(unknowns));
        assemble_hessian(current.edge_weight, edge_vertices, n, gauge, shift, H);
        typename Solver_traits::NT D = 1;
        ++own_factorizations;
        solved = traits_.factor(H, D) && traits_.linear_solver(rhs, step);
        if(solved)
          for(std::size_t j = 0; j < unknowns; ++j) solved = solved && std::isfinite(double(step[j]));
        if(!solved)
        {
          // A nearly singular metric (many degenerate triangles): regularise the diagonal.
          double mean_diagonal = 0;
          for(double w : current.edge_weight) mean_diagonal += 2 * std::abs(w);
          mean_diagonal = std::max(mean_diagonal / double(n), 1e-300);
          shift = shift == 0 ? 1e-10 * mean_diagonal : shift * 1e3;
        }
      }
      if(!solved) fail(report, error, "the Hessian could not be factorized");

      std::vector<double> direction(n, 0.0);
      for(std::size_t i = 0, j = 0; i < n; ++i)
        if(int(i) != gauge) direction[i] = step[j++];
      double slope = 0; // directional derivative of the energy along the step
      for(std::size_t i = 0; i < n; ++i) slope += current.gradient[i] * direction[i];
      if(!(slope < 0))
      {
        // Not a descent direction (round-off at convergence, or a bad factorization): fall
        // back to steepest descent, which the line search can always shorten.
        for(std::size_t i = 0; i < n; ++i) direction[i] = int(i) == gauge ? 0 : -current.gradient[i];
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
        energy.evaluate(candidate, trial, true);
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
      }
      if(!accepted) fail(report, error, "the line search found no decrease of the energy");
      u.swap(candidate);
      std::swap(current, trial);
      error = max_error(current);
    }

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
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

private:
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

  // The Hessian without the gauge row and column; the same pattern in every call (zero
  // weights are stored too), so that the symbolic analysis can be reused.
  static void assemble_hessian(const std::vector<double>& edge_weight, const std::vector<std::array<int, 2>>& edge_vertices,
                               std::size_t n, int gauge, double shift, typename Solver_traits::Matrix& H)
  {
    std::vector<double> diagonal(n, shift);
    auto unknown = [gauge](int v) { return v < gauge ? v : v - 1; };
    for(std::size_t e = 0; e < edge_weight.size(); ++e)
    {
      const int a = edge_vertices[e][0], b = edge_vertices[e][1];
      const double w = edge_weight[e];
      diagonal[a] += w;
      diagonal[b] += w;
      if(a == gauge || b == gauge) continue;
      H.add_coef(std::size_t(unknown(a)), std::size_t(unknown(b)), -w);
      H.add_coef(std::size_t(unknown(b)), std::size_t(unknown(a)), -w);
    }
    for(std::size_t i = 0; i < n; ++i)
      if(int(i) != gauge) H.add_coef(std::size_t(unknown(int(i))), std::size_t(unknown(int(i))), diagonal[i]);
  }

  double tolerance_;
  std::size_t max_iterations_;
  Solver_traits traits_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_DISCRETE_CONFORMAL_MAP_SOLVER_H
