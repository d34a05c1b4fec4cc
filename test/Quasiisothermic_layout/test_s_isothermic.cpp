// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The S-isothermic optimisation: Jacobians and gradients against finite differences,
// zeros on exactly S-isothermic meshes, invariance, the optimizer on user energies, the
// whole optimisation on curvature-line grids of analytic surfaces (against the exact
// surfaces and the bounds), the incircles, and the warning of a failed optimisation.

#include <CGAL/Quasiisothermic_layout/Closeness_energy.h>
#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/Least_squares_optimizer.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/S_isothermic_energies.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>

#include "quad_grids.h"
#include "reference_surfaces.h"


#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>


namespace QL = CGAL::Quasiisothermic_layout;
using Quad_grids::Kernel;
using Quad_grids::Mesh;
using Quad_grids::Point_3;
using Quad_grids::Vec3;

namespace {

constexpr double pi = Reference_surfaces::pi;

Eigen::VectorXd positions(const Mesh& m)
{
  Eigen::VectorXd x(3 * Eigen::Index(m.number_of_vertices()));
  for(auto v : m.vertices())
  {
    const Point_3& p = m.point(v);
    x.segment<3>(3 * Eigen::Index(v.idx())) << p.x(), p.y(), p.z();
  }
  return x;
}

double mean_edge_length(const Mesh& m)
{
  double sum = 0;
  for(auto e : m.edges()) sum += std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))));
  return sum / double(m.number_of_edges());
}

double bbox_diagonal(const Mesh& m)
{
  const auto b = CGAL::bbox_3(m.points().begin(), m.points().end());
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

void perturb(Mesh& m, double fraction, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = fraction * mean_edge_length(m);
  for(auto v : m.vertices())
  {
    const Point_3& p = m.point(v);
    m.point(v) = Point_3(p.x() + a * u(rng), p.y() + a * u(rng), p.z() + a * u(rng));
  }
}

template <class Energy>
Eigen::VectorXd residuals(const Energy& e, const Eigen::VectorXd& x)
{
  Eigen::VectorXd r(Eigen::Index(e.number_of_residuals()));
  e.evaluate(x, r, nullptr);
  return r;
}

template <class Energy>
Eigen::MatrixXd jacobian(const Energy& e, const Eigen::VectorXd& x)
{
  std::vector<QL::Jacobian_triplets::Triplet> triplets;
  QL::Jacobian_triplets sink(triplets, 0);
  Eigen::VectorXd r(Eigen::Index(e.number_of_residuals()));
  e.evaluate(x, r, &sink);
  Eigen::SparseMatrix<double> J(r.size(), x.size());
  J.setFromTriplets(triplets.begin(), triplets.end());
  // The values must not depend on whether the Jacobian is asked for.
  EXPECT_LE((r - residuals(e, x)).cwiseAbs().maxCoeff(), 1e-15 * (1 + r.cwiseAbs().maxCoeff()));
  return Eigen::MatrixXd(J);
}

// max |J - J_fd| / max |J| with central differences of step h.
template <class Energy>
double jacobian_error(const Energy& e, const Eigen::VectorXd& x, double h)
{
  const Eigen::MatrixXd J = jacobian(e, x);
  Eigen::MatrixXd F(J.rows(), J.cols());
  for(Eigen::Index j = 0; j < x.size(); ++j)
  {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    F.col(j) = (residuals(e, xp) - residuals(e, xm)) / (2 * h);
  }
  return (J - F).cwiseAbs().maxCoeff() / std::max(1e-300, J.cwiseAbs().maxCoeff());
}

// A mesh with quads, two triangles (a quad split along a diagonal) and a hexagon (two
// quads joined), on Enneper's surface, with random perturbation.
Mesh mixed_face_mesh(unsigned seed)
{
  Mesh m = Quad_grids::isothermic_chart_grid("enneper", 60);
  // Join two inner quads into a hexagon, split another into two triangles.
  Mesh::Halfedge_index join = Mesh::null_halfedge(), split = Mesh::null_halfedge();
  for(auto h : m.halfedges())
  {
    if(m.is_border(h) || m.is_border(m.opposite(h))) continue;
    const auto f = m.face(h), g = m.face(m.opposite(h));
    if(!QL::internal::is_inner_quad(f, m) || !QL::internal::is_inner_quad(g, m)) continue;
    if(join == Mesh::null_halfedge()) join = h;
    else if(m.face(h) != m.face(join) && m.face(m.opposite(h)) != m.face(join) &&
            m.face(h) != m.face(m.opposite(join)) && m.face(m.opposite(h)) != m.face(m.opposite(join)))
    {
      split = h;
      break;
    }
  }
  EXPECT_NE(split, Mesh::null_halfedge());
  const auto split_face = m.face(split);
  CGAL::Euler::join_face(join, m);
  const auto h0 = m.halfedge(split_face);
  CGAL::Euler::split_face(h0, m.next(m.next(h0)), m);
  m.collect_garbage();
  perturb(m, 0.02, seed);
  return m;
}

// Triangulates every face of a polygon mesh as a fan (for a reference surface that the
// vertices lie on exactly).
Mesh fan_triangulation(const Mesh& m)
{
  Mesh t;
  for(auto v : m.vertices()) t.add_vertex(m.point(v));
  for(auto f : m.faces())
  {
    std::vector<Mesh::Vertex_index> vs;
    for(auto v : CGAL::vertices_around_face(m.halfedge(f), m)) vs.push_back(Mesh::Vertex_index(v.idx()));
    for(std::size_t k = 1; k + 1 < vs.size(); ++k) t.add_face(vs[0], vs[k], vs[k + 1]);
  }
  return t;
}

Mesh reference_triangle_mesh(const std::string& name, int vertices = 3000)
{
  Mesh t;
  Reference_surfaces::copy_to_polygon_mesh(Reference_surfaces::make_reference_mesh(name, vertices), t);
  return t;
}

// Every residual of the three S-isothermic energies on all faces and edges.
double largest_s_isothermic_residual(const Mesh& m)
{
  const Eigen::VectorXd x = positions(m);
  double r = 0;
  r = std::max(r, residuals(QL::Planarity_energy(m), x).cwiseAbs().maxCoeff());
  r = std::max(r, residuals(QL::Incircle_energy(m), x).cwiseAbs().maxCoeff());
  const QL::Touching_incircles_energy touch(m);
  if(touch.number_of_residuals() > 0) r = std::max(r, residuals(touch, x).cwiseAbs().maxCoeff());
  return r;
}

std::string describe(const QL::S_isothermic_report& r)
{
  char text[512];
  std::snprintf(text, sizeof text,
                "%zu quads (%zu inner): planarity %.2e -> %.2e, incircle %.2e -> %.2e, touch %.2e -> %.2e; distance "
                "%.2e -> %.2e, moved %.2e of the diagonal; %d iterations, %d factorizations, %.2f s",
                r.quads, r.inner_quads, r.before.planarity.max, r.after.planarity.max, r.before.incircle.max,
                r.after.incircle.max, r.before.touch.max, r.after.touch.max, r.max_distance_before,
                r.max_distance_after, r.max_displacement, r.optimization.iterations, r.optimization.factorizations,
                r.seconds);
  return text;
}

// The checks every optimised mesh must pass, on top of the per-surface distance bound.
void expect_s_isothermic(const Mesh& m, const QL::S_isothermic_report& r, double max_distance)
{
  SCOPED_TRACE(describe(r));
  EXPECT_TRUE(r.optimization.converged) << r.optimization.stop_reason;
  EXPECT_GT(r.inner_quads, 0u);
  EXPECT_LE(r.after.planarity.max, 1e-6);
  EXPECT_LE(r.after.incircle.max, 1e-6);
  EXPECT_LE(r.after.touch.max, 1e-6);
  EXPECT_LE(r.max_distance_after, max_distance);
  // The energy never increases, and the S-isothermic part falls by many orders.
  const auto& E = r.optimization.energy_history;
  for(std::size_t k = 1; k < E.size(); ++k) EXPECT_LE(E[k], E[k - 1]) << "iteration " << k;
  const auto& S = r.optimization.constraint_energy_history;
  EXPECT_LE(S.back(), 1e-12 * std::max(S.front(), 1e-20) + 1e-20);
  // Every face has an incircle (the whole mesh is optimised, not only inner quads).
  EXPECT_EQ(r.faces_with_incircle, r.faces);
  EXPECT_EQ(QL::compute_incircles(m, 1e-5).size(), r.faces);
}

} // namespace

