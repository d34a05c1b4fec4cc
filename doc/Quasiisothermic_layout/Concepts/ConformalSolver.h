// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

/*!
\ingroup PkgQuasiisothermicLayoutConcepts
\cgalConcept

A `ConformalSolver` computes a discrete conformal change of metric with prescribed angle
sums: given a triangle mesh with edge lengths \f$l_{ij}\f$ and a target angle sum
\f$\Theta_i\f$ at every vertex, it finds log scale factors \f$u_i\f$ such that the triangles
with the lengths \f$\tilde l_{ij} = e^{(u_i+u_j)/2}\,l_{ij}\f$ have angle sum \f$\Theta_i\f$ at
every vertex (Springborn, Schr&ouml;der, Pinkall 2008). `Quasiisothermic_parameterization`
calls it with \f$2\pi\f$ at ordinary interior vertices, \f$2\pi - k\pi\f$ at cones and the
curvature-aligned boundary angles \f$\theta_j\f$ at boundary vertices, then lays the mesh out
with the new lengths; a model can use another method (another energy, another linear
algebra, a GPU) as long as it meets the postconditions below.

The targets satisfy the Gauss-Bonnet relation \f$\sum_i \Theta_i = \pi\,|F|\f$, so the
solution is determined up to \f$u \mapsto u + c\f$; a model may return any representative.

\cgalHasModel `CGAL::Quasiisothermic_layout::Discrete_conformal_map_solver<TriangleMesh, SolverTraits>`

\sa `CGAL::Quasiisothermic_layout::Quasiisothermic_parameterization`
*/
class ConformalSolver
{
public:
  /// \name Creation
  /// @{

  /// Default constructor: `Quasiisothermic_parameterization` default-constructs its solver
  /// unless one is passed to it. Models must also be copy-constructible.
  ConformalSolver();

  /// @}

  /// \name Operations
  /// @{

  /*!
  Solves for the log scale factors on `tm`. `TriangleMesh` is the mesh type of the
  `Quasiisothermic_parameterization` the solver is plugged into (a model of `FaceListGraph`
  and `EdgeListGraph` whose faces are triangles); a model may be written for one mesh type
  (as `Discrete_conformal_map_solver<TriangleMesh>` is) or for any.

  \tparam EdgeLengthMap a readable property map from edges to `double`: \f$l_{ij} > 0\f$,
          satisfying the triangle inequality in every face
  \tparam VertexAngleMap a readable property map from vertices to `double`: \f$\Theta_i\f$
  \tparam VertexLogScaleMap a read-write property map from vertices to `double`: read as the
          initial guess (zero when the caller has none), written with the solution

  \post every vertex's angle sum in the new metric is within the model's tolerance of its
        target (`Discrete_conformal_map_solver` defaults to \f$10^{-10}\f$ rad), and every
        triangle of the new metric satisfies the triangle inequality.
  \returns what the solve did: iterations, final and initial max angle error, factorizations,
        seconds and a name of the method for reports.
  \throws a `std::exception` with a one-line message (`Conformal_map_error` for the package's
        model) when the postcondition cannot be met; the log scale map may then hold the
        initial guess or any partial result, and the caller must not use it.
  */
  template <class EdgeLengthMap, class VertexAngleMap, class VertexLogScaleMap>
  CGAL::Quasiisothermic_layout::Conformal_solve_report
  solve(const TriangleMesh& tm, EdgeLengthMap lengths, VertexAngleMap target_angle_sums, VertexLogScaleMap log_scale);

  /// A short description of the method and its linear algebra, for reports.
  std::string name() const;

  /// @}

  /// \name Optional
  /// When the solve on the input connectivity fails, `Quasiisothermic_parameterization`
  /// repeats it on an intrinsic Delaunay triangulation with its own Newton solver. That
  /// solver factorizes with the linear algebra of the model: the object `solver_traits()`
  /// returns when the model has it, else a default-constructed `Solver_traits` when the model
  /// has that type, else `CGAL::Quasiisothermic_layout::Default_sparse_cholesky_solver_traits`.
  /// @{

  /// The linear algebra: a model of `SparseLinearAlgebraWithFactorTraits_d` for symmetric
  /// positive definite matrices whose sparsity pattern may change between factorizations.
  typedef unspecified_type Solver_traits;

  /// The linear algebra object, which the intrinsic Delaunay solve then uses (and whose
  /// counters, if it has any, it advances).
  Solver_traits& solver_traits();

  /// @}
};
