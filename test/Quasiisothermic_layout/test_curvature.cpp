// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Principal curvature estimation against the exact frames of the analytic reference
// surfaces: every estimator, with and without normal noise; the fast jet fit against
// CGAL's Monge_via_jet_fitting on the same neighbourhoods; invariance under rigid motion,
// scaling, re-indexing and orientation reversal; convergence under refinement; the edge
// angles alpha against the isothermic parameter plane; and the qiso curvature stage.
//
// Errors are measured as the issue states them: at vertices where the exact
// |kmax - kmin| exceeds a tenth of its median, the angle between the estimated and the
// exact line of maximal curvature (the estimate projected into the exact tangent plane).

#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>

#include <boost/property_map/property_map.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace Reference_surfaces;
namespace QL = CGAL::Quasiisothermic_layout;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Method = QL::Principal_curvature_method;

constexpr double degree = 180 / pi;

Vec3 to_eigen(const Kernel::Vector_3& v) { return Vec3(v.x(), v.y(), v.z()); }

/// Per-vertex estimates in the vertex order of the mesh.
struct Estimate
{
  std::vector<double> kmax, kmin;
  std::vector<Vec3> dmax, dmin;
  QL::Principal_curvature_report report;
};

template <class ConcurrencyTag = CGAL::Parallel_if_available_tag>
Estimate estimate(const Mesh& mesh, const QL::Principal_curvature_options& options = {})
{
  Mesh m = mesh;
  auto kmax = m.add_property_map<Mesh::Vertex_index, double>("v:kmax").first;
  auto kmin = m.add_property_map<Mesh::Vertex_index, double>("v:kmin").first;
  auto dmax = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
  auto dmin = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmin").first;
  Estimate e;
  e.report = QL::estimate_principal_curvatures<ConcurrencyTag>(m, kmax, kmin, dmax, dmin, options);
  for(auto v : m.vertices())
  {
    e.kmax.push_back(kmax[v]);
    e.kmin.push_back(kmin[v]);
    e.dmax.push_back(to_eigen(dmax[v]));
    e.dmin.push_back(to_eigen(dmin[v]));
  }
  return e;
}

/// The reference meshes, made once per test program (their generation costs more than
/// most estimations).
const Reference_mesh& reference(const std::string& name, int vertices, double noise = 0)
{
  static std::map<std::tuple<std::string, int, double>, Reference_mesh> cache;
  auto it = cache.find({name, vertices, noise});
  if(it == cache.end()) it = cache.emplace(std::make_tuple(name, vertices, noise), make_reference_mesh(name, vertices, noise)).first;
  return it->second;
}

Mesh to_mesh(const Reference_mesh& ref)
{
  Mesh m;
  copy_to_polygon_mesh(ref, m);
  return m;
}

QL::Principal_curvature_options with_method(Method method, double radius = 0)
{
  QL::Principal_curvature_options o;
  o.method = method;
  o.radius = radius;
  return o;
}