// ---------------------------------------------------------------------------------------
// Test meshes.
// ---------------------------------------------------------------------------------------

TEST(TestMeshes, QuadricCoordinatesAreIsothermic)
{
  // Conformal (|Xs| = |Xt|, Xs . Xt = 0) and curvature lines (II(Xs, Xt) = 0), by finite
  // differences of the numerically inverted coordinates.
  for(int which = 0; which < 2; ++which)
  {
    const Quad_grids::Isothermic_quadric Q = which == 0 ? Quad_grids::paraboloid_quadric() : Quad_grids::ellipsoid_quadric();
    const double sh = which == 0 ? 0.8 * Q.s_of(pi / 2) : Q.s_of(pi / 2 + 0.95);
    const double th = which == 0 ? Q.t_of(0.7) : 0.8 * Q.t_of(pi);
    double conformal = 0, orthogonal = 0, second = 0;
    for(int i = 0; i <= 6; ++i)
      for(int j = 0; j <= 6; ++j)
      {
        const double s = -sh + 2 * sh * i / 6, t = -th + 2 * th * j / 6, h = 1e-4;
        auto X = [&](double a, double b) { return Q.position(a, b); };
        const Vec3 Xs = (X(s + h, t) - X(s - h, t)) / (2 * h), Xt = (X(s, t + h) - X(s, t - h)) / (2 * h);
        const Vec3 Xst = (X(s + h, t + h) - X(s + h, t - h) - X(s - h, t + h) + X(s - h, t - h)) / (4 * h * h);
        const Vec3 n = Xs.cross(Xt).normalized();
        conformal = std::max(conformal, std::abs(Xs.squaredNorm() - Xt.squaredNorm()) / Xs.squaredNorm());
        orthogonal = std::max(orthogonal, std::abs(Xs.dot(Xt)) / Xs.squaredNorm());
        second = std::max(second, std::abs(Xst.dot(n)) / Xs.norm());
        // On the quadric.
        const Vec3 p = X(s, t);
        if(which == 0)
          EXPECT_NEAR(p.z(), 2 * p.x() * p.x() + p.y() * p.y(), 1e-13);
        else
          EXPECT_NEAR(p.x() * p.x() / 2.25 + p.y() * p.y() / (1.35 * 1.35) + p.z() * p.z() / 0.5625, 1.0, 1e-13);
      }
    EXPECT_LE(conformal, 1e-6);
    EXPECT_LE(orthogonal, 1e-6);
    EXPECT_LE(second, 1e-6);
  }
}

// ---------------------------------------------------------------------------------------
// Derivatives.
// ---------------------------------------------------------------------------------------

TEST(Energies, JacobiansMatchFiniteDifferences)
{
  const Mesh m = mixed_face_mesh(3);
  const Eigen::VectorXd x = positions(m);
  const double h = 1e-6 * mean_edge_length(m);
  std::size_t triangles = 0, hexagons = 0;
  for(auto f : m.faces()) triangles += m.degree(f) == 3, hexagons += m.degree(f) == 6;
  ASSERT_EQ(triangles, 2u);
  ASSERT_EQ(hexagons, 1u);

  const QL::Planarity_energy diagonal(m), volume(m, QL::Planarity_measure::tetrahedron_volume);
  EXPECT_EQ(diagonal.number_of_larger_polygons(), 1u);
  EXPECT_EQ(diagonal.number_of_residuals(), diagonal.number_of_quads() + 3); // a hexagon: 6 - 3
  EXPECT_LE(jacobian_error(diagonal, x, h), 1e-6);
  EXPECT_LE(jacobian_error(volume, x, h), 1e-6);
  EXPECT_LE(jacobian_error(QL::Incircle_energy(m), x, h), 1e-6);
  const QL::Touching_incircles_energy touch(m);
  EXPECT_GT(touch.number_of_residuals(), 0u);
  EXPECT_LE(jacobian_error(touch, x, h), 1e-6);
  EXPECT_LE(jacobian_error(QL::Fairness_energy(m), x, h), 1e-6);
  EXPECT_LE(jacobian_error(QL::Displacement_energy(m), x, h), 1e-6);

  // Closeness to a coarse triangulation of the exact surface, the quad vertices being off
  // it; border vertices near its border follow the border.
  const Mesh reference = reference_triangle_mesh("enneper", 300);
  const QL::Closeness_energy<Kernel> closeness(m, reference, 10.0);
  EXPECT_GT(closeness.number_of_vertices_on_boundary_curve(), 0u);
  EXPECT_LE(jacobian_error(closeness, x, h), 1e-6);
}

