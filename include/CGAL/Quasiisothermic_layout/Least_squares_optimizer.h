// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_LEAST_SQUARES_OPTIMIZER_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_LEAST_SQUARES_OPTIMIZER_H

#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
/// The options of `Least_squares_optimizer`.
struct Least_squares_optimizer_options
{
  /// The iteration.
  enum class Method
  {
    /// Levenberg–Marquardt when every term is a least-squares term, L-BFGS otherwise.
    automatic,
    /// Levenberg–Marquardt with a sparse Cholesky factorization of the normal equations
    /// (least-squares terms only).
    levenberg_marquardt,
    /// Limited-memory BFGS with a line search (any terms).
    lbfgs
  };
  /// The iteration to run.
  Method method = Method::automatic;
  /// The largest number of accepted iterations.
  int max_iterations = 100;
  /// Converged when every residual of every least-squares constraint term is at most this
  /// in absolute value (and every differentiable constraint term at most its square).
  double constraint_tolerance = 1e-12;
  /// Stop when the scaled gradient (Levenberg–Marquardt: \f$\max_i |g_i|/\sqrt{D_i}\f$ with
  /// \f$D\f$ the Marquardt scaling; L-BFGS: \f$\max_i |g_i|\f$ times `variable_scale`) is at
  /// most this.
  double gradient_tolerance = 1e-15;
  /// Stop when the scaled step (\f$\max_i \sqrt{D_i}|\delta_i|\f$, or \f$\max_i|\delta_i|\f$ over
  /// `variable_scale`) is at most this.
  double step_tolerance = 1e-14;
  /// Stop when an accepted step decreases the energy by at most this fraction of it.
  double relative_decrease_tolerance = 1e-15;
  /// After every accepted iteration the weight of every soft term is multiplied by this
  /// factor (1: soft terms keep their weights) ...
  double soft_weight_decay = 1;
  /// ... until it reaches this fraction of its initial weight.
  double soft_weight_floor = 0;
  /// Levenberg–Marquardt: the initial damping \f$\mu\f$ relative to the Marquardt scaling.
  double initial_damping = 1e-4;
  /// Levenberg–Marquardt: consecutive groups of this many variables share one Marquardt
  /// scale (the mean of their diagonal entries). With 3 for vertex coordinates the
  /// iteration is invariant under rotations of the mesh, not only under scaling.
  int variable_block_size = 1;
  /// Levenberg–Marquardt: the largest number of rejected trial steps in one iteration.
  int max_rejected_steps = 30;
  /// Levenberg–Marquardt: add the geodesic acceleration (Transtrum and Sethna) to every
  /// step, a second-order correction from a directional second difference of the residuals
  /// and one more solve with the same factorization. It keeps the steps long in the narrow
  /// curved valleys where a plain Gauss–Newton model crawls.
  bool geodesic_acceleration = true;
  /// Levenberg–Marquardt: a step is rejected when its acceleration is longer than this
  /// fraction of twice its velocity (both in the Marquardt scaling).
  double max_acceleration_ratio = 0.75;
  /// L-BFGS: the number of correction pairs kept.
  int lbfgs_memory = 10;
  /// L-BFGS: a typical magnitude of the variables' changes (a length for vertex
  /// coordinates); the first step moves no variable farther than `initial_step` times it.
  double variable_scale = 1;
  /// L-BFGS: the length of the first step, relative to `variable_scale`.
  double initial_step = 1e-2;
};

/// \ingroup PkgQuasiisothermicLayoutRef
/// What `Least_squares_optimizer` did.
struct Least_squares_optimizer_report
{
  std::string method;  ///< the iteration that ran, e.g. "Levenberg-Marquardt"
  int iterations = 0;  ///< accepted iterations
  int evaluations = 0; ///< evaluations of the energy
  /// Numeric factorizations of the normal equations (Levenberg–Marquardt).
  int factorizations = 0;
  /// Symbolic analyses (orderings), when the solver traits count them.
  int symbolic_analyses = 0;
  int rejected_steps = 0;  ///< trial steps rejected because they increased the energy
  bool converged = false;  ///< whether every constraint is within `Least_squares_optimizer_options::constraint_tolerance`
  std::string stop_reason; ///< why the iteration stopped, for reports
  /// \f$E = \sum_t\lambda_t E_t\f$ at the start and after every iteration, with the weights in
  /// force for the next iteration: it never increases.
  std::vector<double> energy_history;
  /// \f$\sum\lambda_t E_t\f$ over the constraint terms only, at the same moments.
  std::vector<double> constraint_energy_history;
  /// The largest constraint residual at the same moments.
  std::vector<double> max_constraint_residual_history;
  /// \f$E_t\f$ (unweighted) of every term at the same moments: `term_energy_history[t][k]`.
  std::vector<std::vector<double>> term_energy_history;
  /// The name of every term (`Energy_sum::name()`), in the order of `term_energy_history`.
  std::vector<std::string> term_names;
  /// The weights in force at the end (the sum's own weights are restored on return).
  std::vector<double> final_weights;
  double seconds = 0; ///< wall-clock time
};