/// The angle in [0, pi/2] between the lines of two vectors (accurate for small angles too).
double line_angle_between(const Vec3& a, const Vec3& b)
{
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

/// The angle in [0, pi/2] between the line of `d`, projected into the plane of unit normal
/// `n`, and the line of the tangent vector `exact`.
double line_error(const Vec3& d, const Vec3& n, const Vec3& exact)
{
  return line_angle_between(d - d.dot(n) * n, exact);
}

struct Errors
{
  double mean_degrees = 0;       // mean line error of dmax
  double dmax_is_max = 0;        // fraction where dmax is closer to the exact dmax than to dmin
  double median_relative = 0;    // median of (|dkmax| + |dkmin|) / (|kmax| + |kmin|)
  std::size_t measured = 0;
};

/// Errors at the vertices where the exact |kmax - kmin| exceeds a tenth of its median.
Errors errors(const Reference_mesh& ref, const Estimate& e)
{
  std::vector<double> gap;
  for(const Principal_frame& f : ref.frames) gap.push_back(f.kmax - f.kmin);
  std::vector<double> sorted = gap;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double threshold = 0.1 * sorted[sorted.size() / 2];
  Errors r;
  std::vector<double> relative;
  for(std::size_t i = 0; i < ref.frames.size(); ++i)
  {
    if(!(gap[i] > threshold)) continue;
    const Principal_frame& f = ref.frames[i];
    r.mean_degrees += line_error(e.dmax[i], f.normal, f.dmax) * degree;
    if(std::abs(e.dmax[i].dot(f.dmax)) > std::abs(e.dmax[i].dot(f.dmin))) r.dmax_is_max += 1;
    relative.push_back((std::abs(e.kmax[i] - f.kmax) + std::abs(e.kmin[i] - f.kmin)) /
                       (std::abs(f.kmax) + std::abs(f.kmin)));
    ++r.measured;
  }
  r.mean_degrees /= double(r.measured);
  r.dmax_is_max /= double(r.measured);
  std::nth_element(relative.begin(), relative.begin() + relative.size() / 2, relative.end());
  r.median_relative = relative[relative.size() / 2];
  return r;
}

std::string describe(const std::string& name, double noise, const Errors& e)
{
  std::ostringstream os;
  os << name << " noise " << noise << ": mean " << e.mean_degrees << " deg, dmax " << 100 * e.dmax_is_max
     << "%, median relative curvature error " << 100 * e.median_relative << "% over " << e.measured << " vertices";
  return os.str();
}

/// Frames are unit, orthogonal, positively oriented and ordered.
void expect_well_formed(const Estimate& e)
{
  for(std::size_t i = 0; i < e.dmax.size(); ++i)
  {
    ASSERT_GE(e.kmax[i], e.kmin[i]);
    ASSERT_NEAR(e.dmax[i].norm(), 1, 1e-12);
    ASSERT_NEAR(e.dmin[i].norm(), 1, 1e-12);
    ASSERT_NEAR(e.dmax[i].dot(e.dmin[i]), 0, 1e-12);
  }
}

// The targets on the ~3000-vertex reference meshes.
TEST(Curvature, DefaultEstimatorMeetsCleanTargetsOnEverySurface)
{
  for(const std::string& name : all_surface_names())
  {
    const Reference_mesh& ref = reference(name, 3000);
    const Estimate e = estimate(to_mesh(ref));
    expect_well_formed(e);
    const Errors r = errors(ref, e);
    SCOPED_TRACE(describe(name, 0, r));
    std::cout << "[ adaptive ] " << describe(name, 0, r) << '\n';
    EXPECT_LE(r.mean_degrees, 0.1);
    EXPECT_GE(r.dmax_is_max, 0.95);
    EXPECT_LE(r.median_relative, 0.02);
    EXPECT_EQ(e.report.method, Method::adaptive_jet_fitting);
    // Clean: the residuals are discretisation only, far below any noise level of interest.
    EXPECT_LT(e.report.noise_estimate, 1e-3);
  }
}

TEST(Curvature, DefaultEstimatorMeetsNoiseTargets)
{
  struct Target
  {
    const char* name;
    double noise, mean_degrees;
  };
  // 0.8 times what libigl's quadric fitting (radius 5) reaches on such meshes.
  const Target targets[] = {{"enneper", 0.01, 0.4},  {"roof", 0.01, 1.6}, {"paraboloid", 0.01, 1.0},
                            {"enneper", 0.05, 0.65}, {"roof", 0.05, 4.7}, {"paraboloid", 0.05, 2.4}};
  for(const Target& t : targets)
  {
    const Reference_mesh& ref = reference(t.name, 3000, t.noise);
    const Estimate e = estimate(to_mesh(ref));
    expect_well_formed(e);
    const Errors r = errors(ref, e);
    SCOPED_TRACE(describe(t.name, t.noise, r));
    std::cout << "[ adaptive ] " << describe(t.name, t.noise, r) << ", noise estimate " << e.report.noise_estimate
              << ", mean radius " << e.report.radius << '\n';
    EXPECT_LE(r.mean_degrees, t.mean_degrees);
    EXPECT_GE(r.dmax_is_max, 0.95);
    // The noise is uniform in [-f, f] edge lengths: standard deviation f / sqrt(3).
    EXPECT_NEAR(e.report.noise_estimate, t.noise / std::sqrt(3.0), 0.15 * t.noise / std::sqrt(3.0));
    // It had to widen its neighbourhoods beyond the clean choice.
    EXPECT_GT(e.report.radius, 4.0);
  }
}

TEST(Curvature, CgalJetFittingAgainstExactValues)
{
  for(const std::string& name : all_surface_names())
  {
    const Reference_mesh& ref = reference(name, 3000);
    const Estimate e = estimate(to_mesh(ref), with_method(Method::jet_fitting));
    expect_well_formed(e);
    const Errors r = errors(ref, e);
    SCOPED_TRACE(describe(name, 0, r));
    std::cout << "[ jet 4, 3-rings ] " << describe(name, 0, r) << '\n';
    // Degree 4 over 3-rings: the 0.02-0.08 degrees the issue quotes, or better.
    EXPECT_LE(r.mean_degrees, 0.08);
    EXPECT_GE(r.dmax_is_max, 0.95);
    EXPECT_LE(r.median_relative, 0.02);
    EXPECT_EQ(e.report.degree, 4);
    EXPECT_EQ(e.report.rings, 3);
  }
  // A ball neighbourhood and degree 3.
  const Reference_mesh& ref = reference("torus", 3000);
  QL::Principal_curvature_options o = with_method(Method::jet_fitting, 3.5);
  o.degree = 3;
  const Errors r = errors(ref, estimate(to_mesh(ref), o));
  SCOPED_TRACE(describe("torus (degree 3, radius 3.5)", 0, r));
  EXPECT_LE(r.mean_degrees, 0.1);
  EXPECT_LE(r.median_relative, 0.02);
}

TEST(Curvature, NormalCycleAgainstExactValues)
{
  for(const std::string& name : all_surface_names())
  {
    const Reference_mesh& ref = reference(name, 3000);
    const Estimate e = estimate(to_mesh(ref), with_method(Method::normal_cycle));
    expect_well_formed(e);
    const Errors r = errors(ref, e);
    SCOPED_TRACE(describe(name, 0, r));
    std::cout << "[ normal cycle, r = 4 ] " << describe(name, 0, r) << '\n';
    // The tensor of an irregular triangulation is a coarser estimate (measured here:
    // 0.3 to 1.9 degrees); it must still find the lines and the values.
    EXPECT_LE(r.mean_degrees, 2.5);
    EXPECT_GE(r.dmax_is_max, 0.95);
    EXPECT_LE(r.median_relative, 0.1);
    EXPECT_EQ(e.report.radius, 4.0);
  }
}

TEST(Curvature, NormalCycleAtEdgeMidpointsAndEdgeAngles)
{
  // On an isothermic chart the exact alpha of an edge is the angle of its image in the
  // parameter plane, where the maximal curvature line is the v axis: tan(alpha) = du/dv.
  const Surface surface = make_surface("catenoid");
  const Reference_mesh& ref = reference("catenoid", 3000);
  Mesh m = to_mesh(ref);
  auto edge_dmax = m.add_property_map<Mesh::Edge_index, Kernel::Vector_3>("e:dmax").first;
  auto alpha = m.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  const QL::Normal_cycle_curvature_estimator<Mesh> estimator(m);
  estimator.estimate_all_edges(edge_dmax);
  QL::compute_curvature_line_angles_from_edge_lines(m, edge_dmax, alpha);

  double direction_error = 0, angle_error = 0;
  std::size_t count = 0;
  for(auto e : m.edges())
  {
    const auto h = m.halfedge(e);
    const std::size_t a = m.source(h), b = m.target(h);
    const Vec2 mid = 0.5 * (ref.parameters[a] + ref.parameters[b]);
    const Principal_frame f = surface.frame(mid.x(), mid.y());
    direction_error += line_error(to_eigen(edge_dmax[e]), f.normal, f.dmax);
    const Vec2 v = f.dmax_st.normalized(), u(v.y(), -v.x());
    const Vec2 d = ref.parameters[b] - ref.parameters[a];
    angle_error += QL::internal::line_angle_distance(alpha[e], QL::internal::line_angle(d.dot(u), d.dot(v)));
    ++count;
    // The single-edge query agrees with the bulk one.
    if(count % 500 == 0)
      EXPECT_EQ(to_eigen(estimator.principal_frame(e).dmax), to_eigen(edge_dmax[e]));
  }
  std::cout << "[ normal cycle at edge midpoints ] catenoid: mean direction error " << direction_error / count * degree
            << " deg, mean alpha error " << angle_error / count * degree << " deg\n";
  EXPECT_LT(direction_error / count * degree, 1.0);
  EXPECT_LT(angle_error / count * degree, 1.0);
}

TEST(Curvature, EdgeAnglesFromExactAndEstimatedDirections)
{
  for(const std::string& name : isothermic_surface_names())
  {
    const Surface surface = make_surface(name);
    const Reference_mesh& ref = reference(name, 3000);
    Mesh m = to_mesh(ref);
    auto dmax = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
    auto alpha = m.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
    auto exact_alpha = [&](Mesh::Edge_index e) {
      const auto h = m.halfedge(e);
      const Vec2 pa = ref.parameters[m.source(h)], pb = ref.parameters[m.target(h)];
      const Vec2 mid = 0.5 * (pa + pb);
      const Vec2 v = surface.frame(mid.x(), mid.y()).dmax_st.normalized(), u(v.y(), -v.x());
      return QL::internal::line_angle((pb - pa).dot(u), (pb - pa).dot(v));
    };
    auto mean_error = [&] {
      double sum = 0;
      for(auto e : m.edges()) sum += QL::internal::line_angle_distance(alpha[e], exact_alpha(e));
      return sum / double(m.number_of_edges()) * degree;
    };

    // Exact vertex directions: what remains is the discretisation of the edge angle.
    for(auto v : m.vertices())
    {
      const Vec3& d = ref.frames[v].dmax;
      dmax[v] = Kernel::Vector_3(d.x(), d.y(), d.z());
    }
    QL::compute_curvature_line_angles(m, dmax, alpha);
    const double exact_directions = mean_error();

    // Estimated directions (the default estimator).
    auto kmax = m.add_property_map<Mesh::Vertex_index, double>("v:kmax").first;
    auto kmin = m.add_property_map<Mesh::Vertex_index, double>("v:kmin").first;
    auto dmin = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmin").first;
    QL::estimate_principal_curvatures(m, kmax, kmin, dmax, dmin);
    QL::compute_curvature_line_angles(m, dmax, alpha);
    const double estimated_directions = mean_error();
    std::cout << "[ alpha ] " << name << ": mean error " << exact_directions << " deg from exact directions, "
              << estimated_directions << " deg from estimated ones\n";
    EXPECT_LT(exact_directions, 0.1) << name;
    EXPECT_LT(estimated_directions, 0.15) << name;
  }
}

// The fast fit of the default estimator solves the same least-squares problem as CGAL's
// Monge_via_jet_fitting when given the same points and frame (CGAL's: the PCA frame of
// the points, centred at the first one): the results agree to round-off, on clean and on
// noisy data, for every degree.
TEST(Curvature, FastJetFitAgreesWithCgalMongeFitting)
{
  using Local = CGAL::Simple_cartesian<double>;
  for(double noise : {0.0, 0.05})
  {
    const Reference_mesh& ref = reference("roof", 1000, noise);
    const Mesh m = to_mesh(ref);
    const QL::internal::Indexed_triangle_mesh indexed = QL::internal::make_indexed_triangle_mesh(m);
    QL::internal::Neighbourhood_gatherer gatherer(indexed);
    std::vector<int> ring;
    double worst_angle = 0, worst_relative = 0;
    for(int fit_degree = 2; fit_degree <= 4; ++fit_degree)
      for(int v = 0; v < int(indexed.number_of_vertices()); v += 7)
      {
        gatherer.k_ring(v, 3, ring);
        std::vector<Local::Point_3> points;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for(auto u : ring)
        {
          const Eigen::Vector3d& p = indexed.points[u];
          points.emplace_back(p.x(), p.y(), p.z());
          mean += p / double(ring.size());
        }
        CGAL::Monge_via_jet_fitting<Local> fitting;
        auto form = fitting(points.begin(), points.end(), std::size_t(fit_degree), 2);
        const Eigen::Vector3d n = indexed.vertex_normal(v);
        form.comply_wrt_given_normal(Local::Vector_3(n.x(), n.y(), n.z()));

        // The same frame: the normal of the PCA of the points.
        Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
        for(auto u : ring) covariance += (indexed.points[u] - mean) * (indexed.points[u] - mean).transpose();
        Eigen::Vector3d pca_normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0);
        if(pca_normal.dot(n) < 0) pca_normal = -pca_normal;
        const auto frame = QL::internal::Local_frame::from_normal(indexed.points[v], pca_normal);
        QL::internal::Height_jet_normal_equations eq(indexed.mean_edge_length);
        for(auto u : ring)
        {
          const Eigen::Vector3d p = frame.local(indexed.points[u]);
          eq.add(p.x(), p.y(), p.z());
        }
        const auto fit = QL::internal::solve_height_jet(fit_degree, eq, 3 * indexed.mean_edge_length);
        ASSERT_TRUE(fit.ok);
        const auto mine = QL::internal::principal_frame_of_height(frame, fit.derivatives);

        const Eigen::Vector3d cgal_dmax(form.maximal_principal_direction().x(), form.maximal_principal_direction().y(),
                                        form.maximal_principal_direction().z());
        const double scale = std::abs(form.principal_curvatures(0)) + std::abs(form.principal_curvatures(1));
        worst_relative = std::max({worst_relative, std::abs(mine.kmax - form.principal_curvatures(0)) / scale,
                                   std::abs(mine.kmin - form.principal_curvatures(1)) / scale});
        worst_angle = std::max(worst_angle, line_angle_between(mine.dmax, cgal_dmax));
      }
    std::cout << "[ fast fit vs CGAL ] noise " << noise << ": largest relative curvature difference " << worst_relative
              << ", largest direction difference " << worst_angle * degree << " deg\n";
    EXPECT_LT(worst_relative, 1e-7);
    EXPECT_LT(worst_angle * degree, 1e-5);
  }
}