namespace {

// A user's energy with no residual form: sum_i log cosh(x_i - a_i) + 0.1 (sum_i (x_i - a_i))^4,
// zero exactly at x = a.
struct Log_cosh_energy
{
  using Category = QL::Differentiable_energy_tag;
  Eigen::VectorXd a;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const
  {
    const Eigen::VectorXd d = x - a;
    const double s = d.sum();
    double value = 0.1 * std::pow(s, 4);
    for(Eigen::Index i = 0; i < d.size(); ++i) value += std::log(std::cosh(d[i]));
    if(gradient)
      for(Eigen::Index i = 0; i < d.size(); ++i) (*gradient)[i] += std::tanh(d[i]) + 0.4 * s * s * s;
    return value;
  }
};

// Rosenbrock's function as residuals: 10 (x1 - x0^2), 1 - x0.
// Rosenbrock's valley, as residuals (steepness * (x1 - x0^2), 1 - x0): the larger the
// steepness, the narrower the curved valley to the minimum at (1, 1).
struct Rosenbrock_energy
{
  using Category = QL::Least_squares_energy_tag;
  double steepness = 10;
  std::size_t number_of_residuals() const { return 2; }
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, QL::Jacobian_triplets* J) const
  {
    r[0] = steepness * (x[1] - x[0] * x[0]);
    r[1] = 1 - x[0];
    if(J)
    {
      J->add(0, 0, -2 * steepness * x[0]);
      J->add(0, 1, steepness);
      J->add(1, 0, -1);
    }
  }
};

// Residuals x - target (all variables).
struct Target_energy
{
  using Category = QL::Least_squares_energy_tag;
  Eigen::VectorXd target;
  std::size_t number_of_residuals() const { return std::size_t(target.size()); }
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, QL::Jacobian_triplets* J) const
  {
    r = x - target;
    if(J)
      for(Eigen::Index i = 0; i < x.size(); ++i) J->add(std::size_t(i), std::size_t(i), 1.0);
  }
};

// One linear residual: sum of the variables minus c.
struct Sum_energy
{
  using Category = QL::Least_squares_energy_tag;
  double c;
  std::size_t number_of_residuals() const { return 1; }
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, QL::Jacobian_triplets* J) const
  {
    r[0] = x.sum() - c;
    if(J)
      for(Eigen::Index i = 0; i < x.size(); ++i) J->add(0, std::size_t(i), 1.0);
  }
};

double gradient_error(const QL::Energy_sum& sum, const Eigen::VectorXd& x, double h)
{
  Eigen::VectorXd g;
  sum.value_and_gradient(x, g);
  Eigen::VectorXd f(x.size()), r;
  std::vector<double> t;
  for(Eigen::Index j = 0; j < x.size(); ++j)
  {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    sum.evaluate(xp, r, t, nullptr, nullptr);
    const double ep = sum.total(t);
    sum.evaluate(xm, r, t, nullptr, nullptr);
    f[j] = (ep - sum.total(t)) / (2 * h);
  }
  return (g - f).cwiseAbs().maxCoeff() / std::max(1e-300, g.cwiseAbs().maxCoeff());
}

} // namespace

TEST(Energies, GradientsMatchFiniteDifferences)
{
  // A weighted sum of least-squares terms (gradient 2 w J^T r) and a differentiable one.
  const Mesh m = mixed_face_mesh(5);
  const Eigen::VectorXd x = positions(m);
  QL::Energy_sum sum;
  sum.add(QL::Planarity_energy(m), 2.0);
  sum.add(QL::Incircle_energy(m), 0.5);
  sum.add(QL::Touching_incircles_energy(m), 3.0);
  Eigen::VectorXd a = x;
  for(Eigen::Index i = 0; i < a.size(); ++i) a[i] += 0.1 * std::sin(double(i));
  sum.add(Log_cosh_energy{a}, 0.7, QL::Term_role::soft);
  EXPECT_FALSE(sum.has_only_least_squares_terms());
  EXPECT_LE(gradient_error(sum, x, 1e-6 * mean_edge_length(m)), 1e-6);
}

// ---------------------------------------------------------------------------------------
// Exact configurations.
// ---------------------------------------------------------------------------------------

TEST(Energies, PlanarTangentialQuadHasZeroResiduals)
{
  const Vec3 centre(0.3, -1.2, 2.0), e1 = Vec3(1, 2, 2).normalized(), e2 = Vec3(2, -1, 0).normalized();
  const auto q = Quad_grids::tangential_polygon(centre, e1, e2, 0.8, {0.3, 1.9, 3.3, 4.9});
  Mesh m;
  std::vector<Mesh::Vertex_index> v;
  for(const Vec3& p : q) v.push_back(m.add_vertex(Point_3(p.x(), p.y(), p.z())));
  m.add_face(v);
  const Eigen::VectorXd x = positions(m);
  EXPECT_LE(std::abs(residuals(QL::Planarity_energy(m), x)[0]), 1e-14);
  EXPECT_LE(std::abs(residuals(QL::Planarity_energy(m, QL::Planarity_measure::tetrahedron_volume), x)[0]), 1e-14);
  EXPECT_LE(std::abs(residuals(QL::Incircle_energy(m), x)[0]), 1e-14);
  // The incircle is recovered.
  const auto c = QL::best_fitting_incircle(*m.faces().begin(), m);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->radius, 0.8, 1e-13);
  EXPECT_LE(std::sqrt(CGAL::squared_distance(c->center, Point_3(centre.x(), centre.y(), centre.z()))), 1e-13);
  EXPECT_TRUE(c->is_incircle(1e-12));
  // A non-tangential quad (one vertex moved along its edge) has a Pitot defect, and a
  // lifted vertex makes it non-planar: the residuals can fail.
  Mesh moved = m;
  moved.point(v[0]) = Point_3(q[0].x() + 0.1 * (q[1] - q[0]).x(), q[0].y() + 0.1 * (q[1] - q[0]).y(),
                              q[0].z() + 0.1 * (q[1] - q[0]).z());
  EXPECT_GT(std::abs(residuals(QL::Incircle_energy(moved), positions(moved))[0]), 1e-3);
  EXPECT_FALSE(QL::best_fitting_incircle(*moved.faces().begin(), moved)->is_incircle(1e-5));
  Mesh lifted = m;
  const Vec3 n = e1.cross(e2);
  lifted.point(v[2]) = Point_3(q[2].x() + 0.05 * n.x(), q[2].y() + 0.05 * n.y(), q[2].z() + 0.05 * n.z());
  EXPECT_GT(std::abs(residuals(QL::Planarity_energy(lifted), positions(lifted))[0]), 1e-3);
}

