// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgQuasiisothermicLayoutConcepts
\cgalConcept

A `LeastSquaresEnergy` is an energy over a vector of variables \f$x\in\mathbb{R}^n\f$ given
as a sum of squared residuals, \f$E(x) = \sum_i r_i(x)^2\f$, with the sparse Jacobian of the
residuals. It is what `CGAL::Quasiisothermic_layout::Least_squares_optimizer` needs for
Gauss–Newton and Levenberg–Marquardt steps; an energy that has no residual form is a
`DifferentiableEnergy` instead.

The two concepts are told apart by the nested type `Category`, as iterator categories
are: an `Energy_sum` accepts models of either, and the optimizer runs
Levenberg–Marquardt when every term is a least-squares energy and L-BFGS otherwise (taking
the gradient of a least-squares energy as \f$2J^Tr\f$). A tag rather than optional members
keeps the contract explicit: a model states which of the two it fulfils.

For the S-isothermic optimisation the variables are the vertex coordinates, coordinate
\f$k\f$ of vertex \f$v\f$ being `x[3 * get(vertex_index_map, v) + k]`; a model may use any
layout that the caller agrees on. Residuals are best made dimensionless (for instance
lengths over a local edge length), so that weights do not depend on the scale of the
mesh.

Models must be copy constructible; `Energy_sum` keeps a copy. Large shared data (an AABB
tree) should be held by shared pointer so that copies are cheap.

\cgalHasModel `CGAL::Quasiisothermic_layout::Planarity_energy`
\cgalHasModel `CGAL::Quasiisothermic_layout::Incircle_energy`
\cgalHasModel `CGAL::Quasiisothermic_layout::Touching_incircles_energy`
\cgalHasModel `CGAL::Quasiisothermic_layout::Closeness_energy<GeomTraits>`
\cgalHasModel `CGAL::Quasiisothermic_layout::Displacement_energy`
\cgalHasModel `CGAL::Quasiisothermic_layout::Fairness_energy`

\sa `DifferentiableEnergy`
\sa `CGAL::Quasiisothermic_layout::Energy_sum`
*/
class LeastSquaresEnergy
{
public:
  /// \name Types
  /// @{

  /// `CGAL::Quasiisothermic_layout::Least_squares_energy_tag`.
  typedef unspecified_type Category;

  /// @}

  /// \name Operations
  /// @{

  /// The number \f$m\f$ of residuals. It must not change between calls.
  std::size_t number_of_residuals() const;

  /*!
  Writes the residuals \f$r_0(x), \ldots, r_{m-1}(x)\f$ into `residuals` (of size \f$m\f$) and,
  if `jacobian` is not null, the nonzero entries \f$\partial r_i/\partial x_j\f$ through
  `jacobian->add(i, j, value)` (rows numbered within this energy; entries with the same
  row and column are summed).

  The set of entries written should be the same at every call, whatever their values
  (write zeros rather than skipping them): the optimizer then keeps the symbolic
  factorization of its normal equations across iterations. The residual values must not
  depend on whether the Jacobian is requested. Calls may come from one thread at a time
  only, but a model may use threads inside.
  */
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> residuals,
                CGAL::Quasiisothermic_layout::Jacobian_triplets* jacobian) const;

  /// @}
};
