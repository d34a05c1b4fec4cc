// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SPARSE_CHOLESKY_SOLVER_TRAITS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SPARSE_CHOLESKY_SOLVER_TRAITS_H

#include <CGAL/Eigen_matrix.h>
#include <CGAL/Eigen_sparse_matrix.h>
#include <CGAL/Eigen_vector.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef CGAL_QISO_USE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A model of `SparseLinearAlgebraWithFactorTraits_d` over an Eigen
/// sparse Cholesky factorization that keeps the symbolic analysis (fill-reducing ordering
/// and elimination tree) as long as the sparsity pattern of the matrix does not change.
///
/// `CGAL::Eigen_solver_traits::factor()` calls `compute()`, i.e. it redoes the ordering on
/// every call. A Newton solver factorizes matrices of one fixed pattern many times; this
/// model calls `analyzePattern()` once and then only `factorize()`. It is otherwise used as
/// `CGAL::Eigen_solver_traits`.
///
/// \tparam EigenCholesky an Eigen sparse Cholesky solver with `analyzePattern()` and
///         `factorize()`: `Eigen::SimplicialLDLT`, `Eigen::SimplicialLLT`, or
///         `Eigen::CholmodSupernodalLLT` (see `Cholmod_supernodal_solver_traits`).
///
/// \cgalModels `SparseLinearAlgebraWithFactorTraits_d`
template <class EigenCholesky = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>
class Sparse_cholesky_solver_traits
{
public:
  using Solver = EigenCholesky;               ///< the Eigen solver
  using NT = typename EigenCholesky::Scalar;  ///< the number type
  /// The matrix is filled completely (both triangles); the factorization reads one.
  using Matrix = CGAL::Eigen_sparse_matrix<NT>;
  using Vector = CGAL::Eigen_vector<NT>;           ///< the vector type
  using Eigen_matrix = typename Matrix::EigenType; ///< the Eigen matrix inside `Matrix`

  Sparse_cholesky_solver_traits() : solver_(std::make_shared<EigenCholesky>()) { internal_quiet(*solver_); }

  /// The Eigen solver, for its own options.
  EigenCholesky& solver() { return *solver_; }

  /// Factorizes `A`; reuses the symbolic analysis of the previous call when `A` has the
  /// same sparsity pattern. `D` is set to 1 (no homogeneous scaling).
  bool factor(const Matrix& A, NT& D)
  {
    D = 1;
    const Eigen_matrix& M = A.eigen_object();
    if(!same_pattern(M))
    {
      solver_->analyzePattern(M);
      ++symbolic_analyses_;
      if(solver_->info() != Eigen::Success)
      {
        pattern_valid_ = false;
        return false;
      }
      remember_pattern(M);
    }
    solver_->factorize(M);
    ++numeric_factorizations_;
    return solver_->info() == Eigen::Success;
  }

  /// Solves with the last factorization.
  bool linear_solver(const Vector& B, Vector& X)
  {
    X = solver_->solve(B.eigen_object());
    return solver_->info() == Eigen::Success;
  }

  /// Factorizes `A` and solves `A X = B`.
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D)
  {
    return factor(A, D) && linear_solver(B, X);
  }

  /// The number of symbolic analyses (orderings) done so far.
  std::size_t symbolic_analyses() const { return symbolic_analyses_; }
  /// The number of numeric factorizations done so far.
  std::size_t numeric_factorizations() const { return numeric_factorizations_; }

  /// A short name of the factorization, for reports.
  static std::string name();

private:
  // A failed factorization is reported through the return value; CHOLMOD would also
  // print a warning.
  template <class S> static void internal_quiet(S&) {}
#ifdef CGAL_QISO_USE_CHOLMOD
  template <class M, int U> static void internal_quiet(Eigen::CholmodSupernodalLLT<M, U>& s) { s.cholmod().print = 0; }