TEST(Energies, LargePolygonsArePlanarExactlyWhenTheirResidualsVanish)
{
  // A planar 15-gon (any size is taken): 12 residuals, all zero; one lifted vertex shows.
  std::vector<double> angles;
  for(int k = 0; k < 15; ++k) angles.push_back(2 * pi * k / 15 + 0.1 * std::sin(3.0 * k));
  const Vec3 e1 = Vec3(1, 1, 0).normalized(), e2 = Vec3(-1, 1, 1).normalized();
  const auto q = Quad_grids::tangential_polygon(Vec3(1, 2, 3), e1, e2, 2.0, angles); // e1 . e2 = 0
  Mesh m;
  std::vector<Mesh::Vertex_index> v;
  for(const Vec3& p : q) v.push_back(m.add_vertex(Point_3(p.x(), p.y(), p.z())));
  m.add_face(v);
  const QL::Planarity_energy planarity(m);
  ASSERT_EQ(planarity.number_of_residuals(), 12u);
  EXPECT_LE(residuals(planarity, positions(m)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(jacobian_error(planarity, positions(m), 1e-6), 1e-6);
  for(std::size_t k : {0u, 5u, 9u})
  {
    Mesh lifted = m;
    const Point_3 p = lifted.point(v[k]);
    lifted.point(v[k]) = Point_3(p.x(), p.y(), p.z() + 0.01);
    EXPECT_GT(residuals(planarity, positions(lifted)).cwiseAbs().maxCoeff(), 1e-4) << k;
  }
}

TEST(Energies, TangentialPairsWithTouchingIncirclesHaveZeroResiduals)
{
  for(bool triangle : {false, true})
    for(double hinge : {0.0, 0.7})
    {
      SCOPED_TRACE(std::string(triangle ? "quad + triangle" : "quad + quad") + ", hinge " + std::to_string(hinge));
      Mesh m = Quad_grids::touching_pair(0.7, hinge, triangle);
      Quad_grids::random_similarity(m, 2.5, 11);
      const QL::Touching_incircles_energy touch(m);
      ASSERT_EQ(touch.number_of_residuals(), 1u);
      EXPECT_LE(largest_s_isothermic_residual(m), 1e-13);
      EXPECT_EQ(QL::compute_incircles(m, 1e-12).size(), 2u);
      // Moving the vertex opposite to the shared edge in the second face along its edge
      // keeps the face tangential only by accident: the touch residual must see it.
      Mesh other = Quad_grids::touching_pair(0.5, hinge, triangle);
      EXPECT_LE(largest_s_isothermic_residual(other), 1e-13);
      Mesh broken = m;
      auto v = *std::prev(broken.vertices().end());
      const Point_3 p = broken.point(v);
      broken.point(v) = Point_3(p.x() * 1.01, p.y() * 1.01, p.z() * 1.01);
      EXPECT_GT(largest_s_isothermic_residual(broken), 1e-4);
    }
}

TEST(Energies, DiscreteSIsothermicSurfacesHaveZeroResiduals)
{
  // A non-planar S-isothermic surface of revolution and the planar exponential net.
  const int N = 16;
  const double a = 2 * std::atanh(std::sin(pi / N));
  std::vector<double> exponential;
  for(int k = 0; k < 7; ++k) exponential.push_back(std::exp(a * k));
  for(const auto& rho : {std::vector<double>{1.0, 1.25, 1.4, 1.45, 1.35, 1.2, 1.0}, exponential})
  {
    Mesh m = Quad_grids::s_isothermic_revolution(rho, N, 6);
    Quad_grids::random_similarity(m, 0.37, 5);
    EXPECT_EQ(m.number_of_faces(), 36u);
    EXPECT_LE(largest_s_isothermic_residual(m), 1e-12);
    // Every face has an incircle, and neighbouring incircles touch the shared edge at the
    // same point.
    const auto circles = QL::compute_incircles(m, 1e-12);
    ASSERT_EQ(circles.size(), 36u);
    std::map<Mesh::Face_index, QL::Face_incircle<Kernel>> by_face(circles.begin(), circles.end());
    const double h = mean_edge_length(m);
    for(auto e : m.edges())
    {
      if(m.is_border(e)) continue;
      const auto hf = m.halfedge(e);
      const Point_3 &A = m.point(m.source(hf)), &B = m.point(m.target(hf));
      auto foot = [&](const QL::Face_incircle<Kernel>& c) {
        const Kernel::Vector_3 d = B - A;
        return A + ((c.center - A) * d / d.squared_length()) * d;
      };
      EXPECT_LE(std::sqrt(CGAL::squared_distance(foot(by_face.at(m.face(hf))), foot(by_face.at(m.face(m.opposite(hf)))))),
                1e-12 * h);
    }
  }
}

TEST(Energies, ClosenessFairnessAndDisplacementVanishWhereSatisfied)
{
  // Quad vertices on the reference: zero closeness; border vertices follow its border.
  Mesh m = Quad_grids::isothermic_chart_grid("torus", 80);
  const Mesh reference = fan_triangulation(m);
  const QL::Closeness_energy<Kernel> closeness(m, reference);
  std::size_t border = 0;
  for(auto v : m.vertices()) border += m.is_border(v);
  EXPECT_EQ(closeness.number_of_vertices_on_boundary_curve(), border);
  EXPECT_LE(residuals(closeness, positions(m)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(residuals(QL::Displacement_energy(m), positions(m)).cwiseAbs().maxCoeff(), 0.0);
  // Lifting a vertex off the surface by d gives the residual d / (local edge length).
  Mesh lifted = m;
  const auto v = *m.vertices().begin();
  const Point_3 p = lifted.point(v);
  lifted.point(v) = Point_3(p.x(), p.y(), p.z() + 0.01);
  EXPECT_GT(residuals(closeness, positions(lifted)).cwiseAbs().maxCoeff(), 1e-3);

  // An affine planar grid is fair.
  Mesh grid = Quad_grids::lattice_mesh([](double s, double t) { return Vec3(s + 0.3 * t, 0.2 * s + t, 0.5 * s - 0.1 * t); },
                                       [](double, double) { return true; }, 0, 0, 0.1, 0.13, 6, 5);
  const QL::Fairness_energy fairness(grid);
  // 20 interior vertices with two lines each, 18 border vertices that are not corners.
  EXPECT_EQ(fairness.number_of_residuals(), 3u * (2 * 20 + 18));
  EXPECT_LE(residuals(fairness, positions(grid)).cwiseAbs().maxCoeff(), 1e-14);
  perturb(grid, 0.05, 2);
  EXPECT_GT(residuals(fairness, positions(grid)).cwiseAbs().maxCoeff(), 1e-3);
}

// ---------------------------------------------------------------------------------------
// Invariance.
// ---------------------------------------------------------------------------------------

TEST(Energies, InvariantUnderSimilarityAndReindexing)
{
  const Mesh m = mixed_face_mesh(9);
  Mesh t = m;
  const double scale = 3.7;
  Quad_grids::random_similarity(t, scale, 21);
  const Eigen::VectorXd x = positions(m), y = positions(t);
  auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, a.cwiseAbs().maxCoeff());
  };
  EXPECT_LE(same(residuals(QL::Planarity_energy(m), x), residuals(QL::Planarity_energy(t), y)), 1e-10);
  EXPECT_LE(same(residuals(QL::Planarity_energy(m, QL::Planarity_measure::tetrahedron_volume), x),
                 residuals(QL::Planarity_energy(t, QL::Planarity_measure::tetrahedron_volume), y)),
            1e-10);
  EXPECT_LE(same(residuals(QL::Incircle_energy(m), x), residuals(QL::Incircle_energy(t), y)), 1e-10);
  EXPECT_LE(same(residuals(QL::Touching_incircles_energy(m), x), residuals(QL::Touching_incircles_energy(t), y)), 1e-10);

  // Vector residuals: per-vertex norms are invariant (closeness with the reference moved
  // alike; fairness and displacement evaluated at corresponding displaced states).
  auto norms = [](const Eigen::VectorXd& r) {
    Eigen::VectorXd n(r.size() / 3);
    for(Eigen::Index i = 0; i < n.size(); ++i) n[i] = r.segment<3>(3 * i).norm();
    return n;
  };
  Mesh reference = reference_triangle_mesh("enneper", 300), moved_reference = reference;
  Quad_grids::random_similarity(moved_reference, scale, 21);
  EXPECT_LE(same(norms(residuals(QL::Closeness_energy<Kernel>(m, reference), x)),
                 norms(residuals(QL::Closeness_energy<Kernel>(t, moved_reference), y))),
            1e-9);
  EXPECT_LE(same(norms(residuals(QL::Fairness_energy(m), x)), norms(residuals(QL::Fairness_energy(t), y))), 1e-10);
  // The same displacement of m and of t (the similarity applied to the displaced mesh).
  Mesh m2 = m;
  perturb(m2, 0.01, 4);
  Mesh t2 = m2;
  Quad_grids::random_similarity(t2, scale, 21);
  EXPECT_LE(same(norms(residuals(QL::Displacement_energy(m), positions(m2))),
                 norms(residuals(QL::Displacement_energy(t), positions(t2)))),
            1e-9);

  // Re-indexing the vertices permutes the variables, not the residuals.
  std::vector<std::size_t> permutation(m.number_of_vertices());
  std::iota(permutation.begin(), permutation.end(), 0);
  std::shuffle(permutation.begin(), permutation.end(), std::mt19937(3));
  Mesh p = m;
  auto index = p.add_property_map<Mesh::Vertex_index, std::size_t>("v:permuted", 0).first;
  Eigen::VectorXd xp(x.size());
  for(auto v : p.vertices())
  {
    index[v] = permutation[v.idx()];
    xp.segment<3>(3 * Eigen::Index(index[v])) = x.segment<3>(3 * Eigen::Index(v.idx()));
  }
  const auto np = CGAL::parameters::vertex_index_map(index);
  EXPECT_LE(same(residuals(QL::Planarity_energy(m), x),
                 residuals(QL::Planarity_energy(p, QL::Planarity_measure::diagonal_distance, np), xp)),
            0.0);
  EXPECT_LE(same(residuals(QL::Incircle_energy(m), x), residuals(QL::Incircle_energy(p, np), xp)), 0.0);
  EXPECT_LE(same(residuals(QL::Touching_incircles_energy(m), x), residuals(QL::Touching_incircles_energy(p, np), xp)),
            0.0);
}

// ---------------------------------------------------------------------------------------
// The optimizer on user energies.
// ---------------------------------------------------------------------------------------

TEST(Optimizer, LevenbergMarquardtOnAUserEnergy)
{
  QL::Energy_sum sum;
  sum.add(Rosenbrock_energy{}, 1.0, QL::Term_role::soft, "rosenbrock");
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  QL::Least_squares_optimizer<> optimizer;
  const auto report = optimizer(sum, x);
  EXPECT_EQ(report.method, "Levenberg-Marquardt");
  EXPECT_TRUE(report.converged) << report.stop_reason;
  EXPECT_LE((x - Eigen::Vector2d(1, 1)).norm(), 1e-10);
  // One factorization per trial step (the last one may be a step below the tolerance),
  // one symbolic analysis in all.
  EXPECT_LE(report.factorizations, report.iterations + report.rejected_steps + 1);
  EXPECT_GE(report.factorizations, report.iterations + report.rejected_steps);
  EXPECT_EQ(report.symbolic_analyses, 1);
  for(std::size_t k = 1; k < report.energy_history.size(); ++k)
    EXPECT_LE(report.energy_history[k], report.energy_history[k - 1]);

  // The same with CGAL's own Eigen solver traits.
  Eigen::VectorXd y(2);
  y << -1.2, 1.0;
  QL::Least_squares_optimizer<CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>> other;
  EXPECT_TRUE(other(sum, y).converged);
  EXPECT_LE((y - Eigen::Vector2d(1, 1)).norm(), 1e-10);
}

TEST(Optimizer, GeodesicAccelerationFollowsACurvedValley)
{
  // In a narrow curved valley Gauss-Newton steps run off the curve and get damped short;
  // the geodesic acceleration bends them along it. Both reach the minimum; the accelerated
  // iteration in fewer steps, on every steepness.
  for(const double steepness : {10.0, 100.0, 1000.0})
  {
    SCOPED_TRACE(steepness);
    QL::Energy_sum sum;
    sum.add(Rosenbrock_energy{steepness}, 1.0, QL::Term_role::soft, "rosenbrock");
    int iterations[2] = {0, 0};
    for(const bool accelerate : {false, true})
    {
      QL::Least_squares_optimizer_options options;
      options.geodesic_acceleration = accelerate;
      options.max_iterations = 1000;
      Eigen::VectorXd x(2);
      x << -1.2, 1.0;
      const auto report = QL::Least_squares_optimizer<>(options)(sum, x);
      EXPECT_LE((x - Eigen::Vector2d(1, 1)).norm(), 1e-8) << (accelerate ? "accelerated" : "plain");
      iterations[accelerate] = report.iterations;
    }
    std::printf("Rosenbrock steepness %g: %d iterations plain, %d accelerated\n", steepness, iterations[0],
                iterations[1]);
    EXPECT_LT(iterations[1], iterations[0]);
  }
}

TEST(Optimizer, ConstraintsToRoundOffWithADecayingSoftTerm)
{
  // Constraint x0 + x1 + x2 = 1, soft pull towards (2, 3, 4): the soft weight decays and
  // the result is the projection of (2, 3, 4) onto the plane, (-2/3, 1/3, 4/3).
  QL::Energy_sum sum;
  sum.add(Sum_energy{1.0}, 1.0, QL::Term_role::constraint, "plane");
  sum.add(Target_energy{Eigen::Vector3d(2, 3, 4)}, 1.0, QL::Term_role::soft, "target");
  Eigen::VectorXd x = Eigen::Vector3d(0, 0, 0);
  QL::Least_squares_optimizer_options options;
  options.soft_weight_decay = 0.1;
  QL::Least_squares_optimizer<> optimizer(options);
  const auto report = optimizer(sum, x);
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(report.stop_reason, "constraints satisfied");
  EXPECT_LE(std::abs(x.sum() - 1), 1e-12);
  EXPECT_LE((x - Eigen::Vector3d(-2.0 / 3, 1.0 / 3, 4.0 / 3)).norm(), 1e-6);
  EXPECT_EQ(sum.weight(1), 1.0); // restored
  EXPECT_LT(report.final_weights[1], 1e-3);
}

TEST(Optimizer, LbfgsOnAUserDifferentiableEnergy)
{
  Eigen::VectorXd a(50);
  for(Eigen::Index i = 0; i < a.size(); ++i) a[i] = 3 * std::sin(1.7 * double(i));
  QL::Energy_sum sum;
  sum.add(Log_cosh_energy{a}, 1.0, QL::Term_role::constraint, "log cosh");
  EXPECT_LE(gradient_error(sum, Eigen::VectorXd::Constant(50, 0.3), 1e-6), 1e-6);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(50);
  QL::Least_squares_optimizer_options options;
  options.max_iterations = 500;
  options.constraint_tolerance = 1e-10;
  QL::Least_squares_optimizer<> optimizer(options);
  const auto report = optimizer(sum, x);
  EXPECT_EQ(report.method, "L-BFGS");
  EXPECT_TRUE(report.converged) << report.stop_reason << " after " << report.iterations;
  EXPECT_LE((x - a).cwiseAbs().maxCoeff(), 1e-4);
  for(std::size_t k = 1; k < report.energy_history.size(); ++k)
    EXPECT_LE(report.energy_history[k], report.energy_history[k - 1]);

  // A sum with a least-squares term also runs L-BFGS, through 2 J^T r.
  QL::Energy_sum mixed;
  mixed.add(Log_cosh_energy{a}, 1.0, QL::Term_role::soft);
  mixed.add(Target_energy{a}, 1.0, QL::Term_role::soft);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(50);
  options.max_iterations = 500;
  options.gradient_tolerance = 1e-9;
  QL::Least_squares_optimizer<> lbfgs(options);
  const auto mixed_report = lbfgs(mixed, z);
  EXPECT_EQ(mixed_report.method, "L-BFGS");
  EXPECT_LE((z - a).cwiseAbs().maxCoeff(), 1e-6);
}

// ---------------------------------------------------------------------------------------
// The S-isothermic optimisation against the exact surfaces.
// ---------------------------------------------------------------------------------------

TEST(SIsothermic, EnneperCurvatureLineGrid256)
{
  // The reference figure: on a 256-quad curvature-line grid a trust-region solver goes
  // from 1e-3 to 1e-9 while moving vertices by 5e-5 of the diagonal.
  // The border of the trimmed lattice is a staircase inside the input's border; with the
  // default a few of its vertices fall within 0.05 edge lengths of the input's border and
  // are pulled onto it, which the figure did not include. Both are measured.
  for(double curve_distance : {-1.0, 0.05})
  {
    Mesh m = Quad_grids::isothermic_chart_grid("enneper", 256);
    QL::S_isothermic_options options;
    options.boundary_curve_distance = curve_distance;
    const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference_triangle_mesh("enneper"), options);
    std::printf("enneper 256 (border curve within %.2f): %s\n", curve_distance, describe(r).c_str());
    expect_s_isothermic(m, r, 0.002);
    EXPECT_GE(std::max(r.before.incircle.max, r.before.touch.max), 1e-4);
    EXPECT_LE(std::max({r.after.planarity.max, r.after.incircle.max, r.after.touch.max}), 1e-9);
    EXPECT_LE(r.optimization.iterations, 30);
    if(curve_distance < 0)
    {
      // Measured: 1.0e-4 of the diagonal at most (the reference figure: 5e-5).
      EXPECT_EQ(r.vertices_on_boundary_curve, 0u);
      EXPECT_LE(r.max_displacement, 2e-4);
    }
  }
}

TEST(SIsothermic, IsothermicSurfaces)
{
  for(const std::string name : {"enneper", "catenoid", "torus", "torus-polygon"})
  {
    SCOPED_TRACE(name);
    Mesh m = Quad_grids::isothermic_chart_grid(name, 1000);
    const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference_triangle_mesh(name));
    std::printf("%s: %s\n", name.c_str(), describe(r).c_str());
    expect_s_isothermic(m, r, 0.002);
    // Close to the input also in the sense of moving little: the grid was nearly
    // S-isothermic already.
    EXPECT_LE(r.max_displacement, 0.002);
  }
}

