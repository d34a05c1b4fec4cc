// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The linear algebra of the seamless correction: points of the layout as affine functions of
// reduced unknowns (the transitions substituted), and an equality-constrained quadratic
// minimisation by the method of multipliers on one sparse Cholesky factorisation, made with
// the factorization that the user's solver traits select.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_SYSTEM_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_SYSTEM_H

#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef CGAL_QISO_USE_CHOLMOD
#include <cholmod.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// A point of the layout as an affine function of the reduced unknowns, which come in blocks
/// of two coordinates: `constant + sum of matrix * (z[2 block], z[2 block + 1])`.
struct Affine_point
{
  Eigen::Vector2d constant = Eigen::Vector2d::Zero();
  std::vector<std::pair<int, Eigen::Matrix2d>> terms; // distinct blocks, no zero matrix

  static Affine_point variable(int block)
  {
    Affine_point p;
    p.terms.emplace_back(block, Eigen::Matrix2d::Identity());
    return p;
  }
  static Affine_point fixed(const Eigen::Vector2d& value)
  {
    Affine_point p;
    p.constant = value;
    return p;
  }

  /// `*this += m * other`.
  Affine_point& add(const Eigen::Matrix2d& m, const Affine_point& other)
  {
    constant += m * other.constant;
    for(const auto& [block, matrix] : other.terms)
    {
      auto it = std::find_if(terms.begin(), terms.end(), [b = block](const auto& t) { return t.first == b; });
      if(it == terms.end())
        terms.emplace_back(block, m * matrix);
      else
      {
        it->second += m * matrix;
        if(it->second.isZero(0)) terms.erase(it);
      }
    }
    return *this;
  }

  /// The point at `z`.
  Eigen::Vector2d value(const Eigen::VectorXd& z) const { return constant + linear(z); }
  /// The linear part at `z`.
  Eigen::Vector2d linear(const Eigen::VectorXd& z) const
  {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for(const auto& [block, matrix] : terms) p += matrix * z.segment<2>(2 * Eigen::Index(block));
    return p;
  }
};

// The factorizations of `Constrained_quadratic_solver`. Each factorizes a symmetric matrix
// given by its lower triangle and solves with it:
//   bool factorize(const Eigen::Map<const Eigen::SparseMatrix<double>>& lower);
//       true on success; the sparsity pattern is the same in every call
//   bool solve_add(const Eigen::MatrixXd& right, Eigen::MatrixXd& x);
//       adds the solutions for the columns of `right` to `x`; false when it fails
//   void release_workspace();
//       frees what the solves keep between calls

using Lower_triangle = Eigen::Map<const Eigen::SparseMatrix<double>>;

#ifdef CGAL_QISO_USE_CHOLMOD
/// CHOLMOD's supernodal \f$LL^T\f$ of a matrix of 2x2 blocks, ordered by a nested dissection
/// (METIS, else AMD) of the graph of its blocks: half the nodes and a quarter of the edges
/// of the scalar graph, so the ordering is cheap, and the blocks stay together. Solves
/// several right sides at once.
class Cholmod_block_cholesky
{
public:
  Cholmod_block_cholesky()
  {
    cholmod_start(&common_);
    common_.print = 0; // failures are reported through the return values
    common_.supernodal = CHOLMOD_SUPERNODAL;
  }
  ~Cholmod_block_cholesky()
  {
    if(factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    release_workspace();
    cholmod_finish(&common_);
  }
  Cholmod_block_cholesky(const Cholmod_block_cholesky&) = delete;
  Cholmod_block_cholesky& operator=(const Cholmod_block_cholesky&) = delete;

  /// Factorizes `lower`, a matrix of 2x2 blocks; the ordering and the symbolic analysis of
  /// the first call are reused.
  bool factorize(const Lower_triangle& lower)
  {
    cholmod_sparse a = view(lower);
    if(factor_ == nullptr)
    {
      std::vector<int> order = block_order(lower);
      common_.nmethods = 1;
      common_.method[0].ordering = order.empty() ? CHOLMOD_AMD : CHOLMOD_GIVEN;
      factor_ = cholmod_analyze_p(&a, order.empty() ? nullptr : order.data(), nullptr, 0, &common_);
      if(factor_ == nullptr) return false;
    }
    cholmod_factorize(&a, factor_, &common_);
    return common_.status == CHOLMOD_OK && factor_->minor == factor_->n;
  }

  /// Adds the solution for `right` to `x`.
  bool solve_add(const Eigen::MatrixXd& right, Eigen::MatrixXd& x)
  {
    cholmod_dense b;
    b.nrow = std::size_t(right.rows());
    b.ncol = std::size_t(right.cols());
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = const_cast<double*>(right.data());
    b.z = nullptr;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    if(!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &x_, nullptr, &y_, &e_, &common_)) return false;
    x += Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x_->x), right.rows(), right.cols());
    return true;
  }

  /// Frees the work arrays of the solves.
  void release_workspace()
  {
    for(cholmod_dense** d : {&x_, &y_, &e_})
      if(*d != nullptr) cholmod_free_dense(d, &common_);
  }