namespace internal {

// The soft-term weight schedule of Least_squares_optimizer_options.
class Soft_weight_schedule
{
public:
  Soft_weight_schedule(Energy_sum& sum, const Least_squares_optimizer_options& o) : sum_(sum), options_(o)
  {
    for(std::size_t t = 0; t < sum.number_of_terms(); ++t) initial_.push_back(sum.weight(t));
  }
  ~Soft_weight_schedule() { restore(); }

  bool decays() const
  {
    if(options_.soft_weight_decay >= 1) return false;
    for(std::size_t t = 0; t < sum_.number_of_terms(); ++t)
      if(sum_.role(t) == Term_role::soft && initial_[t] > 0) return true;
    return false;
  }
  // Sets the weights for iteration k; returns whether any changed.
  bool set_iteration(int k)
  {
    bool changed = false;
    for(std::size_t t = 0; t < sum_.number_of_terms(); ++t)
    {
      if(sum_.role(t) != Term_role::soft) continue;
      const double w = initial_[t] * std::max(std::pow(options_.soft_weight_decay, double(k)), options_.soft_weight_floor);
      if(w != sum_.weight(t))
      {
        sum_.set_weight(t, w);
        changed = true;
      }
    }
    return changed;
  }
  std::vector<double> current() const
  {
    std::vector<double> w;
    for(std::size_t t = 0; t < sum_.number_of_terms(); ++t) w.push_back(sum_.weight(t));
    return w;
  }
  void restore()
  {
    for(std::size_t t = 0; t < initial_.size(); ++t) sum_.set_weight(t, initial_[t]);
  }

private:
  Energy_sum& sum_;
  const Least_squares_optimizer_options& options_;
  std::vector<double> initial_;
};

// One evaluation of the sum: unweighted residuals and term energies, optional Jacobian.
struct Sum_state
{
  Eigen::VectorXd residuals;
  std::vector<double> term_energies;
  Eigen::SparseMatrix<double> jacobian; // unweighted, rows as residuals
  double energy = 0;
  double max_constraint_residual = 0;
};

inline double max_constraint_residual(const Energy_sum& sum, const Sum_state& s)
{
  double m = 0;
  std::size_t offset = 0;
  for(std::size_t t = 0; t < sum.number_of_terms(); ++t)
  {
    const std::size_t n = sum.number_of_residuals(t);
    if(sum.role(t) == Term_role::constraint)
    {
      if(sum.is_least_squares(t))
      {
        if(n > 0) m = std::max(m, s.residuals.segment(Eigen::Index(offset), Eigen::Index(n)).cwiseAbs().maxCoeff());
      }
      else
        m = std::max(m, std::sqrt(std::max(0.0, s.term_energies[t])));
    }
    offset += n;
  }
  return m;
}

inline bool has_constraint_terms(const Energy_sum& sum)
{
  for(std::size_t t = 0; t < sum.number_of_terms(); ++t)
    if(sum.role(t) == Term_role::constraint && sum.weight(t) > 0) return true;
  return false;
}

// sqrt(weight) of the term of every residual row.
inline Eigen::VectorXd row_weight_roots(const Energy_sum& sum)
{
  Eigen::VectorXd w(Eigen::Index(sum.number_of_residuals()));
  std::size_t offset = 0;
  for(std::size_t t = 0; t < sum.number_of_terms(); ++t)
  {
    const std::size_t n = sum.number_of_residuals(t);
    w.segment(Eigen::Index(offset), Eigen::Index(n)).setConstant(std::sqrt(sum.weight(t)));
    offset += n;
  }
  return w;
}

inline void record(Least_squares_optimizer_report& report, const Energy_sum& sum, const Sum_state& s)
{
  report.energy_history.push_back(s.energy);
  double constraint_energy = 0;
  for(std::size_t t = 0; t < sum.number_of_terms(); ++t)
  {
    if(sum.role(t) == Term_role::constraint) constraint_energy += sum.weight(t) * s.term_energies[t];
    report.term_energy_history[t].push_back(s.term_energies[t]);
  }
  report.constraint_energy_history.push_back(constraint_energy);
  report.max_constraint_residual_history.push_back(s.max_constraint_residual);
}

// A matrix of the solver traits holding A (both triangles).
template <class Matrix>
Matrix to_solver_matrix(const Eigen::SparseMatrix<double>& A)
{
  if constexpr(std::is_constructible<Matrix, const Eigen::SparseMatrix<double>&>::value)
    return Matrix(A);
  else
  {
    Matrix M(std::size_t(A.rows()), std::size_t(A.cols()));
    for(Eigen::Index k = 0; k < A.outerSize(); ++k)
      for(Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        M.set_coef(std::size_t(it.row()), std::size_t(it.col()), it.value(), true);
    return M;
  }
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Minimizes an `Energy_sum` over a vector of variables.
///
/// When every term is a model of `LeastSquaresEnergy`, it runs Levenberg–Marquardt on the
/// stacked weighted residuals \f$\rho = W^{1/2}r\f$: each iteration solves the sparse normal
/// equations \f$(J^TWJ + \mu D)\,\delta = -J^TW r\f$ with \f$D\f$ Moré's scaling (the largest
/// diagonal of \f$J^TWJ\f$ seen so far, shared by blocks of `variable_block_size`
/// variables), accepts the step when the energy decreases, and
/// updates \f$\mu\f$ by Nielsen's rule. The Jacobian pattern is the same at every iteration,
/// so a solver traits class that keeps its symbolic analysis (the default) orders the
/// matrix once. Each iteration costs one evaluation with Jacobian and one numeric
/// factorization, plus one of each per rejected trial step; with
/// `Least_squares_optimizer_options::geodesic_acceleration` every trial step also costs an
/// evaluation of the residuals alone and a back-substitution, and its acceleration
/// \f$a\f$, from \f$(J^TWJ + \mu D)\,a = -J^TW r''_\delta\f$ with \f$r''_\delta\f$ the second
/// difference of the residuals along the step \f$\delta\f$, makes the step
/// \f$\delta + a/2\f$.
///
/// Otherwise (or on request) it runs L-BFGS with an Armijo backtracking line search on
/// \f$E\f$, taking the gradient of least-squares terms as \f$2J^Tr\f$.
///
/// Constraint and soft terms: see `Term_role`. With a soft weight decay below 1, the
/// soft terms steer the early iterations and fade, and the iteration stops when every
/// constraint residual is below `constraint_tolerance`: the constraints are then satisfied
/// to that tolerance, not traded against the soft terms.
///
/// \tparam SparseLinearAlgebraWithFactorTraits a model of
///         `SparseLinearAlgebraWithFactorTraits_d` for symmetric positive definite
///         matrices, filled in both triangles; by default
///         `Default_sparse_cholesky_solver_traits` (CHOLMOD when available)
template <class SparseLinearAlgebraWithFactorTraits = Default_sparse_cholesky_solver_traits>
class Least_squares_optimizer
{
public:
  using Options = Least_squares_optimizer_options;     ///< the options
  using Report = Least_squares_optimizer_report;       ///< what a run did
  using Solver_traits = SparseLinearAlgebraWithFactorTraits; ///< the linear algebra

  /// An optimizer with `options` and the linear algebra `solver`.
  explicit Least_squares_optimizer(const Options& options = Options(),
                                   const Solver_traits& solver = Solver_traits())
    : options_(options), solver_(solver)
  {}

  Options& options() { return options_; }             ///< the options, to change them
  const Options& options() const { return options_; } ///< the options
  Solver_traits& solver_traits() { return solver_; }  ///< the linear algebra

  /// Minimizes `energy` starting from `x`, and leaves the result in `x`. The weights of
  /// `energy` are as given on return (the decayed ones are in the report).
  Report operator()(Energy_sum& energy, Eigen::VectorXd& x)
  {
    const internal::Stopwatch watch;
    Report report;
    report.term_energy_history.resize(energy.number_of_terms());
    for(std::size_t t = 0; t < energy.number_of_terms(); ++t) report.term_names.push_back(energy.name(t));
    const bool least_squares = energy.has_only_least_squares_terms();
    if(options_.method == Options::Method::levenberg_marquardt && !least_squares)
      throw std::invalid_argument("Least_squares_optimizer: Levenberg-Marquardt needs least-squares terms only");
    if(options_.method == Options::Method::lbfgs || !least_squares)
      lbfgs(energy, x, report);
    else
      levenberg_marquardt(energy, x, report);
    report.seconds = watch.seconds();
    return report;
  }

private:
  Eigen::VectorXd probe_residuals_;    // at the point of the second difference
  std::vector<double> probe_energies_; // its term energies (unused)

  // Residuals, term energies and Jacobian at x (a trial point is evaluated with its
  // Jacobian: it is accepted far more often than not).
  void evaluate(const Energy_sum& sum, const Eigen::VectorXd& x, internal::Sum_state& s, Report& report)
  {
    ++report.evaluations;
    triplets_.clear();
    sum.evaluate(x, s.residuals, s.term_energies, &triplets_, nullptr);
    s.jacobian.resize(Eigen::Index(sum.number_of_residuals()), x.size());
    s.jacobian.setFromTriplets(triplets_.begin(), triplets_.end());
    s.energy = sum.total(s.term_energies);
    s.max_constraint_residual = internal::max_constraint_residual(sum, s);
  }

  bool constraints_satisfied(const Energy_sum& sum, const internal::Sum_state& s) const
  {
    return internal::has_constraint_terms(sum) && s.max_constraint_residual <= options_.constraint_tolerance;
  }

  void finish(Report& report, const Energy_sum& sum, const internal::Sum_state& s, const std::string& reason,
              const internal::Soft_weight_schedule& schedule)
  {
    const bool constrained = internal::has_constraint_terms(sum);
    report.converged = constrained ? s.max_constraint_residual <= options_.constraint_tolerance
                                   : reason != "maximum iterations" && reason != "no decrease";
    report.stop_reason = constrained && report.converged ? std::string("constraints satisfied") : reason;
    report.final_weights = schedule.current();
  }

  void levenberg_marquardt(Energy_sum& sum, Eigen::VectorXd& x, Report& report)
  {
    using Matrix = typename Solver_traits::Matrix;
    using Vector = typename Solver_traits::Vector;
    report.method = "Levenberg-Marquardt";
    internal::Soft_weight_schedule schedule(sum, options_);
    schedule.set_iteration(0);
    const Eigen::Index n = x.size();
    internal::Sum_state state, trial;
    evaluate(sum, x, state, report);
    internal::record(report, sum, state);
    Eigen::VectorXd D = Eigen::VectorXd::Zero(n);
    double mu = options_.initial_damping, nu = 2;
    const int analyses_before = symbolic_analyses();

    std::string reason = "maximum iterations";
    while(true)
    {
      if(constraints_satisfied(sum, state))
      {
        reason = "constraints satisfied";
        break;
      }
      if(report.iterations >= options_.max_iterations) break;
      if(!std::isfinite(state.energy)) throw std::runtime_error("Least_squares_optimizer: the energy is not finite");

      const Eigen::VectorXd w = internal::row_weight_roots(sum);
      const Eigen::SparseMatrix<double> Jw = w.asDiagonal() * state.jacobian;
      const Eigen::VectorXd rho = w.cwiseProduct(state.residuals);
      const Eigen::SparseMatrix<double> Jt = Jw.transpose();
      const Eigen::SparseMatrix<double> A = Jt * Jw;
      const Eigen::VectorXd g = Jt * rho;
      Eigen::VectorXd diagonal = A.diagonal();
      const Eigen::Index block = std::max(1, options_.variable_block_size);
      for(Eigen::Index b = 0; b < n; b += block)
      {
        const Eigen::Index size = std::min(block, n - b);
        diagonal.segment(b, size).setConstant(diagonal.segment(b, size).mean());
      }
      D = D.cwiseMax(diagonal);
      const double largest = D.maxCoeff();
      for(Eigen::Index i = 0; i < n; ++i)
        if(!(D[i] > 1e-14 * largest)) D[i] = largest > 0 ? 1e-14 * largest : 1.0;
      const Eigen::VectorXd sqrt_D = D.cwiseSqrt();
      if(g.cwiseQuotient(sqrt_D).cwiseAbs().maxCoeff() <= options_.gradient_tolerance)
      {
        reason = "gradient below tolerance";
        break;
      }
      Eigen::SparseMatrix<double> scaling(n, n);
      scaling.setIdentity();
      scaling.diagonal() = D;

      bool accepted = false, stop = false;
      for(int attempt = 0; attempt <= options_.max_rejected_steps; ++attempt)
      {
        const Eigen::SparseMatrix<double> M = A + mu * scaling;
        const Matrix solver_matrix = internal::to_solver_matrix<Matrix>(M);
        typename Solver_traits::NT determinant_scale;
        ++report.factorizations;
        Vector rhs(static_cast<std::size_t>(n)), step(static_cast<std::size_t>(n));
        rhs.eigen_object() = -g;
        if(!solver_.factor(solver_matrix, determinant_scale) || !solver_.linear_solver(rhs, step) ||
           !step.eigen_object().allFinite())
        {
          mu *= nu;
          nu *= 2;
          ++report.rejected_steps;
          continue;
        }
        const Eigen::VectorXd delta = step.eigen_object();
        if(delta.cwiseProduct(sqrt_D).cwiseAbs().maxCoeff() <= options_.step_tolerance)
        {
          reason = "step below tolerance";
          stop = true;
          break;
        }
        const double predicted = (Jw * delta).squaredNorm() + 2 * mu * delta.dot(D.cwiseProduct(delta));
        Eigen::VectorXd x_trial = x + delta;
        if(options_.geodesic_acceleration)
        {
          // The second directional derivative of the residuals along delta, by a finite
          // difference at a tenth of the step, and the acceleration a it asks for.
          constexpr double h = 0.1;
          sum.evaluate(x + h * delta, probe_residuals_, probe_energies_, nullptr, nullptr);
          ++report.evaluations;
          const Eigen::VectorXd second =
            (2 / h) * ((probe_residuals_ - state.residuals) / h - state.jacobian * delta);
          rhs.eigen_object() = -(Jt * w.cwiseProduct(second));
          Vector acceleration(static_cast<std::size_t>(n));
          if(!solver_.linear_solver(rhs, acceleration) || !acceleration.eigen_object().allFinite() ||
             2 * acceleration.eigen_object().cwiseProduct(sqrt_D).norm() >
               options_.max_acceleration_ratio * delta.cwiseProduct(sqrt_D).norm())
          {
            mu *= nu;
            nu *= 2;
            ++report.rejected_steps;
            continue;
          }
          x_trial += 0.5 * acceleration.eigen_object();
        }
        evaluate(sum, x_trial, trial, report);
        const double actual = state.energy - trial.energy;
        const double ratio = actual / predicted;
        if(std::isfinite(trial.energy) && predicted > 0 && ratio > 0)
        {
          if(actual <= options_.relative_decrease_tolerance * state.energy) stop = true, reason = "no relative decrease";
          x = x_trial;
          std::swap(state, trial);
          mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2 * ratio - 1, 3));
          nu = 2;
          accepted = true;
          break;
        }
        mu *= nu;
        nu *= 2;
        ++report.rejected_steps;
      }
      if(accepted)
      {
        ++report.iterations;
        if(schedule.set_iteration(report.iterations))
        {
          state.energy = sum.total(state.term_energies);
          state.max_constraint_residual = internal::max_constraint_residual(sum, state);
        }
        internal::record(report, sum, state);
      }
      else if(!stop)
        reason = "no decrease";
      if(!accepted || stop) break;
    }
    report.symbolic_analyses = symbolic_analyses() - analyses_before;
    finish(report, sum, state, reason, schedule);
  }

  int symbolic_analyses() const
  {
    if constexpr(internal::Has_factorization_counters<Solver_traits>::value)
      return int(solver_.symbolic_analyses());
    else
      return 0;
  }

  void evaluate_with_gradient(const Energy_sum& sum, const Eigen::VectorXd& x, internal::Sum_state& s,
                              Eigen::VectorXd& gradient, Report& report)
  {
    ++report.evaluations;
    s.energy = sum.value_and_gradient(x, gradient, s.residuals, s.term_energies);
    s.max_constraint_residual = internal::max_constraint_residual(sum, s);
  }

  void lbfgs(Energy_sum& sum, Eigen::VectorXd& x, Report& report)
  {
    report.method = "L-BFGS";
    internal::Soft_weight_schedule schedule(sum, options_);
    schedule.set_iteration(0);
    internal::Sum_state state, trial;
    Eigen::VectorXd g, g_trial;
    evaluate_with_gradient(sum, x, state, g, report);
    internal::record(report, sum, state);
    std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs; // (s, y)
    const double scale = options_.variable_scale;
    std::string reason = "maximum iterations";
    while(true)
    {
      if(constraints_satisfied(sum, state))
      {
        reason = "constraints satisfied";
        break;
      }
      if(report.iterations >= options_.max_iterations) break;
      if(!std::isfinite(state.energy)) throw std::runtime_error("Least_squares_optimizer: the energy is not finite");
      if(g.cwiseAbs().maxCoeff() * scale <= options_.gradient_tolerance)
      {
        reason = "gradient below tolerance";
        break;
      }
      // Two-loop recursion.
      Eigen::VectorXd d = -g;
      std::vector<double> alpha(pairs.size());
      for(std::size_t k = pairs.size(); k-- > 0;)
      {
        const auto& [s, y] = pairs[k];
        alpha[k] = s.dot(d) / y.dot(s);
        d -= alpha[k] * y;
      }
      if(!pairs.empty())
      {
        const auto& [s, y] = pairs.back();
        d *= s.dot(y) / y.dot(y);
      }
      else
        d *= options_.initial_step * scale / g.cwiseAbs().maxCoeff();
      for(std::size_t k = 0; k < pairs.size(); ++k)
      {
        const auto& [s, y] = pairs[k];
        const double beta = y.dot(d) / y.dot(s);
        d += (alpha[k] - beta) * s;
      }
      double slope = g.dot(d);
      if(!(slope < 0))
      {
        pairs.clear();
        d = -g * (options_.initial_step * scale / g.cwiseAbs().maxCoeff());
        slope = g.dot(d);
      }
      // Armijo backtracking with quadratic interpolation.
      double t = 1;
      bool accepted = false, stop = false;
      for(int trial_count = 0; trial_count < 40; ++trial_count)
      {
        const Eigen::VectorXd x_trial = x + t * d;
        evaluate_with_gradient(sum, x_trial, trial, g_trial, report);
        if(std::isfinite(trial.energy) && trial.energy <= state.energy + 1e-4 * t * slope)
        {
          const Eigen::VectorXd s = t * d, y = g_trial - g;
          if(s.dot(y) > 1e-12 * s.norm() * y.norm())
          {
            pairs.emplace_back(s, y);
            if(int(pairs.size()) > options_.lbfgs_memory) pairs.pop_front();
          }
          const double decrease = state.energy - trial.energy;
          x = x_trial;
          std::swap(state, trial);
          std::swap(g, g_trial);
          accepted = true;
          if(s.cwiseAbs().maxCoeff() <= options_.step_tolerance * scale)
            stop = true, reason = "step below tolerance";
          else if(decrease <= options_.relative_decrease_tolerance * (state.energy + decrease))
            stop = true, reason = "no relative decrease";
          break;
        }
        const double curvature = trial.energy - state.energy - t * slope;
        const double t_next = curvature > 0 ? -slope * t * t / (2 * curvature) : 0.5 * t;
        t = std::clamp(t_next, 0.1 * t, 0.5 * t);
        ++report.rejected_steps;
      }
      if(!accepted)
      {
        reason = "no decrease";
        break;
      }
      ++report.iterations;
      if(schedule.set_iteration(report.iterations))
      {
        pairs.clear();
        evaluate_with_gradient(sum, x, state, g, report);
      }
      internal::record(report, sum, state);
      if(stop) break;
    }
    finish(report, sum, state, reason, schedule);
  }

  Options options_;
  Solver_traits solver_;
  std::vector<Jacobian_triplets::Triplet> triplets_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_LEAST_SQUARES_OPTIMIZER_H