TEST(SIsothermic, QuadricPatches)
{
  for(const std::string name : {"paraboloid", "ellipsoid"})
  {
    SCOPED_TRACE(name);
    const Mesh reference = reference_triangle_mesh(name);
    Mesh m = Quad_grids::quadric_isothermic_grid(name, 1000);
    const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference);
    std::printf("%s curvature-line grid: %s\n", name.c_str(), describe(r).c_str());
    expect_s_isothermic(m, r, 0.01);
  }
  // A lattice of the ellipsoid's graph chart, not along curvature lines.
  Mesh m = Quad_grids::graph_lattice("ellipsoid", 1000, 0.0);
  const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference_triangle_mesh("ellipsoid"));
  std::printf("ellipsoid lattice: %s\n", describe(r).c_str());
  expect_s_isothermic(m, r, 0.01);
}

TEST(SIsothermic, RoofLattice)
{
  // Lattices of the roof's height field, which follow no curvature lines: the axis-aligned
  // one ends 1.2% of the diagonal from the input, one rotated by 0.4 rad 1.9%.
  const Mesh reference = reference_triangle_mesh("roof");
  for(double angle : {0.0, 0.4})
  {
    SCOPED_TRACE(angle);
    Mesh m = Quad_grids::graph_lattice("roof", 1000, angle);
    const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference);
    std::printf("roof lattice at %.1f rad: %s\n", angle, describe(r).c_str());
    expect_s_isothermic(m, r, 0.02);
  }
}