private:
  // The scalar order of a nested dissection of the graph of the blocks; empty when neither
  // METIS nor AMD orders it.
  std::vector<int> block_order(const Lower_triangle& lower)
  {
    // The lower triangle of the block graph: the even rows of the even columns.
    const Eigen::Index blocks = lower.cols() / 2;
    std::vector<int> start(std::size_t(blocks) + 1, 0), below;
    for(Eigen::Index b = 0; b < blocks; ++b)
    {
      for(Lower_triangle::InnerIterator it(lower, 2 * b); it; ++it)
        if(it.row() % 2 == 0) below.push_back(int(it.row() / 2));
      start[std::size_t(b) + 1] = int(below.size());
    }
    cholmod_sparse graph;
    graph.nrow = graph.ncol = std::size_t(blocks);
    graph.nzmax = below.size();
    graph.p = start.data();
    graph.i = below.data();
    graph.nz = nullptr;
    graph.x = graph.z = nullptr;
    graph.stype = -1;
    graph.itype = CHOLMOD_INT;
    graph.xtype = CHOLMOD_PATTERN;
    graph.dtype = CHOLMOD_DOUBLE;
    graph.sorted = 1;
    graph.packed = 1;
    std::vector<int> order(static_cast<std::size_t>(blocks));
    if(!cholmod_metis(&graph, nullptr, 0, 1, order.data(), &common_) &&
       !cholmod_amd(&graph, nullptr, 0, order.data(), &common_))
      order.clear();
    common_.status = CHOLMOD_OK;
    std::vector<int> scalar_order;
    scalar_order.reserve(2 * order.size());
    for(int b : order)
    {
      scalar_order.push_back(2 * b);
      scalar_order.push_back(2 * b + 1);
    }
    return scalar_order;
  }

  static cholmod_sparse view(const Lower_triangle& A)
  {
    cholmod_sparse a;
    a.nrow = std::size_t(A.rows());
    a.ncol = std::size_t(A.cols());
    a.nzmax = std::size_t(A.nonZeros());
    a.p = const_cast<int*>(A.outerIndexPtr());
    a.i = const_cast<int*>(A.innerIndexPtr());
    a.nz = nullptr;
    a.x = const_cast<double*>(A.valuePtr());
    a.z = nullptr;
    a.stype = -1; // the lower triangle
    a.itype = CHOLMOD_INT;
    a.xtype = CHOLMOD_REAL;
    a.dtype = CHOLMOD_DOUBLE;
    a.sorted = 1;
    a.packed = 1;
    return a;
  }

  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr; // workspaces of the solves
};
#endif

/// An Eigen simplicial factorization (`Eigen::SimplicialLLT` or `Eigen::SimplicialLDLT`
/// of the lower triangle) with its symbolic analysis done once.
template <class EigenSimplicial>
class Simplicial_factorization
{
public:
  bool factorize(const Lower_triangle& lower)
  {
    if(!analyzed_)
    {
      solver_.analyzePattern(lower);
      analyzed_ = true;
    }
    solver_.factorize(lower);
    return solver_.info() == Eigen::Success;
  }
  bool solve_add(const Eigen::MatrixXd& right, Eigen::MatrixXd& x)
  {
    x += solver_.solve(right);
    return solver_.info() == Eigen::Success;
  }
  void release_workspace() {}

private:
  EigenSimplicial solver_;
  bool analyzed_ = false;
};