// The fit of a polynomial height field is exact, whatever the frame's tilt.
TEST(Curvature, FastJetFitIsExactOnPolynomials)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  // z = f(x, y) of degree 4 with known second-order data at the origin.
  auto f = [](double x, double y) {
    return 0.1 * x - 0.2 * y + 0.7 * x * x - 0.4 * x * y + 0.3 * y * y + 0.5 * x * x * x - 0.2 * x * y * y +
           0.3 * x * x * x * x - 0.1 * x * x * y * y;
  };
  QL::internal::Height_jet_normal_equations eq(0.5);
  const QL::internal::Local_frame frame{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                        Eigen::Vector3d::UnitZ()};
  for(int i = 0; i < 60; ++i)
  {
    const double x = 0.5 * uni(rng), y = 0.5 * uni(rng);
    eq.add(x, y, f(x, y));
  }
  const auto fit4 = QL::internal::solve_height_jet(4, eq, 0.5);
  ASSERT_TRUE(fit4.ok);
  EXPECT_NEAR(fit4.derivatives.fx, 0.1, 1e-12);
  EXPECT_NEAR(fit4.derivatives.fy, -0.2, 1e-12);
  EXPECT_NEAR(fit4.derivatives.fxx, 1.4, 1e-11);
  EXPECT_NEAR(fit4.derivatives.fxy, -0.4, 1e-11);
  EXPECT_NEAR(fit4.derivatives.fyy, 0.6, 1e-11);
  EXPECT_LT(fit4.residual_sum_of_squares, 1e-20);
  const auto fit3 = QL::internal::solve_height_jet(3, eq, 0.5);
  EXPECT_GT(fit3.residual_sum_of_squares, 1e-6); // degree 3 cannot represent it

  // The principal frame of the graph at the origin, against the first and second
  // fundamental forms computed directly.
  const auto pf = QL::internal::principal_frame_of_height(frame, fit4.derivatives);
  const double fx = 0.1, fy = -0.2, w = std::sqrt(1 + fx * fx + fy * fy);
  Eigen::Matrix2d I, II;
  I << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
  II << 1.4 / w, -0.4 / w, -0.4 / w, 0.6 / w;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> shape(II, I);
  EXPECT_NEAR(pf.kmin, shape.eigenvalues()[0], 1e-12);
  EXPECT_NEAR(pf.kmax, shape.eigenvalues()[1], 1e-12);
  const Eigen::Vector2d c = shape.eigenvectors().col(1);
  const Eigen::Vector3d exact_dmax = Eigen::Vector3d(c.x(), c.y(), fx * c.x() + fy * c.y()).normalized();
  EXPECT_NEAR(std::abs(pf.dmax.dot(exact_dmax)), 1, 1e-12);
  EXPECT_NEAR(pf.dmin.cross(pf.dmax).dot(pf.normal), 1, 1e-12);
  EXPECT_NEAR(pf.normal.dot(Eigen::Vector3d(-fx, -fy, 1).normalized()), 1, 1e-12);
}