TEST(SIsothermic, TrianglesAndLargerPolygonsTakePart)
{
  Mesh m = mixed_face_mesh(17);
  const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference_triangle_mesh("enneper", 1000));
  std::printf("mixed faces: %s\n", describe(r).c_str());
  EXPECT_TRUE(r.optimization.converged);
  EXPECT_LE(r.after.planarity.max, 1e-6);
  EXPECT_LE(r.after.all_planarity.max, 1e-6); // the hexagon is planar
  EXPECT_LE(r.after.all_touch.max, 1e-6);     // triangles' incircles touch their neighbours'
  // Every face but the hexagon has an incircle.
  EXPECT_EQ(r.faces_with_incircle, r.faces - 1);
}

TEST(SIsothermic, AnyFaceGraph)
{
  // The same optimisation on a Polyhedron_3 (no internal vertex indices: a dynamic map is
  // made) gives the same result as on a Surface_mesh.
  using Polyhedron = CGAL::Polyhedron_3<Kernel>;
  Mesh m = Quad_grids::isothermic_chart_grid("torus", 200);
  Polyhedron p;
  CGAL::copy_face_graph(m, p);
  const Mesh reference = reference_triangle_mesh("torus", 1000);
  const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference);
  const QL::S_isothermic_report s = QL::optimize_s_isothermic(p, reference);
  EXPECT_EQ(s.quads, r.quads);
  EXPECT_EQ(s.inner_quads, r.inner_quads);
  EXPECT_TRUE(s.optimization.converged);
  EXPECT_LE(std::max({s.after.planarity.max, s.after.incircle.max, s.after.touch.max}), 1e-6);
  EXPECT_NEAR(s.max_distance_after, r.max_distance_after, 1e-6 * r.max_distance_after);
  EXPECT_EQ(QL::compute_incircles(p, 1e-5).size(), s.faces);
}

