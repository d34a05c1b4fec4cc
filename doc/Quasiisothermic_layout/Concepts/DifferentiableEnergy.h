// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgQuasiisothermicLayoutConcepts
\cgalConcept

A `DifferentiableEnergy` is a continuously differentiable energy \f$E(x)\f$ over a vector of
variables given by its value and gradient only, for energies with no residual form (a
barrier, a log-sum, a user's cost). `CGAL::Quasiisothermic_layout::Least_squares_optimizer`
minimizes a sum containing one by L-BFGS; see `LeastSquaresEnergy` for the energies that
also allow Gauss–Newton steps, and for the convention on the variables.

Models must be copy constructible.

\sa `LeastSquaresEnergy`
\sa `CGAL::Quasiisothermic_layout::Energy_sum`
*/
class DifferentiableEnergy
{
public:
  /// \name Types
  /// @{

  /// `CGAL::Quasiisothermic_layout::Differentiable_energy_tag`.
  typedef unspecified_type Category;

  /// @}

  /// \name Operations
  /// @{

  /*!
  Returns \f$E(x)\f$ and, if `gradient` is not null, adds \f$\nabla E(x)\f$ to `*gradient`
  (which has the size of `x` and is zero on entry).
  */
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const;

  /// @}
};