/// The largest angle between corresponding lines, and the largest relative difference of
/// corresponding curvatures (scaled by `curvature_scale`), over all vertices.
struct Difference
{
  double angle = 0, curvature = 0;
};

Difference compare(const Estimate& a, const Estimate& b, double curvature_scale = 1,
                   const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity())
{
  Difference d;
  for(std::size_t i = 0; i < a.dmax.size(); ++i)
  {
    d.angle = std::max(d.angle, line_angle_between(rotation * a.dmax[i], b.dmax[i]));
    const double scale = std::abs(a.kmax[i]) + std::abs(a.kmin[i]);
    d.curvature = std::max({d.curvature, std::abs(a.kmax[i] * curvature_scale - b.kmax[i]) / (scale * curvature_scale),
                            std::abs(a.kmin[i] * curvature_scale - b.kmin[i]) / (scale * curvature_scale)});
  }
  return d;
}

TEST(Curvature, InvariantUnderRigidMotionScalingAndReindexing)
{
  for(double noise : {0.0, 0.01})
  {
    const Reference_mesh& ref = reference("roof", 2000, noise);
    const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Vector3d translation(10.5, -3.25, 7);
    const double s = 3.7;
    Reference_mesh moved = ref, scaled = ref, permuted = ref;
    for(Vec3& p : moved.points) p = rotation * p + translation;
    for(Vec3& p : scaled.points) p *= s;
    // Re-index the vertices and re-order the triangles.
    std::vector<int> permutation(ref.points.size());
    std::iota(permutation.begin(), permutation.end(), 0);
    std::shuffle(permutation.begin(), permutation.end(), std::mt19937(11));
    for(std::size_t i = 0; i < permutation.size(); ++i) permuted.points[permutation[i]] = ref.points[i];
    for(auto& t : permuted.triangles)
      for(int& k : t) k = permutation[k];
    std::reverse(permuted.triangles.begin(), permuted.triangles.end());

    for(Method method : {Method::adaptive_jet_fitting, Method::jet_fitting, Method::normal_cycle})
    {
      SCOPED_TRACE(std::string(QL::method_name(method)) + ", noise " + std::to_string(noise));
      const auto options = with_method(method);
      const Estimate base = estimate(to_mesh(ref), options);
      const Estimate e_moved = estimate(to_mesh(moved), options);
      const Estimate e_scaled = estimate(to_mesh(scaled), options);
      const Estimate e_permuted_raw = estimate(to_mesh(permuted), options);
      Estimate e_permuted = base;
      for(std::size_t i = 0; i < permutation.size(); ++i)
      {
        e_permuted.kmax[i] = e_permuted_raw.kmax[permutation[i]];
        e_permuted.kmin[i] = e_permuted_raw.kmin[permutation[i]];
        e_permuted.dmax[i] = e_permuted_raw.dmax[permutation[i]];
      }
      const Difference d_moved = compare(base, e_moved, 1, rotation);
      const Difference d_scaled = compare(base, e_scaled, 1 / s);
      const Difference d_permuted = compare(base, e_permuted);
      std::cout << "[ invariance ] " << QL::method_name(method) << ", noise " << noise << ": rigid motion "
                << d_moved.angle * degree << " deg / " << d_moved.curvature << ", scaling " << d_scaled.angle * degree
                << " deg / " << d_scaled.curvature << ", re-indexing " << d_permuted.angle * degree << " deg / "
                << d_permuted.curvature << '\n';
      // Round-off only: the floating-point sums see the points in other coordinates or
      // another order.
      for(const Difference& d : {d_moved, d_scaled, d_permuted})
      {
        EXPECT_LT(d.angle * degree, 1e-6);
        EXPECT_LT(d.curvature, 1e-8);
      }
    }
  }
}