TEST(SIsothermic, ExactSIsothermicMeshDoesNotMove)
{
  Mesh m = Quad_grids::s_isothermic_revolution({1.0, 1.25, 1.4, 1.45, 1.35, 1.2, 1.0}, 16, 6);
  const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, fan_triangulation(m));
  EXPECT_EQ(r.optimization.iterations, 0);
  EXPECT_TRUE(r.optimization.converged);
  EXPECT_EQ(r.max_displacement, 0.0);
}

TEST(SIsothermic, InvariantUnderSimilarity)
{
  Mesh m = Quad_grids::isothermic_chart_grid("catenoid", 256), t = m;
  Mesh reference = reference_triangle_mesh("catenoid", 1500), moved = reference;
  const double scale = 40.0;
  Quad_grids::random_similarity(t, scale, 8);
  Quad_grids::random_similarity(moved, scale, 8);
  const QL::S_isothermic_report r = QL::optimize_s_isothermic(m, reference);
  const QL::S_isothermic_report s = QL::optimize_s_isothermic(t, moved);
  EXPECT_EQ(r.optimization.iterations, s.optimization.iterations);
  // The reports are relative to the axis-aligned bounding box, which rotates differently:
  // compare absolute lengths.
  const double d = r.max_distance_after * r.reference_bbox_diagonal;
  const double e = s.max_distance_after * s.reference_bbox_diagonal / scale;
  EXPECT_NEAR(d, e, 1e-6 * d);
  const double a = r.max_displacement * r.reference_bbox_diagonal;
  const double b = s.max_displacement * s.reference_bbox_diagonal / scale;
  EXPECT_NEAR(a, b, 1e-6 * a);
  for(std::size_t k = 0; k < r.optimization.energy_history.size(); ++k)
    EXPECT_NEAR(r.optimization.energy_history[k], s.optimization.energy_history[k], 1e-8 * r.optimization.energy_history[k]);
  // The optimised meshes correspond: the similarity of the result is the result of the
  // similarity (distances between corresponding vertex pairs scale alike).
  const double diagonal = bbox_diagonal(m);
  double worst = 0;
  for(auto v : m.vertices())
  {
    const auto w = *m.vertices().begin();
    const double d = std::sqrt(CGAL::squared_distance(m.point(v), m.point(w)));
    const double e = std::sqrt(CGAL::squared_distance(t.point(v), t.point(w))) / scale;
    worst = std::max(worst, std::abs(d - e));
  }
  EXPECT_LE(worst, 1e-7 * diagonal);
}

// ---------------------------------------------------------------------------------------
// Incircles of an optimised mesh, and the qiso stage.
// ---------------------------------------------------------------------------------------

namespace {

// Checks an incircle (centre c, unit normal n, radius r) against the face p: tangent to
// every edge line within tol r, touching inside the edge, and in the face's plane.
void expect_incircle_of_face(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double r,
                             const std::vector<Eigen::Vector3d>& p, double tol)
{
  ASSERT_GT(r, 0);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  for(std::size_t i = 0; i < p.size(); ++i)
  {
    const Eigen::Vector3d a = p[i], d = p[(i + 1) % p.size()] - p[i];
    const double u = (c - a).dot(d) / d.squaredNorm();
    EXPECT_GE(u, 0);
    EXPECT_LE(u, 1);
    EXPECT_LE(std::abs((c - (a + u * d)).norm() - r), tol * r);
    EXPECT_LE(std::abs((p[i] - c).dot(n)), tol * r);
  }
}

} // namespace