/// An \f$LL^T\f$ factorization `Primary` that falls back to Eigen's simplicial \f$LDL^T\f$
/// when the matrix is not positive definite in floating point.
template <class Primary>
class With_ldlt_fallback
{
public:
  bool factorize(const Lower_triangle& lower)
  {
    ldlt_.reset();
    if(primary_.factorize(lower)) return true;
    ldlt_ = std::make_unique<Ldlt>(lower);
    return ldlt_->info() == Eigen::Success;
  }
  bool solve_add(const Eigen::MatrixXd& right, Eigen::MatrixXd& x)
  {
    if(!ldlt_) return primary_.solve_add(right, x);
    x += ldlt_->solve(right);
    return ldlt_->info() == Eigen::Success;
  }
  void release_workspace() { primary_.release_workspace(); }

private:
  using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>;
  Primary primary_;
  std::unique_ptr<Ldlt> ldlt_;
};

/// Any model of `SparseLinearAlgebraWithFactorTraits_d`: the whole matrix as its `Matrix`,
/// `factor()`, and `linear_solver()` one right side at a time.
template <class SolverTraits>
class Solver_traits_factorization
{
public:
  explicit Solver_traits_factorization(const SolverTraits& traits) : traits_(traits) {}

  bool factorize(const Lower_triangle& lower)
  {
    // The matrix lives as long as the factorization: a model may keep a reference to it.
    matrix_ = std::make_unique<Matrix>(static_cast<int>(lower.cols()));
    for(Eigen::Index j = 0; j < lower.outerSize(); ++j)
      for(Lower_triangle::InnerIterator it(lower, j); it; ++it)
      {
        matrix_->set_coef(std::size_t(it.row()), std::size_t(j), it.value(), true);
        if(it.row() != j) matrix_->set_coef(std::size_t(j), std::size_t(it.row()), it.value(), true);
      }
    return traits_.factor(*matrix_, D_);
  }

  bool solve_add(const Eigen::MatrixXd& right, Eigen::MatrixXd& x)
  {
    const int n = static_cast<int>(right.rows());
    Vector b(n), solution(n);
    for(Eigen::Index c = 0; c < right.cols(); ++c)
    {
      for(int i = 0; i < n; ++i) b[i] = right(i, c);
      if(!traits_.linear_solver(b, solution)) return false;
      for(int i = 0; i < n; ++i) x(i, c) += double(solution[i]) / double(D_);
    }
    return true;
  }
  void release_workspace() {}

private:
  using Matrix = typename SolverTraits::Matrix;
  using Vector = typename SolverTraits::Vector;
  SolverTraits traits_;
  std::unique_ptr<Matrix> matrix_;
  typename SolverTraits::NT D_ = 1;
};

/// The factorization that `Constrained_quadratic_solver` makes with a model of
/// `SparseLinearAlgebraWithFactorTraits_d`: the package's own models select the
/// factorization they stand for, applied to the lower triangle directly (CHOLMOD's with
/// its block ordering); any other model is used through its interface.
template <class SolverTraits>
struct Constrained_factorization
{
  using type = Solver_traits_factorization<SolverTraits>;
};
template <int UpLo, class Ordering>
struct Constrained_factorization<
  Sparse_cholesky_solver_traits<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, UpLo, Ordering>>>
{
  using type = Simplicial_factorization<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering>>;
};
template <int UpLo, class Ordering>
struct Constrained_factorization<
  Sparse_cholesky_solver_traits<Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, UpLo, Ordering>>>
{
  using type =
    With_ldlt_fallback<Simplicial_factorization<Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering>>>;
};
#ifdef CGAL_QISO_USE_CHOLMOD
template <int UpLo>
struct Constrained_factorization<
  Sparse_cholesky_solver_traits<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, UpLo>>>
{
  using type = With_ldlt_fallback<Cholmod_block_cholesky>;
};
#endif