TEST(Curvature, ReversedOrientationSwapsAndNegatesCurvatures)
{
  const Reference_mesh& ref = reference("paraboloid", 1500);
  const Mesh m = to_mesh(ref);
  Mesh reversed = m;
  CGAL::Polygon_mesh_processing::reverse_face_orientations(reversed);
  for(Method method : {Method::adaptive_jet_fitting, Method::jet_fitting, Method::normal_cycle})
  {
    SCOPED_TRACE(QL::method_name(method));
    const Estimate a = estimate(m, with_method(method)), b = estimate(reversed, with_method(method));
    for(std::size_t i = 0; i < a.kmax.size(); ++i)
    {
      const double scale = std::abs(a.kmax[i]) + std::abs(a.kmin[i]);
      ASSERT_NEAR(b.kmax[i], -a.kmin[i], 1e-8 * scale);
      ASSERT_NEAR(b.kmin[i], -a.kmax[i], 1e-8 * scale);
      if(a.kmax[i] - a.kmin[i] > 1e-3 * scale) ASSERT_GT(std::abs(b.dmax[i].dot(a.dmin[i])), 1 - 1e-9);
    }
    // A paraboloid bends towards the normal of its counterclockwise (upward) triangles.
    EXPECT_GT(*std::min_element(a.kmin.begin(), a.kmin.end()), 0);
  }
}