TEST(Incircles, OptimisedMeshHasTangentTouchingIncircles)
{
  Mesh m = Quad_grids::isothermic_chart_grid("torus", 400);
  QL::optimize_s_isothermic(m, reference_triangle_mesh("torus", 1500));
  const auto circles = QL::compute_incircles(m, 1e-5);
  ASSERT_EQ(circles.size(), m.number_of_faces());
  std::map<Mesh::Face_index, QL::Face_incircle<Kernel>> by_face(circles.begin(), circles.end());
  auto eigen = [](const auto& p) { return Eigen::Vector3d(p.x(), p.y(), p.z()); };
  for(const auto& [f, c] : circles)
  {
    std::vector<Eigen::Vector3d> p;
    for(auto v : CGAL::vertices_around_face(m.halfedge(f), m)) p.push_back(eigen(m.point(v)));
    expect_incircle_of_face(eigen(c.center), eigen(c.normal), c.radius, p, 1e-5);
  }
  // Neighbouring incircles touch: the feet of the two centres on the shared edge agree.
  const double h = mean_edge_length(m);
  double worst = 0;
  for(auto e : m.edges())
  {
    if(m.is_border(e)) continue;
    const auto hf = m.halfedge(e);
    const Eigen::Vector3d A = eigen(m.point(m.source(hf))), d = eigen(m.point(m.target(hf))) - A;
    auto foot = [&](const QL::Face_incircle<Kernel>& c) {
      return A + ((eigen(c.center) - A).dot(d) / d.squaredNorm()) * d;
    };
    worst = std::max(worst, (foot(by_face.at(m.face(hf))) - foot(by_face.at(m.face(m.opposite(hf))))).norm() / h);
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(SIsothermicReport, WarnsWhenNoSIsothermicMeshIsFoundNearTheInput)
{
  // The Enneper grid crumpled by random displacements of a fraction of its edge length,
  // optimised as the pipeline does (touching incircles on the inner faces). At 0.3 the
  // optimisation still finds an S-isothermic mesh near the surface and the report has no
  // warning; at 0.6 it stops unconverged, far off, with large residuals, and the warning says
  // what it measured.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const Mesh reference = reference_triangle_mesh("enneper", 1500);
  for(const double amplitude : {0.3, 0.6})
  {
    SCOPED_TRACE("amplitude " + std::to_string(amplitude));
    Mesh quads = Quad_grids::isothermic_chart_grid("enneper", 300);
    double length = 0;
    for(auto e : quads.edges())
      length += std::sqrt(CGAL::squared_distance(quads.point(quads.source(quads.halfedge(e))),
                                                 quads.point(quads.target(quads.halfedge(e)))));
    length /= double(quads.number_of_edges());
    for(auto v : quads.vertices())
      quads.point(v) = quads.point(v) + amplitude * length * Kernel::Vector_3(uniform(rng), uniform(rng), uniform(rng));
    QL::S_isothermic_options options;
    options.incircle_faces = QL::Incircle_faces::inner;
    const QL::S_isothermic_report report = QL::optimize_s_isothermic(quads, reference, options);
    const double worst = std::max({report.after.planarity.max, report.after.incircle.max, report.after.touch.max});
    const std::string w = report.warning();
    if(amplitude < 0.5)
    {
      EXPECT_TRUE(report.optimization.converged) << "after " << report.optimization.iterations << " iterations";
      EXPECT_EQ(w, "");
      continue;
    }
    EXPECT_FALSE(report.optimization.converged);
    EXPECT_TRUE(worst > 1e-4 || report.max_distance_after > 0.05) << worst << ' ' << report.max_distance_after;
    char residual[32];
    std::snprintf(residual, sizeof residual, "up to %.1e,", worst);
    EXPECT_NE(w.find("the S-isothermic optimisation stopped (maximum iterations)"), std::string::npos) << w;
    EXPECT_NE(w.find(residual), std::string::npos) << w;
    EXPECT_NE(w.find("no S-isothermic mesh near the surface"), std::string::npos) << w;
  }
}

// ---------------------------------------------------------------------------------------
// Domes: surfaces whose curvature lines are nowhere defined.

namespace {

/// The 95th over the 5th percentile of the lengths of the edges between two inner quads
/// (quads without a border edge): how even the panels are.
double inner_quad_edge_length_spread(const Mesh& pm)
{
  auto inner_quad = [&](Mesh::Face_index f) {
    if(f == Mesh::null_face() || pm.degree(f) != 4) return false;
    for(auto h : CGAL::halfedges_around_face(pm.halfedge(f), pm))
      if(pm.is_border(pm.opposite(h))) return false;
    return true;
  };
  std::vector<double> lengths;
  for(auto e : pm.edges())
  {
    const auto h = pm.halfedge(e);
    if(inner_quad(pm.face(h)) && inner_quad(pm.face(pm.opposite(h))))
      lengths.push_back(std::sqrt(CGAL::squared_distance(pm.point(pm.source(h)), pm.point(pm.target(h)))));
  }
  if(lengths.size() < 20) return std::numeric_limits<double>::infinity();
  std::sort(lengths.begin(), lengths.end());
  return lengths[lengths.size() * 95 / 100] / lengths[lengths.size() * 5 / 100];
}

/// The whole pipeline on a dome, and what every dome must give: no cone, nothing folded, a
/// manifold mesh of mostly quads, S-isothermic and near the input; returns the spread of
/// its edge lengths.
double expect_dome_is_one_grid(Mesh& mesh, const std::string& what)
{
  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& r = layout.compute();
  EXPECT_TRUE(r.ran(QL::Pipeline_stage::optimize)) << what;
  EXPECT_TRUE(r.free_boundary) << what << ": no direction is defined";
  EXPECT_TRUE(r.cones.empty()) << what;
  EXPECT_EQ(r.parameterization.flipped_triangles, 0u) << what;
  EXPECT_FALSE(r.seamless) << what << ": without cones there is no cut";
  EXPECT_EQ(r.modulus.edges, 0u) << what << ": no modulus where nothing is defined";
  EXPECT_EQ(r.modulus.left_out_edges, mesh.number_of_edges()) << what;
  const Mesh& quads = layout.s_isothermic_mesh();
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(quads)) << what;
  EXPECT_GE(double(r.s_isothermic.quads), 0.85 * double(quads.number_of_faces())) << what;
  EXPECT_LE(std::max({r.s_isothermic.after.planarity.max, r.s_isothermic.after.incircle.max,
                      r.s_isothermic.after.touch.max}),
            1e-6)
    << what;
  EXPECT_LE(r.s_isothermic.max_displacement, 0.005) << what << ": relative to the diagonal";
  EXPECT_TRUE(r.warnings.empty()) << what;
  const double spread = inner_quad_edge_length_spread(quads);
  std::printf("%s: %zu panels, %zu quads, edge length spread %.2f, movement %.2g%% of the diagonal\n", what.c_str(),
              std::size_t(quads.number_of_faces()), r.s_isothermic.quads, spread,
              100 * r.s_isothermic.max_displacement);
  return spread;
}

} // namespace

TEST(Domes, SphereCapIsOneGridWithoutCones)
{
  // z >= 0.35 of the unit sphere, irregular, about 3000 vertices, clean and with normal noise
  // of 1% of the mean edge length: every direction is principal, so the layout is a single
  // conformal grid; the conformal factor of the cap varies by about 1.5.
  for(double noise : {0.0, 0.01})
  {
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(Reference_surfaces::make_reference_mesh("sphere-cap", 3000, noise), mesh);
    EXPECT_LE(expect_dome_is_one_grid(mesh, "sphere cap, noise " + std::to_string(noise)), 2.0);
  }
}

#ifdef QISO_SHARED_DATA_DIR
TEST(Domes, HemisphereOfTheSharedData)
{
  // A hemisphere down to its equator, whose geodesic boundary would ask cones of a layout
  // aligned with any field: with the free boundary it is a round disk.
  Mesh mesh;
  const std::string path = std::string(QISO_SHARED_DATA_DIR) + "/hemisphere.obj";
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh)) << "cannot read " << path;
  EXPECT_LE(expect_dome_is_one_grid(mesh, "hemisphere.obj"), 3.0);
}
#endif