#endif

  bool same_pattern(const Eigen_matrix& M) const
  {
    if(!pattern_valid_ || M.rows() != rows_ || M.outerSize() + 1 != Eigen::Index(outer_.size()) ||
       M.nonZeros() != Eigen::Index(inner_.size()))
      return false;
    for(std::size_t i = 0; i < outer_.size(); ++i)
      if(M.outerIndexPtr()[i] != outer_[i]) return false;
    for(std::size_t i = 0; i < inner_.size(); ++i)
      if(M.innerIndexPtr()[i] != inner_[i]) return false;
    return true;
  }
  void remember_pattern(const Eigen_matrix& M)
  {
    rows_ = M.rows();
    outer_.assign(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1);
    inner_.assign(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros());
    pattern_valid_ = true;
  }

  std::shared_ptr<EigenCholesky> solver_;
  bool pattern_valid_ = false;
  Eigen::Index rows_ = 0;
  std::vector<typename Eigen_matrix::StorageIndex> outer_, inner_;
  std::size_t symbolic_analyses_ = 0, numeric_factorizations_ = 0;
};

namespace internal {
template <class S> struct Cholesky_name { static std::string get() { return "Eigen sparse Cholesky"; } };
template <class M, int U, class O> struct Cholesky_name<Eigen::SimplicialLDLT<M, U, O>>
{ static std::string get() { return "Eigen SimplicialLDLT"; } };
template <class M, int U, class O> struct Cholesky_name<Eigen::SimplicialLLT<M, U, O>>
{ static std::string get() { return "Eigen SimplicialLLT"; } };
#ifdef CGAL_QISO_USE_CHOLMOD
template <class M, int U> struct Cholesky_name<Eigen::CholmodSupernodalLLT<M, U>>
{ static std::string get() { return "CHOLMOD supernodal LLT"; } };
#endif
} // namespace internal

template <class EigenCholesky>
std::string Sparse_cholesky_solver_traits<EigenCholesky>::name()
{
  return internal::Cholesky_name<EigenCholesky>::get();
}

/// \ingroup PkgQuasiisothermicLayoutRef
/// Eigen's simplicial LDL^T with the symbolic analysis kept across factorizations.
using Simplicial_ldlt_solver_traits = Sparse_cholesky_solver_traits<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>;

#if defined(CGAL_QISO_USE_CHOLMOD) || defined(DOXYGEN_RUNNING)
/// \ingroup PkgQuasiisothermicLayoutRef
/// CHOLMOD's supernodal LL^T (through Eigen's CholmodSupport): `cholmod_analyze` once,
/// `cholmod_factorize` per call. Available when `CGAL_QISO_USE_CHOLMOD` is defined (the
/// package's CMake defines it when SuiteSparse is found).
using Cholmod_supernodal_solver_traits =
  Sparse_cholesky_solver_traits<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>>;
/// \ingroup PkgQuasiisothermicLayoutRef
/// The sparse Cholesky the package uses by default: CHOLMOD when it is available, Eigen's
/// simplicial LDL^T otherwise.
using Default_sparse_cholesky_solver_traits = Cholmod_supernodal_solver_traits;
#else
using Default_sparse_cholesky_solver_traits = Simplicial_ldlt_solver_traits;
#endif

namespace internal {

// Counters and names for any model of SparseLinearAlgebraWithFactorTraits_d: the package's
// own traits count their work; others (e.g. CGAL::Eigen_solver_traits) are counted by the
// caller.
template <class T, class = void> struct Has_factorization_counters : std::false_type {};
template <class T>
struct Has_factorization_counters<T, std::void_t<decltype(std::declval<const T&>().symbolic_analyses())>>
  : std::true_type {};

template <class T, class = void> struct Solver_traits_name
{ static std::string get() { return "SparseLinearAlgebraWithFactorTraits_d model"; } };
template <class T> struct Solver_traits_name<T, std::void_t<decltype(T::name())>>
{ static std::string get() { return T::name(); } };

} // namespace internal

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SPARSE_CHOLESKY_SOLVER_TRAITS_H