TEST(Curvature, ErrorDecreasesUnderRefinement)
{
  for(Method method : {Method::adaptive_jet_fitting, Method::jet_fitting, Method::normal_cycle})
  {
    std::vector<double> mean, relative;
    for(int n : {1000, 4000, 16000})
    {
      const Reference_mesh& ref = reference("torus", n);
      const Errors r = errors(ref, estimate(to_mesh(ref), with_method(method)));
      mean.push_back(r.mean_degrees);
      relative.push_back(r.median_relative);
    }
    std::cout << "[ refinement ] " << QL::method_name(method) << ", torus at 1k/4k/16k vertices: mean " << mean[0]
              << ", " << mean[1] << ", " << mean[2] << " deg; median relative " << relative[0] << ", " << relative[1]
              << ", " << relative[2] << '\n';
    SCOPED_TRACE(QL::method_name(method));
    // Each refinement halves the edge length; require a clear decrease every time.
    EXPECT_LT(mean[1], 0.75 * mean[0]);
    EXPECT_LT(mean[2], 0.75 * mean[1]);
    EXPECT_LT(relative[2], relative[0]);
  }
}

TEST(Curvature, GenericOverPolyhedronAndSequentialEqualsParallel)
{
  using Polyhedron = CGAL::Polyhedron_3<Kernel>;
  const Reference_mesh& ref = reference("enneper", 1000);
  Polyhedron poly;
  copy_to_polygon_mesh(ref, poly);
  using Vd = boost::graph_traits<Polyhedron>::vertex_descriptor;
  std::map<Vd, double> kmax_values, kmin_values;
  std::map<Vd, Kernel::Vector_3> dmax_values, dmin_values;
  auto kmax = boost::make_assoc_property_map(kmax_values);
  auto kmin = boost::make_assoc_property_map(kmin_values);
  auto dmax = boost::make_assoc_property_map(dmax_values);
  auto dmin = boost::make_assoc_property_map(dmin_values);
  const Estimate on_surface_mesh = estimate<CGAL::Sequential_tag>(to_mesh(ref));
  const Estimate parallel = estimate(to_mesh(ref));
  const Difference d = compare(on_surface_mesh, parallel);
  EXPECT_EQ(d.angle, 0);
  EXPECT_EQ(d.curvature, 0);

  for(Method method : {Method::adaptive_jet_fitting, Method::jet_fitting, Method::normal_cycle})
  {
    const Estimate expected = estimate(to_mesh(ref), with_method(method));
    QL::estimate_principal_curvatures(poly, kmax, kmin, dmax, dmin, with_method(method),
                                      CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, poly)));
    // Vertices of the polyhedron are in insertion order; its edges are not in the order
    // of the Surface_mesh, so the sums see the neighbours in another order: round-off.
    std::size_t i = 0;
    for(Vd v : vertices(poly))
    {
      const double scale = std::abs(expected.kmax[i]) + std::abs(expected.kmin[i]);
      EXPECT_NEAR(kmax_values[v], expected.kmax[i], 1e-8 * scale);
      EXPECT_NEAR(kmin_values[v], expected.kmin[i], 1e-8 * scale);
      EXPECT_NEAR(std::abs(to_eigen(dmax_values[v]).dot(expected.dmax[i])), 1, 1e-12);
      ++i;
    }
  }
}

