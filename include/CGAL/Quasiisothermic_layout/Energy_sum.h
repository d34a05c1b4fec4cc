// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_ENERGY_SUM_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_ENERGY_SUM_H

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
/// The category of a model of `DifferentiableEnergy`: an energy given by its value and
/// gradient only.
struct Differentiable_energy_tag {};

/// \ingroup PkgQuasiisothermicLayoutRef
/// The category of a model of `LeastSquaresEnergy`: an energy given as a sum of squared
/// residuals, with the sparse Jacobian of the residuals.
struct Least_squares_energy_tag {};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where a model of `LeastSquaresEnergy` writes the nonzero entries of its Jacobian. Rows
/// are numbered within the energy (0 to `number_of_residuals() - 1`), columns are indices
/// of the variable vector. Entries with the same row and column are summed.
class Jacobian_triplets
{
public:
  /// An entry (row, column, value) of the Jacobian.
  using Triplet = Eigen::Triplet<double, int>;

  /// Appends to `storage`, shifting the rows of the energy by `row_offset` (the first row
  /// of the energy in the stacked residuals of an `Energy_sum`).
  Jacobian_triplets(std::vector<Triplet>& storage, std::size_t row_offset)
    : storage_(&storage), row_offset_(row_offset)
  {}

  /// Adds `value` at (`row`, `column`).
  void add(std::size_t row, std::size_t column, double value)
  {
    storage_->emplace_back(int(row_offset_ + row), int(column), value);
  }

  /// Announces that about `n` more entries will be added.
  void reserve(std::size_t n) { storage_->reserve(storage_->size() + n); }

private:
  std::vector<Triplet>* storage_;
  std::size_t row_offset_;
};

namespace internal {

template <class T, class = void>
struct Energy_category
{
  using type = void;
};
template <class T>
struct Energy_category<T, std::void_t<typename T::Category>>
{
  using type = typename T::Category;
};

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
/// What the optimizer does with a term of an `Energy_sum`.
enum class Term_role
{
  /// A condition to be satisfied exactly: its weight stays as given, and the optimizer
  /// converges when every residual of every constraint term is below its tolerance.
  constraint,
  /// A preference: its weight may decay over the iterations (see
  /// `Least_squares_optimizer_options::soft_weight_decay`), so that the constraints end
  /// up satisfied to round-off while the soft terms only steer where they are satisfied.
  soft
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A weighted sum \f$E(x) = \sum_t \lambda_t E_t(x)\f$ of energies over one vector of
/// variables (paper eq. 6). Each term is a model of `LeastSquaresEnergy` (then \f$E_t =
/// \sum_i r_i^2\f$) or of `DifferentiableEnergy`; the sum takes a copy of every energy it
/// is given (energies hold their large data by shared pointer, so copies are cheap).
///
/// `Least_squares_optimizer` minimizes it by Levenberg–Marquardt when every term is a
/// least-squares term, and by L-BFGS otherwise.
class Energy_sum
{
public:
  Energy_sum() = default;

  /// Adds `energy` with weight \f$\lambda\f$ = `weight` and returns the index of the term.
  template <class Energy>
  std::size_t add(Energy energy, double weight = 1.0, Term_role role = Term_role::constraint,
                  std::string name = std::string())
  {
    using Category = typename internal::Energy_category<Energy>::type;
    static_assert(std::is_same<Category, Least_squares_energy_tag>::value ||
                    std::is_same<Category, Differentiable_energy_tag>::value,
                  "an energy must define Category as Least_squares_energy_tag (a model of LeastSquaresEnergy) "
                  "or Differentiable_energy_tag (a model of DifferentiableEnergy)");
    if(!(weight >= 0) || !std::isfinite(weight))
      throw std::invalid_argument("Energy_sum::add: the weight of a term must be finite and non-negative");
    Term t;
    t.energy = std::make_shared<Model<Energy>>(std::move(energy));
    t.weight = weight;
    t.role = role;
    t.name = name.empty() ? "term " + std::to_string(terms_.size()) : std::move(name);
    terms_.push_back(std::move(t));
    return terms_.size() - 1;
  }

  /// Adds every term of `other`, with its weight, role and name.
  void append(const Energy_sum& other) { terms_.insert(terms_.end(), other.terms_.begin(), other.terms_.end()); }