/// Minimises \f$\frac12 z^T A z - f^T z\f$ subject to \f$C z = d\f$, for a symmetric
/// positive definite \f$A\f$ and any consistent rows \f$C\f$ (dependent ones too), for
/// several right sides \f$(f, d)\f$ at once.
///
/// Method of multipliers: \f$M = A + \rho C^T C\f$ is factorised once (with the
/// factorization `Constrained_factorization` selects for `SolverTraits`), and from the
/// residuals \f$r = f - A z - C^T\lambda\f$, \f$s = d - C z\f$ against the exact system
/// every step solves \f$M\,\delta z = r + \rho C^T s\f$ and sets
/// \f$\lambda \leftarrow \lambda - \rho\,(d - C z)\f$. The multiplier error shrinks by
/// \f$1/(1 + \rho\sigma)\f$ per step, \f$\sigma\f$ the eigenvalues of \f$C A^{-1} C^T\f$ on
/// its range, while the round-off of the stiff factor is refined away, so a few steps reach
/// round-off in both residuals.
///
/// The sparsity pattern (lower triangle, in blocks of two unknowns) is fixed at construction,
/// so that refactorisations with new values of \f$A\f$ reuse the symbolic analysis.
///
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d`
template <class SolverTraits>
class Constrained_quadratic_solver
{
public:
  using Sparse = Eigen::SparseMatrix<double>;

  /// `blocks` blocks of unknowns; `pairs_of` calls its argument with every pair of blocks
  /// (in any order, repeats allowed) that `A` couples; `rows` are the rows of `C`
  /// as (unknown, coefficient) lists without repeated unknowns; `traits` the linear algebra.
  template <class PairsOf>
  Constrained_quadratic_solver(int blocks, PairsOf pairs_of, const std::vector<std::vector<std::pair<int, double>>>& rows,
                               const SolverTraits& traits)
    : size_(2 * Eigen::Index(blocks)), factorization_(make_factorization(traits))
  {
    // Block pattern, compressed by columns: per block column the blocks of larger or equal
    // index it meets. Two passes over the pairs: count, then fill.
    std::vector<int> start(std::size_t(blocks) + 1, 0), below;
    auto count = [&](int i, int j) { ++start[std::size_t(std::min(i, j)) + 1]; };
    auto fill = [&](int i, int j) { below[std::size_t(start[std::size_t(std::min(i, j))]++)] = std::max(i, j); };
    auto all_pairs = [&](auto&& visit) {
      for(int b = 0; b < blocks; ++b) visit(b, b);
      pairs_of(visit);
      for(const auto& row : rows)
        for(const auto& [i, ci] : row)
          for(const auto& [j, cj] : row)
            if(i / 2 <= j / 2) visit(i / 2, j / 2);
    };
    all_pairs(count);
    for(int b = 0; b < blocks; ++b) start[std::size_t(b) + 1] += start[std::size_t(b)];
    below.resize(std::size_t(start.back()));
    all_pairs(fill); // moves start[b] to the end of column b
    std::size_t block_nonzeros = 0;
    for(int b = 0, begin = 0; b < blocks; ++b)
    {
      const int end = start[std::size_t(b)];
      std::sort(below.begin() + begin, below.begin() + end);
      const int distinct = int(std::unique(below.begin() + begin, below.begin() + end) - below.begin() - begin);
      std::copy(below.begin() + begin, below.begin() + begin + distinct, below.begin() + std::ptrdiff_t(block_nonzeros));
      start[std::size_t(b)] = int(block_nonzeros); // now the begin of column b
      block_nonzeros += std::size_t(distinct);
      begin = end;
    }
    start.back() = int(block_nonzeros);
    const std::size_t nonzeros = 4 * block_nonzeros - std::size_t(blocks);
    A_.resize(size_, size_);
    A_.resizeNonZeros(Eigen::Index(nonzeros));
    Eigen::Index k = 0;
    for(int b = 0; b < blocks; ++b)
      for(int c = 0; c < 2; ++c)
      {
        const Eigen::Index column = 2 * Eigen::Index(b) + c;
        A_.outerIndexPtr()[column] = int(k);
        for(int e = start[std::size_t(b)]; e < start[std::size_t(b) + 1]; ++e)
          for(int r = 0, i = below[std::size_t(e)]; r < 2; ++r)
            if(2 * Eigen::Index(i) + r >= column) A_.innerIndexPtr()[k++] = int(2 * i + r);
      }
    A_.outerIndexPtr()[size_] = int(k);
    std::fill(A_.valuePtr(), A_.valuePtr() + nonzeros, 0.0);
    below = std::vector<int>();

    // C, by rows.
    std::vector<Eigen::Triplet<double>> triplets;
    for(std::size_t r = 0; r < rows.size(); ++r)
      for(const auto& [column, value] : rows[r]) triplets.emplace_back(int(r), column, value);
    C_.resize(Eigen::Index(rows.size()), size_);
    C_.setFromTriplets(triplets.begin(), triplets.end());
    C_.makeCompressed();
    for(Eigen::Index r = 0; r < C_.rows(); ++r) C_norm_ = std::max(C_norm_, C_.row(r).cwiseAbs().sum());
  }

  Eigen::Index size() const { return size_; }
  Eigen::Index number_of_constraints() const { return C_.rows(); }

  /// Sets every entry of `A` to zero, for a new assembly with `add()`.
  void clear() { std::fill(A_.valuePtr(), A_.valuePtr() + A_.nonZeros(), 0.0); }
  /// `A(i, j) += value` and `A(j, i) += value` (once for `i == j`); (i, j) in the pattern.
  void add(int i, int j, double value) { A_.valuePtr()[entry(std::max(i, j), std::min(i, j))] += value; }

  /// Factorises \f$A + \rho C^T C\f$, with \f$\rho\f$ `stiffness` times the largest diagonal
  /// entry of `A`. Returns false when it cannot be factorised.
  bool factorize(double stiffness)
  {
    double diagonal = 0;
    Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(size_);
    for(Eigen::Index j = 0; j < size_; ++j)
      for(Sparse::InnerIterator it(A_, j); it; ++it)
      {
        if(it.row() == j) diagonal = std::max(diagonal, it.value());
        row_sums[it.row()] += std::abs(it.value());
        if(it.row() != j) row_sums[j] += std::abs(it.value());
      }
    A_norm_ = size_ > 0 ? row_sums.maxCoeff() : 0.0;
    rho_ = stiffness * (diagonal > 0 ? diagonal : 1.0);
    // M = A + rho C^T C, on the pattern of A.
    M_values_ = Eigen::Map<const Eigen::VectorXd>(A_.valuePtr(), A_.nonZeros());
    for(Eigen::Index r = 0; r < C_.rows(); ++r)
      for(Row_iterator i(C_, r); i; ++i)
        for(Row_iterator j(C_, r); j; ++j)
          if(i.col() >= j.col()) M_values_[entry(int(i.col()), int(j.col()))] += rho_ * i.value() * j.value();
    return factorization_.factorize(
      Lower_triangle(size_, size_, A_.nonZeros(), A_.outerIndexPtr(), A_.innerIndexPtr(), M_values_.data()));
  }

  /// The minimisers `z` for the columns of `f` (forces) and `d` (constraint values).
  /// `residual` gets the largest normwise backward error reached, of the stationarity and of
  /// the constraints; the steps stop at round-off or when they no longer gain. The columns
  /// are solved a few at a time, which keeps the dense work arrays small. Returns false when
  /// a solve with the factorization fails.
  bool solve(const Eigen::MatrixXd& f, const Eigen::MatrixXd& d, Eigen::MatrixXd& z, double& residual)
  {
    constexpr Eigen::Index columns_at_once = 3;
    z.resize(size_, f.cols());
    residual = 0;
    bool solved = true;
    for(Eigen::Index first = 0; first < f.cols() && solved; first += columns_at_once)
    {
      const Eigen::Index k = std::min(columns_at_once, f.cols() - first);
      Eigen::MatrixXd columns;
      double columns_residual = 0;
      solved = solve_columns(f.middleCols(first, k), d.middleCols(first, k), columns, columns_residual);
      z.middleCols(first, k) = columns;
      residual = std::max(residual, columns_residual);
    }
    factorization_.release_workspace();
    return solved;
  }

private:
  using Factorization = typename Constrained_factorization<SolverTraits>::type;
  using Row_iterator = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;

  static Factorization make_factorization(const SolverTraits& traits)
  {
    if constexpr(std::is_constructible<Factorization, const SolverTraits&>::value) return Factorization(traits);
    else return Factorization();
  }

  bool solve_columns(const Eigen::MatrixXd& f, const Eigen::MatrixXd& d, Eigen::MatrixXd& z, double& residual)
  {
    const Eigen::Index k = f.cols();
    z = Eigen::MatrixXd::Zero(size_, k);
    Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(C_.rows(), k);
    Eigen::MatrixXd r(size_, k), s(C_.rows(), k);
    // Per residual (stationarity, feasibility): its round-off and its last value. (On a
    // 400k-triangle roof one step leaves 2e-12 and 1e-9, the next 9e-13 and 3e-15; a third
    // would only take the rows from 3e-15 to 1e-16, at the cost of a pass over the factor.)
    const double round_off[2] = {1e-14, 1e-14};
    double previous[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    residual = 1;
    for(int step = 0; step < 20; ++step)
    {
      r = f;
      r.noalias() -= A_.selfadjointView<Eigen::Lower>() * z;
      add_transposed_rows(-1.0, lambda, r);
      s = d;
      s.noalias() -= C_ * z;
      double worst[2] = {0, 0};
      for(Eigen::Index j = 0; j < k; ++j)
      {
        const double zn = z.col(j).lpNorm<Eigen::Infinity>();
        worst[0] = std::max(worst[0], r.col(j).lpNorm<Eigen::Infinity>() /
                                        std::max(1e-300, A_norm_ * zn + f.col(j).lpNorm<Eigen::Infinity>()));
        if(C_.rows() > 0)
          worst[1] = std::max(worst[1], s.col(j).lpNorm<Eigen::Infinity>() /
                                          std::max(1e-300, C_norm_ * zn + d.col(j).lpNorm<Eigen::Infinity>()));
      }
      residual = std::max(worst[0], worst[1]);
      // Done when each residual is at round-off or gained less than a factor 8 in the last
      // step (its floor): the next step would gain nothing.
      bool done = step > 0;
      for(int i = 0; i < 2; ++i)
      {
        if(!(worst[i] <= round_off[i] || (step > 1 && !(worst[i] < 0.125 * previous[i])))) done = false;
        previous[i] = worst[i];
      }
      if(done) break;
      add_transposed_rows(rho_, s, r);
      if(!factorization_.solve_add(r, z)) return false;
      if(C_.rows() > 0)
      {
        s = d;
        s.noalias() -= C_ * z;
        lambda -= rho_ * s;
      }
    }
    return true;
  }

  /// `x += factor * C^T y`, without a dense temporary.
  void add_transposed_rows(double factor, const Eigen::MatrixXd& y, Eigen::MatrixXd& x) const
  {
    for(Eigen::Index r = 0; r < C_.rows(); ++r)
      for(Row_iterator it(C_, r); it; ++it) x.row(it.col()) += (factor * it.value()) * y.row(r);
  }

  Eigen::Index entry(int row, int column) const
  {
    const int* begin = A_.innerIndexPtr() + A_.outerIndexPtr()[column];
    const int* end = A_.innerIndexPtr() + A_.outerIndexPtr()[column + 1];
    return Eigen::Index(std::lower_bound(begin, end, row) - A_.innerIndexPtr());
  }

  Eigen::Index size_;
  Sparse A_;                 // lower triangle
  Eigen::SparseMatrix<double, Eigen::RowMajor> C_;
  Eigen::VectorXd M_values_; // A + rho C^T C on the pattern of A
  double A_norm_ = 0, C_norm_ = 0, rho_ = 0;
  Factorization factorization_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_SYSTEM_H