TEST(Curvature, SingleVertexQueriesAgreeWithTheBulkEstimate)
{
  const Reference_mesh& ref = reference("ellipsoid", 1500, 0.02);
  const Mesh m = to_mesh(ref);
  const Estimate bulk_adaptive = estimate(m), bulk_jet = estimate(m, with_method(Method::jet_fitting)),
                 bulk_cycle = estimate(m, with_method(Method::normal_cycle));
  const QL::Adaptive_jet_curvature_estimator<Mesh> adaptive(m);
  const QL::Jet_fitting_curvature_estimator<Mesh> jet(m);
  const QL::Normal_cycle_curvature_estimator<Mesh> cycle(m);
  for(Mesh::Vertex_index v : m.vertices())
  {
    if(std::size_t(v) % 50 != 0) continue;
    const auto a = adaptive.principal_frame(v), j = jet.principal_frame(v), c = cycle.principal_frame(v);
    EXPECT_DOUBLE_EQ(a.kmax, bulk_adaptive.kmax[v]);
    EXPECT_DOUBLE_EQ(j.kmax, bulk_jet.kmax[v]);
    EXPECT_DOUBLE_EQ(c.kmax, bulk_cycle.kmax[v]);
    EXPECT_NEAR(CGAL::cross_product(a.dmin, a.dmax) * a.normal, 1, 1e-12);
    EXPECT_NEAR(CGAL::cross_product(j.dmin, j.dmax) * j.normal, 1, 1e-12);
    EXPECT_NEAR(CGAL::cross_product(c.dmin, c.dmax) * c.normal, 1, 1e-12);
  }
  // The neighbourhood CGAL's fit sees: the 3-ring, the vertex first.
  const auto ring = jet.neighbourhood(*m.vertices().begin());
  EXPECT_EQ(ring.front(), *m.vertices().begin());
  EXPECT_GT(ring.size(), std::size_t(15));
}