  /// The number of terms.
  std::size_t number_of_terms() const { return terms_.size(); }
  /// The weight \f$\lambda_t\f$ of term `t`.
  double weight(std::size_t t) const { return terms_.at(t).weight; }
  /// Sets the weight of term `t`.
  /// \throws std::invalid_argument when `w` is negative or not finite
  void set_weight(std::size_t t, double w)
  {
    if(!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument("Energy_sum::set_weight: the weight of a term must be finite and non-negative");
    terms_.at(t).weight = w;
  }
  /// Whether term `t` is a constraint or a soft term.
  Term_role role(std::size_t t) const { return terms_.at(t).role; }
  /// The name of term `t`, for reports.
  const std::string& name(std::size_t t) const { return terms_.at(t).name; }
  /// Whether term `t` is a model of `LeastSquaresEnergy`.
  bool is_least_squares(std::size_t t) const { return terms_.at(t).energy->least_squares(); }
  /// Whether every term is a model of `LeastSquaresEnergy`.
  bool has_only_least_squares_terms() const
  {
    for(const Term& t : terms_)
      if(!t.energy->least_squares()) return false;
    return true;
  }
  /// The number of residuals of term `t` (0 for a differentiable term).
  std::size_t number_of_residuals(std::size_t t) const { return terms_.at(t).energy->residuals(); }
  /// The total number of residuals of the least-squares terms.
  std::size_t number_of_residuals() const
  {
    std::size_t n = 0;
    for(const Term& t : terms_) n += t.energy->residuals();
    return n;
  }
  /// The first row of term `t` in the stacked residual vector.
  std::size_t residual_offset(std::size_t t) const
  {
    std::size_t n = 0;
    for(std::size_t k = 0; k < t; ++k) n += terms_[k].energy->residuals();
    return n;
  }

  /// Evaluates every term at `x`, unweighted.
  ///
  /// \param x the variables
  /// \param residuals receives the residuals of the least-squares terms, stacked in term
  ///        order
  /// \param term_energies receives \f$E_t\f$ of every term
  /// \param jacobian if not null, receives the entries of the stacked (unweighted) Jacobian
  /// \param gradient if not null, receives \f$\sum_t \lambda_t \nabla E_t\f$ of the
  ///        differentiable terms only
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& residuals, std::vector<double>& term_energies,
                std::vector<Jacobian_triplets::Triplet>* jacobian, Eigen::VectorXd* gradient) const
  {
    residuals.resize(Eigen::Index(number_of_residuals()));
    term_energies.assign(terms_.size(), 0.0);
    if(jacobian) jacobian->clear();
    if(gradient) gradient->setZero(x.size());
    Eigen::VectorXd term_gradient;
    std::size_t offset = 0;
    for(std::size_t t = 0; t < terms_.size(); ++t)
    {
      const Term& term = terms_[t];
      if(term.energy->least_squares())
      {
        const std::size_t m = term.energy->residuals();
        auto block = residuals.segment(Eigen::Index(offset), Eigen::Index(m));
        if(jacobian)
        {
          Jacobian_triplets sink(*jacobian, offset);
          term.energy->evaluate_residuals(x, block, &sink);
        }
        else
          term.energy->evaluate_residuals(x, block, nullptr);
        term_energies[t] = block.squaredNorm();
        offset += m;
      }
      else if(gradient)
      {
        term_gradient.setZero(x.size());
        term_energies[t] = term.energy->evaluate_value(x, &term_gradient);
        *gradient += term.weight * term_gradient;
      }
      else
        term_energies[t] = term.energy->evaluate_value(x, nullptr);
    }
  }

  /// \f$E(x)\f$ and its gradient: \f$\sum_t \lambda_t\nabla E_t\f$, where a least-squares
  /// term contributes \f$2J_t^T r_t\f$.
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const
  {
    Eigen::VectorXd residuals;
    std::vector<double> term_energies;
    return value_and_gradient(x, gradient, residuals, term_energies);
  }

  /// The same, also returning the residuals and term energies of `evaluate()`.
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Eigen::VectorXd& residuals,
                            std::vector<double>& term_energies) const
  {
    std::vector<Jacobian_triplets::Triplet> jacobian;
    evaluate(x, residuals, term_energies, &jacobian, &gradient);
    std::vector<double> row_weight(std::size_t(residuals.size()));
    std::size_t offset = 0;
    for(std::size_t t = 0; t < terms_.size(); ++t)
    {
      const std::size_t m = terms_[t].energy->residuals();
      std::fill(row_weight.begin() + std::ptrdiff_t(offset), row_weight.begin() + std::ptrdiff_t(offset + m),
                terms_[t].weight);
      offset += m;
    }
    for(const auto& e : jacobian)
      gradient[e.col()] += 2 * row_weight[std::size_t(e.row())] * residuals[e.row()] * e.value();
    return total(term_energies);
  }

  /// \f$\sum_t \lambda_t E_t\f$ for the term energies `term_energies`.
  double total(const std::vector<double>& term_energies) const
  {
    double e = 0;
    for(std::size_t t = 0; t < terms_.size(); ++t) e += terms_[t].weight * term_energies[t];
    return e;
  }

private:
  struct Concept
  {
    virtual ~Concept() = default;
    virtual bool least_squares() const = 0;
    virtual std::size_t residuals() const = 0;
    virtual void evaluate_residuals(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r,
                                    Jacobian_triplets* J) const = 0;
    virtual double evaluate_value(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const = 0;
  };

  template <class Energy, class Category = typename Energy::Category>
  struct Model;

  template <class Energy>
  struct Model<Energy, Least_squares_energy_tag> : Concept
  {
    explicit Model(Energy e) : energy(std::move(e)) {}
    bool least_squares() const override { return true; }
    std::size_t residuals() const override { return energy.number_of_residuals(); }
    void evaluate_residuals(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r,
                            Jacobian_triplets* J) const override
    {
      energy.evaluate(x, r, J);
    }
    double evaluate_value(const Eigen::VectorXd&, Eigen::VectorXd*) const override { return 0; }
    Energy energy;
  };

  template <class Energy>
  struct Model<Energy, Differentiable_energy_tag> : Concept
  {
    explicit Model(Energy e) : energy(std::move(e)) {}
    bool least_squares() const override { return false; }
    std::size_t residuals() const override { return 0; }
    void evaluate_residuals(const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>, Jacobian_triplets*) const override {}
    double evaluate_value(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const override
    {
      return energy.evaluate(x, gradient);
    }
    Energy energy;
  };

  struct Term
  {
    std::shared_ptr<const Concept> energy;
    double weight = 1;
    Term_role role = Term_role::constraint;
    std::string name;
  };

  std::vector<Term> terms_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_ENERGY_SUM_H