TEST(Curvature, HonestErrors)
{
  // Two triangles: no fit of any degree is possible.
  Mesh tiny;
  auto a = tiny.add_vertex(Kernel::Point_3(0, 0, 0)), b = tiny.add_vertex(Kernel::Point_3(1, 0, 0)),
       c = tiny.add_vertex(Kernel::Point_3(0, 1, 0)), d = tiny.add_vertex(Kernel::Point_3(1, 1, 0.2));
  tiny.add_face(a, b, c);
  tiny.add_face(b, d, c);
  for(Method method : {Method::adaptive_jet_fitting, Method::jet_fitting})
    EXPECT_THROW(estimate(tiny, with_method(method)), std::invalid_argument);
  // A quad is not a triangle.
  Mesh quad;
  quad.add_face(a = quad.add_vertex(Kernel::Point_3(0, 0, 0)), b = quad.add_vertex(Kernel::Point_3(1, 0, 0)),
                c = quad.add_vertex(Kernel::Point_3(1, 1, 0)), d = quad.add_vertex(Kernel::Point_3(0, 1, 0)));
  EXPECT_THROW(estimate(quad), std::invalid_argument);
  QL::Principal_curvature_options bad;
  bad.method = Method::jet_fitting;
  bad.degree = 5;
  EXPECT_THROW(estimate(to_mesh(reference("enneper", 300)), bad), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The command-line stage.
// ---------------------------------------------------------------------------------------

struct Ply_vertex
{
  Vec3 position, dmax;
  double kmax = 0, kmin = 0;
};

std::vector<Ply_vertex> read_curvature_ply(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  std::size_t count = 0;
  std::vector<std::string> properties;
  while(std::getline(in, line) && line != "end_header")
  {
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if(word == "element")
    {
      std::string name;
      ss >> name >> count;
      EXPECT_EQ(name, "vertex");
    }
    if(word == "property")
    {
      std::string type, name;
      ss >> type >> name;
      EXPECT_EQ(type, "double");
      properties.push_back(name);
    }
  }
  EXPECT_EQ(properties, (std::vector<std::string>{"x", "y", "z", "kmax", "kmin", "dmax_x", "dmax_y", "dmax_z"}));
  std::vector<Ply_vertex> result(count);
  for(Ply_vertex& v : result)
    in >> v.position.x() >> v.position.y() >> v.position.z() >> v.kmax >> v.kmin >> v.dmax.x() >> v.dmax.y() >>
      v.dmax.z();
  EXPECT_TRUE(bool(in));
  std::string rest;
  EXPECT_FALSE(in >> rest); // nothing after the vertices
  return result;
}

int run_qiso(const std::string& arguments)
{
  const std::string command = std::string(QISO_EXECUTABLE) + " " + arguments + " --quiet 2>/dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Mean line error and the fraction of correct dmax over the vertices of a graph surface
/// z = f(x, y) (chart parameters = x, y), measured as in errors().
Errors graph_surface_errors(const Surface& surface, const std::vector<Ply_vertex>& vertices)
{
  Reference_mesh ref;
  Estimate e;
  for(const Ply_vertex& v : vertices)
  {
    ref.frames.push_back(surface.frame(v.position.x(), v.position.y()));
    e.kmax.push_back(v.kmax);
    e.kmin.push_back(v.kmin);
    e.dmax.push_back(v.dmax);
  }
  return errors(ref, e);
}

class CurvatureStage : public ::testing::Test
{
protected:
  void SetUp() override
  {
    directory_ = std::filesystem::temp_directory_path() /
                 ("qiso_test_curvature_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  std::filesystem::path directory_;
};

TEST_F(CurvatureStage, BundledParaboloidMatchesTheExactDirections)
{
  const std::string input = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/paraboloid.off";
  const Surface paraboloid = make_surface("paraboloid");
  for(const char* method : {"auto", "jet", "normal-cycle"})
  {
    SCOPED_TRACE(method);
    const std::string out = path(std::string("out-") + method);
    ASSERT_EQ(run_qiso(input + " --stage curvature --curvature " + method + " -o " + out), 0);
    const std::vector<Ply_vertex> vertices = read_curvature_ply(out + "/curvature.ply");
    ASSERT_EQ(vertices.size(), std::size_t(3005));
    for(const Ply_vertex& v : vertices)
    {
      ASSERT_TRUE(std::isfinite(v.kmax) && std::isfinite(v.kmin) && v.dmax.allFinite());
      ASSERT_GE(v.kmax, v.kmin);
      ASSERT_NEAR(v.dmax.norm(), 1, 1e-12);
    }
    // The vertices are the file's, in its order, at full precision.
    std::ifstream off(input);
    std::string keyword;
    std::size_t nv, nf, ne;
    off >> keyword >> nv >> nf >> ne;
    for(const Ply_vertex& v : vertices)
    {
      Vec3 p;
      off >> p.x() >> p.y() >> p.z();
      ASSERT_EQ(p, v.position);
    }
    const Errors r = graph_surface_errors(paraboloid, vertices);
    std::cout << "[ qiso --curvature " << method << " ] " << describe("bundled paraboloid", 0, r) << '\n';
    EXPECT_LE(r.mean_degrees, std::string(method) == "normal-cycle" ? 2.0 : 0.1);
    EXPECT_GE(r.dmax_is_max, 0.95);
    const std::string report = read_text(out + "/report.json");
    EXPECT_NE(report.find("\"curvature\": {"), std::string::npos);
    EXPECT_NE(report.find(std::string("\"method\": \"") + method + "\""), std::string::npos);
  }
  // --radius fixes the neighbourhood.
  ASSERT_EQ(run_qiso(input + " --stage curvature --radius 5 -o " + path("out-radius")), 0);
  EXPECT_NE(read_text(path("out-radius/report.json")).find("\"max_radius\": 5"), std::string::npos);
}

TEST_F(CurvatureStage, QuadMeshIsTriangulated)
{
  // z = 2x^2 + y^2 on a 55 x 55 grid of quads: about 3000 vertices, like the targets.
  const int n = 55;
  std::ofstream off(path("quads.off"));
  off.precision(17);
  off << "OFF\n" << (n + 1) * (n + 1) << ' ' << n * n << " 0\n";
  for(int j = 0; j <= n; ++j)
    for(int i = 0; i <= n; ++i)
    {
      const double x = -0.5 + double(i) / n, y = -0.5 + double(j) / n;
      off << x << ' ' << y << ' ' << 2 * x * x + y * y << '\n';
    }
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      const int a = j * (n + 1) + i;
      off << "4 " << a << ' ' << a + 1 << ' ' << a + n + 2 << ' ' << a + n + 1 << '\n';
    }
  off.close();
  ASSERT_EQ(run_qiso(path("quads.off") + " --stage curvature -o " + path("out")), 0);
  const std::vector<Ply_vertex> vertices = read_curvature_ply(path("out/curvature.ply"));
  ASSERT_EQ(vertices.size(), std::size_t((n + 1) * (n + 1)));
  const Errors r = graph_surface_errors(make_surface("paraboloid"), vertices);
  std::cout << "[ qiso on quads ] " << describe("paraboloid quad grid", 0, r) << '\n';
  EXPECT_LE(r.mean_degrees, 0.1);
  EXPECT_GE(r.dmax_is_max, 0.95);
  const std::string report = read_text(path("out/report.json"));
  EXPECT_NE(report.find("\"triangulated_polygons\": " + std::to_string(n * n)), std::string::npos);
  EXPECT_NE(report.find("\"triangles\": " + std::to_string(2 * n * n)), std::string::npos);
}

TEST_F(CurvatureStage, TooSmallMeshIsAnErrorWithoutOutput)
{
  std::ofstream off(path("two.off"));
  off << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.2\n3 0 1 2\n3 1 3 2\n";
  off.close();
  EXPECT_EQ(run_qiso(path("two.off") + " --stage curvature -o " + path("out")), 1);
  EXPECT_FALSE(std::filesystem::exists(path("out/curvature.ply")));
  EXPECT_FALSE(std::filesystem::exists(path("out/report.json")));
}

} // namespace
