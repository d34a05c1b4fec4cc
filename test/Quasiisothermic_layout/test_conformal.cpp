// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The quasiisothermic parameterization against exact ground truth: the Lobachevsky
// function against quadrature and closed forms; the conformal energy's gradient and
// Hessian against finite differences, its convexity; the solver on flat meshes (its own
// angles must give u = const); the boundary angle formula; the layout on the isothermic
// reference surfaces against their exact isothermic coordinates (fed the exact principal
// directions, and the default estimator's), under refinement, rigid motion, scaling and
// re-indexing; cones and Gauss-Bonnet on the quadrics; the cut graph; the projective
// interpolation weights; and the pipeline's layout stage, with qiso's files of it.

#include "reference_surfaces.h"

#include "../../src/qiso/cone_file.h"

#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/cut_graph.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/internal/lobachevsky.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/generators.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace QL = CGAL::Quasiisothermic_layout;
namespace fs = std::filesystem;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
using Cone = QL::Cone<vertex_descriptor>;
using Reference_surfaces::Reference_mesh;
using Reference_surfaces::Vec2;
using Reference_surfaces::Vec3;

namespace {

constexpr double pi = Reference_surfaces::pi;

// ---------------------------------------------------------------------------------------
// Fixtures: reference meshes (cached, they take a second each), their Surface_mesh with
// the exact directions' angles, and the parameterization.

const Reference_mesh& reference(const std::string& name, int vertices)
{
  static std::map<std::pair<std::string, int>, std::unique_ptr<Reference_mesh>> cache;
  auto& slot = cache[{name, vertices}];
  if(!slot) slot = std::make_unique<Reference_mesh>(Reference_surfaces::make_reference_mesh(name, vertices));
  return *slot;
}

struct Laid_out
{
  Mesh mesh;
  Mesh::Property_map<Mesh::Edge_index, double> alpha;
  Mesh::Property_map<Mesh::Halfedge_index, Kernel::Point_2> uv;
  Mesh::Property_map<Mesh::Vertex_index, double> log_scale;
  Mesh::Property_map<Mesh::Edge_index, bool> seam;
  QL::Parameterization_report report;
  QL::Modulus_statistics modulus;
};

// Builds the mesh with exact alpha; `transform` maps points and directions (rigid motion
// and scaling tests).
std::unique_ptr<Laid_out> prepare(const Reference_mesh& ref, double scale = 1,
                                  const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
                                  const Vec3& translation = Vec3::Zero())
{
  auto r = std::make_unique<Laid_out>();
  Reference_mesh moved = ref;
  for(Vec3& p : moved.points) p = scale * (rotation * p) + translation;
  Reference_surfaces::copy_to_polygon_mesh(moved, r->mesh);
  auto dmax = r->mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  for(auto v : r->mesh.vertices())
  {
    const Vec3 d = rotation * ref.frames[v].dmax;
    dmax[v] = Kernel::Vector_3(d.x(), d.y(), d.z());
  }
  r->alpha = r->mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(r->mesh, dmax, r->alpha);
  r->uv = r->mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  r->log_scale = r->mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  r->seam = r->mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
  return r;
}

void parameterize(Laid_out& r, const std::vector<Cone>& cones, QL::Parameterization_options options = {})
{
  QL::Quasiisothermic_parameterization<Mesh> p(options);
  r.report = p.parameterize(r.mesh, r.alpha, cones, r.uv, r.log_scale, r.seam);
  r.modulus = QL::compute_modulus(r.mesh, r.alpha, r.uv);
}

std::unique_ptr<Laid_out> lay_out(const Reference_mesh& ref)
{
  auto r = prepare(ref);
  parameterize(*r, {});
  return r;
}

// The vertex nearest to each exact umbilic, as a cone with the umbilic's sign.
std::vector<Cone> cones_at_umbilics(const Reference_mesh& ref, const Mesh& mesh)
{
  std::vector<Cone> cones;
  for(const auto& u : ref.umbilics)
  {
    double best = std::numeric_limits<double>::infinity();
    vertex_descriptor nearest;
    for(auto v : mesh.vertices())
    {
      const double d = (ref.points[v] - u.position).norm();
      if(d < best)
      {
        best = d;
        nearest = v;
      }
    }
    cones.push_back({nearest, u.twice_index});
  }
  return cones;
}

// A corner of v in some face: the uv of v when there are no seams.
Kernel::Point_2 vertex_uv(const Laid_out& r, vertex_descriptor v)
{
  for(auto h : CGAL::halfedges_around_target(r.mesh.halfedge(v), r.mesh))
    if(!r.mesh.is_border(h)) return r.uv[h];
  return Kernel::Point_2(0, 0);
}

// Relative RMS error of the least-squares fit w ~ a z + b (a similarity, orientation
// preserving), relative to the RMS spread of w.
double similarity_fit_error(const std::vector<std::complex<double>>& z, const std::vector<std::complex<double>>& w)
{
  std::complex<double> mz = 0, mw = 0;
  for(std::size_t i = 0; i < z.size(); ++i)
  {
    mz += z[i];
    mw += w[i];
  }
  mz /= double(z.size());
  mw /= double(z.size());
  std::complex<double> num = 0;
  double den = 0, spread = 0, residual = 0;
  for(std::size_t i = 0; i < z.size(); ++i)
  {
    num += std::conj(z[i] - mz) * (w[i] - mw);
    den += std::norm(z[i] - mz);
    spread += std::norm(w[i] - mw);
  }
  const std::complex<double> a = num / den;
  for(std::size_t i = 0; i < z.size(); ++i) residual += std::norm(w[i] - mw - a * (z[i] - mz));
  return std::sqrt(residual / spread);
}

double fit_to_exact_coordinates(const Reference_mesh& ref, const Laid_out& r)
{
  std::vector<std::complex<double>> z, w;
  for(auto v : r.mesh.vertices())
  {
    z.emplace_back(ref.parameters[v].x(), ref.parameters[v].y());
    const auto p = vertex_uv(r, v);
    w.emplace_back(p.x(), p.y());
  }
  return similarity_fit_error(z, w);
}

// The energy over the mesh's index.
struct Energy_fixture
{
  Mesh mesh;
  std::unique_ptr<QL::internal::Indexed_triangle_mesh> table;
  std::unique_ptr<QL::internal::Conformal_energy> energy;

  explicit Energy_fixture(const Reference_mesh& ref)
  {
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    table = std::make_unique<QL::internal::Indexed_triangle_mesh>(QL::internal::make_indexed_triangle_mesh(mesh));
    std::vector<double> log_length(table->number_of_edges());
    for(std::size_t e = 0; e < log_length.size(); ++e)
      log_length[e] = std::log((ref.points[table->edge_vertices[e][0]] - ref.points[table->edge_vertices[e][1]]).norm());
    // Targets: the surface angle sums, which satisfy Gauss-Bonnet exactly.
    std::vector<double> target(table->number_of_vertices());
    for(auto v : mesh.vertices()) target[v] = QL::internal::surface_angle_sum(v, mesh, get(CGAL::vertex_point, mesh));
    energy = std::make_unique<QL::internal::Conformal_energy>(table->corner_vertex, table->side_edge,
                                                              std::move(log_length), std::move(target));
  }
  std::size_t n() const { return table->number_of_vertices(); }
};

// The edges opposite the corners, as the solver's array interface takes them.
std::vector<std::array<int, 3>> opposite_edges(const QL::internal::Indexed_triangle_mesh& t)
{
  std::vector<std::array<int, 3>> opposite(t.number_of_faces());
  for(std::size_t f = 0; f < opposite.size(); ++f)
    for(int k = 0; k < 3; ++k) opposite[f][std::size_t(k)] = t.edge_opposite(int(f), k);
  return opposite;
}

// Hessian entry (i, j) from the cotangent weights: sum of w at i on the diagonal, -w_ij off it.
double hessian_entry(const QL::internal::Indexed_triangle_mesh& t, const QL::internal::Conformal_evaluation& e, int i,
                     int j)
{
  double h = 0;
  for(std::size_t k = 0; k < t.number_of_edges(); ++k)
  {
    const int a = t.edge_vertices[k][0], b = t.edge_vertices[k][1];
    if(i == j && (a == i || b == i)) h += e.edge_weight[k];
    if(i != j && ((a == i && b == j) || (a == j && b == i))) h -= e.edge_weight[k];
  }
  return h;
}

std::vector<double> random_vector(std::size_t n, double amplitude, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-amplitude, amplitude);
  std::vector<double> v(n);
  for(double& x : v) x = uni(rng);
  return v;
}

fs::path fresh_directory(const std::string& name)
{
  const fs::path d = fs::temp_directory_path() / ("qiso_test_conformal_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

} // namespace

// ---------------------------------------------------------------------------------------
// Milnor's Lobachevsky function.

TEST(Lobachevsky, ClosedFormValues)
{
  // L(pi/4) = G/2 (Catalan's constant), L(pi/6) = Cl2(pi/3)/2, L(pi/2) = L(0) = 0.
  const double catalan = 0.915965594177219015054603514932384110774;
  const double clausen_pi_3 = 1.014941606409653625021202554274520285941689;
  EXPECT_NEAR(QL::internal::lobachevsky(pi / 4), catalan / 2, 2e-16);
  EXPECT_NEAR(QL::internal::lobachevsky(pi / 6), clausen_pi_3 / 2, 2e-16);
  EXPECT_NEAR(QL::internal::lobachevsky(pi / 3), clausen_pi_3 / 3, 2e-16); // L(pi/3) = (2/3) L(pi/6)
  EXPECT_NEAR(QL::internal::lobachevsky(pi / 2), 0, 1e-16);
  EXPECT_EQ(QL::internal::lobachevsky(0), 0);
  EXPECT_NEAR(QL::internal::zeta_even(2), pi * pi / 6, 1e-15);
  EXPECT_NEAR(QL::internal::zeta_even(4), std::pow(pi, 4) / 90, 1e-15);
}

TEST(Lobachevsky, MatchesQuadratureParityPeriodAndDerivative)
{
  // -int_0^x log(2 sin t) dt = x - x log(2x) - int_0^x log(sin t / t) dt; the last
  // integrand is smooth on [0, pi/2]: composite Simpson with 20000 intervals.
  auto quadrature = [](double x) {
    auto f = [](double t) { return t == 0 ? 0.0 : std::log(std::sin(t) / t); };
    const int n = 20000;
    const double h = x / n;
    double s = f(0) + f(x);
    for(int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(i * h);
    return x - x * std::log(2 * x) - s * h / 3;
  };
  double worst = 0;
  for(double x = 0.01; x <= pi / 2 + 1e-12; x += 0.0731)
  {
    const double L = QL::internal::lobachevsky(x);
    worst = std::max(worst, std::abs(L - quadrature(x)));
    EXPECT_NEAR(QL::internal::lobachevsky(-x), -L, 1e-16);
    EXPECT_NEAR(QL::internal::lobachevsky(x + pi), L, 1e-15);
    EXPECT_NEAR(QL::internal::lobachevsky(x - 3 * pi), L, 1e-14);
    EXPECT_NEAR(QL::internal::lobachevsky(pi - x), -L, 1e-15);
    // Duplication formula L(2x) = 2 L(x) + 2 L(x + pi/2).
    EXPECT_NEAR(QL::internal::lobachevsky(2 * x),
                2 * QL::internal::lobachevsky(x) + 2 * QL::internal::lobachevsky(x + pi / 2), 2e-15);
    const double h = 1e-5 * x;
    const double derivative = (QL::internal::lobachevsky(x + h) - QL::internal::lobachevsky(x - h)) / (2 * h);
    EXPECT_NEAR(derivative, -std::log(2 * std::sin(x)), 1e-8);
  }
  EXPECT_LT(worst, 2e-15);
}

// ---------------------------------------------------------------------------------------
// The conformal energy.

TEST(ConformalEnergy, TriangleAnglesFromLengths)
{
  std::array<double, 3> angle, cot;
  EXPECT_TRUE(QL::internal::triangle_angles_from_lengths({1, 1, 1}, angle, cot));
  for(int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(angle[k], pi / 3, 1e-15);
    EXPECT_NEAR(cot[k], 1 / std::sqrt(3.0), 1e-15);
  }
  EXPECT_TRUE(QL::internal::triangle_angles_from_lengths({5, 3, 4}, angle, cot));
  EXPECT_NEAR(angle[0], pi / 2, 1e-15);
  EXPECT_NEAR(angle[1], std::asin(0.6), 1e-15);
  EXPECT_NEAR(cot[0], 0, 1e-15);
  EXPECT_NEAR(angle[0] + angle[1] + angle[2], pi, 1e-15);
  // A needle keeps accurate angles.
  EXPECT_TRUE(QL::internal::triangle_angles_from_lengths({1e-7, 1, 1}, angle, cot));
  EXPECT_NEAR(angle[0], 2 * std::asin(0.5e-7), 1e-22);
  EXPECT_NEAR(angle[1], (pi - 2 * std::asin(0.5e-7)) / 2, 1e-15);
  // Violated triangle inequality: (pi, 0, 0) with zero weights.
  EXPECT_FALSE(QL::internal::triangle_angles_from_lengths({1, 3, 1}, angle, cot));
  EXPECT_EQ(angle[1], pi);
  EXPECT_EQ(angle[0] + angle[2], 0);
  EXPECT_EQ(cot[0] + cot[1] + cot[2], 0);
}

TEST(ConformalEnergy, TriangleAnglesAddUpToPiAndMatchTheLawOfCosines)
{
  // The largest angle is pi minus the other two: the three add up to pi (as rounded to
  // double) up to about one rounding, without a bias that would add up over a million
  // triangles; each angle and cotangent agrees with the law of cosines.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uni(0.05, 1.0);
  const int count = 200000;
  long double bias = 0;
  double worst_sum = 0, worst_angle = 0, worst_cot = 0;
  for(int k = 0; k < count; ++k)
  {
    const std::array<double, 3> l{uni(rng), uni(rng), uni(rng)};
    std::array<double, 3> angle, cot;
    if(!QL::internal::triangle_angles_from_lengths(l, angle, cot)) continue;
    const double sum = angle[0] + angle[1] + angle[2];
    worst_sum = std::max(worst_sum, std::abs(sum - pi));
    bias += (static_cast<long double>(angle[0]) + angle[1] + angle[2]) - pi;
    for(int i = 0; i < 3; ++i)
    {
      const double a = l[i], b = l[(i + 1) % 3], c = l[(i + 2) % 3];
      const double cosine = (b * b + c * c - a * a) / (2 * b * c);
      if(std::abs(cosine) > 0.99) continue; // acos is ill-conditioned there
      worst_angle = std::max(worst_angle, std::abs(angle[i] - std::acos(cosine)));
      worst_cot = std::max(worst_cot, std::abs(cot[i] - cosine / std::sqrt(1 - cosine * cosine)) / (1 + std::abs(cot[i])));
    }
  }
  EXPECT_LE(worst_sum, 4.5e-16) << "at most about one rounding of pi";
  EXPECT_LT(std::abs(double(bias)), 2e-13) << "no bias: random roundings add up to about sqrt(count) ulps";
  EXPECT_LT(worst_angle, 1e-12);
  EXPECT_LT(worst_cot, 1e-11);
}

TEST(ConformalEnergy, GradientAndHessianMatchFiniteDifferences)
{
  Energy_fixture fx(reference("enneper", 300));
  const std::size_t n = fx.n();
  for(const double amplitude : {0.3, 1.5})
  {
    std::vector<double> u = random_vector(n, amplitude, 3);
    QL::internal::Conformal_evaluation at;
    fx.energy->evaluate(u, at, true);
    if(amplitude > 1) EXPECT_GT(at.degenerate_triangles, 0u) << "the large step must leave the triangle inequality";
    else EXPECT_EQ(at.degenerate_triangles, 0u);
    const double h = 1e-5;
    double worst_gradient = 0, worst_hessian = 0;
    for(std::size_t i = 0; i < n; ++i)
    {
      std::vector<double> up = u, down = u;
      up[i] += h;
      down[i] -= h;
      const double fd = (fx.energy->energy(up) - fx.energy->energy(down)) / (2 * h);
      worst_gradient = std::max(worst_gradient, std::abs(fd - at.gradient[i]));
      if(amplitude > 1) continue; // the Hessian jumps where a triangle degenerates
      // Column i of the Hessian: the derivative of the gradient along u_i.
      QL::internal::Conformal_evaluation gp, gm;
      up[i] = u[i] + 1e-6;
      down[i] = u[i] - 1e-6;
      fx.energy->evaluate(up, gp, false);
      fx.energy->evaluate(down, gm, false);
      for(std::size_t j = 0; j < n; ++j)
      {
        const double fd_h = (gp.gradient[j] - gm.gradient[j]) / 2e-6;
        const double exact = hessian_entry(*fx.table, at, int(j), int(i));
        worst_hessian = std::max(worst_hessian, std::abs(fd_h - exact));
      }
    }
    EXPECT_LT(worst_gradient, 1e-6) << "amplitude " << amplitude;
    if(amplitude < 1) EXPECT_LT(worst_hessian, 1e-6);
  }
}

TEST(ConformalEnergy, ConvexAlongRandomLinesAndGaugeInvariant)
{
  Energy_fixture fx(reference("catenoid", 400));
  const std::size_t n = fx.n();
  std::size_t degenerate_seen = 0;
  for(unsigned line = 0; line < 12; ++line)
  {
    const std::vector<double> u0 = random_vector(n, 0.5, 100 + line), d = random_vector(n, 1.0, 200 + line);
    const int steps = 81;
    const double t0 = -2, dt = 4.0 / (steps - 1);
    std::vector<double> e(steps);
    QL::internal::Conformal_evaluation ev;
    for(int k = 0; k < steps; ++k)
    {
      std::vector<double> u(n);
      for(std::size_t i = 0; i < n; ++i) u[i] = u0[i] + (t0 + k * dt) * d[i];
      fx.energy->evaluate(u, ev, false);
      e[k] = ev.energy;
      degenerate_seen += ev.degenerate_triangles;
    }
    for(int k = 1; k + 1 < steps; ++k)
      EXPECT_GE(e[k - 1] - 2 * e[k] + e[k + 1], -1e-9 * (1 + std::abs(e[k]))) << "line " << line << " step " << k;
  }
  EXPECT_GT(degenerate_seen, 0u) << "the lines must cross the extended (degenerate) region";

  // With Gauss-Bonnet-balanced targets, u -> u + c leaves the energy unchanged.
  const std::vector<double> u = random_vector(n, 0.3, 9);
  std::vector<double> shifted = u;
  for(double& x : shifted) x += 0.7;
  EXPECT_NEAR(fx.energy->energy(u), fx.energy->energy(shifted), 1e-9 * std::abs(fx.energy->energy(u)));
}

// ---------------------------------------------------------------------------------------
// The solver.

TEST(ConformalSolver, ReproducesAFlatMeshFromItsOwnAngles)
{
  // A planar irregular mesh (the (s,t) triangulation itself) with its own angle sums as
  // targets: from a random start the solver must return u = const.
  const Reference_mesh& ref = reference("enneper", 2000);
  Reference_mesh flat = ref;
  for(std::size_t i = 0; i < flat.points.size(); ++i) flat.points[i] = Vec3(ref.parameters[i].x(), ref.parameters[i].y(), 0);
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(flat, mesh);
  auto target = mesh.add_property_map<vertex_descriptor, double>("v:target").first;
  auto u = mesh.add_property_map<vertex_descriptor, double>("v:u").first;
  auto length = mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
  for(auto v : mesh.vertices()) target[v] = QL::internal::surface_angle_sum(v, mesh, mesh.points());
  for(auto e : mesh.edges()) length[e] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(mesh.halfedge(e))),
                                                                          mesh.point(mesh.target(mesh.halfedge(e)))));
  const std::vector<double> start = random_vector(mesh.number_of_vertices(), 0.5, 11);
  for(auto v : mesh.vertices()) u[v] = start[v];
  QL::Discrete_conformal_map_solver<Mesh> solver;
  const QL::Conformal_solve_report r = solver.solve(mesh, length, target, u);
  EXPECT_LE(r.max_angle_error, 1e-10);
  EXPECT_GT(r.initial_max_angle_error, 0.1);
  double lo = 1e300, hi = -1e300;
  for(auto v : mesh.vertices())
  {
    lo = std::min(lo, u[v]);
    hi = std::max(hi, u[v]);
  }
  EXPECT_LT(hi - lo, 1e-9) << "u must be constant";
  std::cout << "[flat mesh] " << r.iterations << " Newton steps from a random start, u spread " << hi - lo << '\n';

  // The whole parameterization on the flat mesh with a constant line field: the layout is
  // the mesh itself up to a similarity.
  auto laid = prepare(flat);
  auto dmax = laid->mesh.property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  for(auto v : laid->mesh.vertices()) dmax[v] = Kernel::Vector_3(0.8, 0.6, 0);
  QL::compute_curvature_line_angles(laid->mesh, dmax, laid->alpha);
  parameterize(*laid, {});
  std::vector<std::complex<double>> z, w;
  for(auto v : laid->mesh.vertices())
  {
    z.emplace_back(flat.points[v].x(), flat.points[v].y());
    const auto p = vertex_uv(*laid, v);
    w.emplace_back(p.x(), p.y());
  }
  EXPECT_LT(similarity_fit_error(z, w), 1e-11);
  EXPECT_LT(laid->modulus.max, 1e-10);
  double ulo = 1e300, uhi = -1e300;
  for(auto v : laid->mesh.vertices())
  {
    ulo = std::min(ulo, laid->log_scale[v]);
    uhi = std::max(uhi, laid->log_scale[v]);
  }
  EXPECT_LT(uhi - ulo, 1e-9);
}

TEST(ConformalSolver, SolverTraitsModelsAgreeAndReuseTheAnalysis)
{
  const Reference_mesh& ref = reference("torus", 1500);
  auto run = [&](auto solver, QL::Conformal_solve_report& report) {
    auto r = prepare(ref);
    QL::Quasiisothermic_parameterization<Mesh, decltype(solver)> p(QL::Parameterization_options(), solver);
    r->report = p.parameterize(r->mesh, r->alpha, {}, r->uv, r->log_scale, r->seam);
    report = r->report.conformal;
    std::vector<double> u;
    for(auto v : r->mesh.vertices()) u.push_back(r->log_scale[v]);
    return u;
  };
  using Eigen_matrix = Eigen::SparseMatrix<double>;
  QL::Conformal_solve_report a, b, c;
  const auto ua = run(QL::Discrete_conformal_map_solver<Mesh, QL::Simplicial_ldlt_solver_traits>(), a);
  const auto ub = run(QL::Discrete_conformal_map_solver<Mesh, CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<Eigen_matrix>>>(), b);
  const auto uc = run(QL::Discrete_conformal_map_solver<Mesh>(), c);
  EXPECT_EQ(a.symbolic_analyses, 1u);
  EXPECT_GE(a.factorizations, 1u);
  EXPECT_LE(a.factorizations, a.iterations);
  EXPECT_EQ(b.symbolic_analyses, b.factorizations) << "CGAL's traits analyse in every factorization";
  EXPECT_EQ(c.symbolic_analyses, 1u);
  for(std::size_t i = 0; i < ua.size(); ++i)
  {
    EXPECT_NEAR(ua[i], ub[i], 1e-9);
    EXPECT_NEAR(ua[i], uc[i], 1e-9);
  }
  std::cout << "[solvers] " << a.solver << ": " << a.seconds << " s; " << b.solver << ": " << b.seconds << " s; "
            << c.solver << ": " << c.seconds << " s\n";
}

TEST(ConformalSolver, FailsWithAClearError)
{
  const Reference_mesh& ref = reference("enneper", 400);
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
  auto target = mesh.add_property_map<vertex_descriptor, double>("v:target").first;
  auto u = mesh.add_property_map<vertex_descriptor, double>("v:u", 0.0).first;
  auto length = mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
  for(auto e : mesh.edges()) length[e] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(mesh.halfedge(e))),
                                                                          mesh.point(mesh.target(mesh.halfedge(e)))));
  for(auto v : mesh.vertices()) target[v] = QL::internal::surface_angle_sum(v, mesh, mesh.points());
  QL::Discrete_conformal_map_solver<Mesh> solver;

  // Targets that violate Gauss-Bonnet.
  target[vertex_descriptor(0)] += 0.1;
  try
  {
    solver.solve(mesh, length, target, u);
    ADD_FAILURE() << "no error";
  }
  catch(const QL::Conformal_map_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("Gauss-Bonnet"), std::string::npos) << e.what();
  }
  target[vertex_descriptor(0)] -= 0.1;

  // Balanced but infeasible: an interior vertex of degree d cannot have an angle sum above
  // d pi. The solver must give up with a message, not loop or return garbage.
  vertex_descriptor inner;
  for(auto v : mesh.vertices())
    if(!mesh.is_border(v)) inner = v;
  const double excess = (mesh.degree(inner) + 1.0) * pi - target[inner];
  target[inner] += excess;
  for(auto v : mesh.vertices())
    if(v != inner) target[v] -= excess / double(mesh.number_of_vertices() - 1);
  try
  {
    solver.solve(mesh, length, target, u);
    ADD_FAILURE() << "no error";
  }
  catch(const QL::Conformal_map_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("Newton steps"), std::string::npos) << e.what();
  }
}

namespace {

// A model of SparseLinearAlgebraWithFactorTraits_d whose matrix exposes nothing but the
// concept (no Eigen storage), so that the solver takes its generic path: a fresh matrix
// filled through add_coef for every factorization.
struct Plain_ldlt_traits
{
  using NT = double;
  using Vector = CGAL::Eigen_vector<double>;
  class Matrix
  {
  public:
    explicit Matrix(int dimension) : n_(dimension) {}
    Matrix(int rows, int columns) : n_(rows) { CGAL_assertion(rows == columns); }
    int row_dimension() const { return n_; }
    int column_dimension() const { return n_; }
    void add_coef(std::size_t i, std::size_t j, double v) { entries_.emplace_back(int(i), int(j), v); }
    void set_coef(std::size_t i, std::size_t j, double v, bool = false) { add_coef(i, j, v - get_coef(i, j)); }
    double get_coef(std::size_t i, std::size_t j) const
    {
      double sum = 0;
      for(const auto& t : entries_)
        if(t.row() == int(i) && t.col() == int(j)) sum += t.value();
      return sum;
    }
    const std::vector<Eigen::Triplet<double>>& entries() const { return entries_; }

  private:
    int n_;
    std::vector<Eigen::Triplet<double>> entries_;
  };

  std::shared_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> ldlt =
    std::make_shared<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();

  bool factor(const Matrix& A, double& D)
  {
    D = 1;
    Eigen::SparseMatrix<double> M(A.row_dimension(), A.column_dimension());
    M.setFromTriplets(A.entries().begin(), A.entries().end());
    ldlt->compute(M);
    return ldlt->info() == Eigen::Success;
  }
  bool linear_solver(const Vector& B, Vector& X)
  {
    X.eigen_object() = ldlt->solve(B.eigen_object());
    return ldlt->info() == Eigen::Success;
  }
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, double& D) { return factor(A, D) && linear_solver(B, X); }
};

// The roof with a cone at each exact umbilic and the curvature line boundary angles, as
// arrays for the solver: the initial angle error is pi at the cones.
struct Roof_problem
{
  std::unique_ptr<Laid_out> laid;
  std::unique_ptr<QL::internal::Indexed_triangle_mesh> table;
  std::vector<double> log_length, target;

  explicit Roof_problem(int vertices)
  {
    const Reference_mesh& ref = reference("roof", vertices);
    laid = prepare(ref);
    table =
      std::make_unique<QL::internal::Indexed_triangle_mesh>(QL::internal::make_indexed_triangle_mesh(laid->mesh));
    std::vector<double> theta(table->number_of_vertices(), 2 * pi);
    auto theta_map = boost::make_iterator_property_map(theta.begin(), get(CGAL::vertex_index, laid->mesh));
    QL::compute_boundary_angles(laid->mesh, laid->alpha, theta_map);
    for(const Cone& c : cones_at_umbilics(ref, laid->mesh)) theta[std::size_t(c.vertex)] = 2 * pi - c.curvature_over_pi * pi;
    target = theta;
    log_length.resize(table->number_of_edges());
    for(std::size_t e = 0; e < log_length.size(); ++e)
      log_length[e] = std::log((ref.points[table->edge_vertices[e][0]] - ref.points[table->edge_vertices[e][1]]).norm());
  }

  template <class Solver>
  QL::Conformal_solve_report solve(Solver& solver, std::vector<double>& u) const
  {
    u.assign(target.size(), 0.0);
    return solver.solve(table->corner_vertex, opposite_edges(*table), log_length, target, u);
  }
};

} // namespace

TEST(ConformalSolver, ReusesTheFactorizationAcrossNewtonStepsWithAnyTraits)
{
  const Roof_problem roof(3000);
  std::vector<double> u_reuse, u_fresh, u_plain, u_plain_fresh;

  QL::Discrete_conformal_map_solver<Mesh> reuse;
  const QL::Conformal_solve_report a = roof.solve(reuse, u_reuse);
  QL::Discrete_conformal_map_solver<Mesh> fresh;
  fresh.set_max_iterations_with_earlier_factorization(0);
  const QL::Conformal_solve_report b = roof.solve(fresh, u_fresh);
  QL::Discrete_conformal_map_solver<Mesh, Plain_ldlt_traits> plain;
  const QL::Conformal_solve_report c = roof.solve(plain, u_plain);
  QL::Discrete_conformal_map_solver<Mesh, Plain_ldlt_traits> plain_fresh;
  plain_fresh.set_max_iterations_with_earlier_factorization(0);
  const QL::Conformal_solve_report d = roof.solve(plain_fresh, u_plain_fresh);

  std::printf("[reuse] %s: %zu Newton steps, %zu factorizations, %zu back-substitutions, %zu steps with an earlier "
              "factorization; without reuse %zu factorizations\n",
              a.solver.c_str(), a.iterations, a.factorizations, a.linear_solver_iterations,
              a.steps_with_earlier_factorization, b.factorizations);
  for(const auto* r : {&a, &b, &c, &d})
  {
    EXPECT_GT(r->initial_max_angle_error, 3) << "the cones start at an error of pi";
    EXPECT_LE(r->max_angle_error, 1e-10);
    EXPECT_LE(r->iterations, 10u);
    EXPECT_GE(r->linear_solver_iterations, r->iterations);
    EXPECT_FALSE(r->stopped_at_round_off);
    EXPECT_EQ(r->angle_error_bound, 0);
  }
  // With reuse, most steps need no new factorization; without, every step factorizes.
  EXPECT_GE(a.steps_with_earlier_factorization, 1u);
  EXPECT_LT(a.factorizations, a.iterations);
  EXPECT_EQ(a.factorizations + a.steps_with_earlier_factorization, a.iterations);
  EXPECT_EQ(a.symbolic_analyses, 1u);
  EXPECT_EQ(b.factorizations, b.iterations);
  EXPECT_EQ(b.steps_with_earlier_factorization, 0u);
  EXPECT_EQ(b.symbolic_analyses, 1u);
  // The generic path (matrix through add_coef only) counts its own factorizations, each
  // with its ordering.
  EXPECT_GE(c.steps_with_earlier_factorization, 1u);
  EXPECT_EQ(c.factorizations + c.steps_with_earlier_factorization, c.iterations);
  EXPECT_EQ(d.factorizations, d.iterations);
  // All four find the same scale factors (the same vertex keeps u = 0).
  for(std::size_t i = 0; i < u_reuse.size(); ++i)
  {
    ASSERT_NEAR(u_reuse[i], u_fresh[i], 1e-9) << i;
    ASSERT_NEAR(u_reuse[i], u_plain[i], 1e-9) << i;
    ASSERT_NEAR(u_reuse[i], u_plain_fresh[i], 1e-9) << i;
  }
  // The solution has the target angle sums.
  QL::internal::Conformal_energy energy(roof.table->corner_vertex, roof.table->side_edge, roof.log_length, roof.target);
  QL::internal::Conformal_evaluation at;
  energy.evaluate(u_reuse, at, false);
  for(double g : at.gradient) ASSERT_LE(std::abs(g), 1e-10);
}

TEST(ConformalSolver, SpreadsTheGaussBonnetResidualOfTheTargets)
{
  // The accurate residual: a million interior-like targets 2 pi (rounded) over two million
  // triangles balance exactly, which naive summation misses by about 1e-10.
  std::vector<double> theta(1000000, 2 * pi);
  EXPECT_LE(std::abs(QL::internal::gauss_bonnet_residual(theta, 2000000)), 1e-15);
  theta[17] += 3e-12;
  EXPECT_NEAR(QL::internal::gauss_bonnet_residual(theta, 2000000), 3e-12, 1e-15);

  // A flat mesh with its own angle sums, one target raised by 5e-9: within the accepted
  // Gauss-Bonnet residual, far above the tolerance. The solver spreads it over all
  // vertices (5e-9 / n each) instead of leaving it at the vertex of fixed u.
  const Reference_mesh& ref = reference("enneper", 2000);
  Reference_mesh flat = ref;
  for(std::size_t i = 0; i < flat.points.size(); ++i) flat.points[i] = Vec3(ref.parameters[i].x(), ref.parameters[i].y(), 0);
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(flat, mesh);
  const QL::internal::Indexed_triangle_mesh table = QL::internal::make_indexed_triangle_mesh(mesh);
  const std::size_t n = table.number_of_vertices();
  std::vector<double> log_length(table.number_of_edges()), target(n);
  for(std::size_t e = 0; e < log_length.size(); ++e)
    log_length[e] = std::log((flat.points[table.edge_vertices[e][0]] - flat.points[table.edge_vertices[e][1]]).norm());
  for(auto v : mesh.vertices()) target[v] = QL::internal::surface_angle_sum(v, mesh, mesh.points());
  const double raise = 5e-9;
  for(std::size_t i : {std::size_t(0), n - 1}) // once away from the fixed vertex (n - 1), once at it
  {
    std::vector<double> raised = target, u(n, 0.0);
    raised[i] += raise;
    QL::Discrete_conformal_map_solver<Mesh> solver;
    const QL::Conformal_solve_report r = solver.solve(table.corner_vertex, opposite_edges(table), log_length, raised, u);
    EXPECT_NEAR(r.gauss_bonnet_residual, raise, 1e-12);
    EXPECT_LE(r.max_angle_error, 1e-10);
    QL::internal::Conformal_energy energy(table.corner_vertex, table.side_edge, log_length, raised);
    QL::internal::Conformal_evaluation at;
    energy.evaluate(u, at, false);
    for(std::size_t j = 0; j < n; ++j) ASSERT_NEAR(at.gradient[j], raise / double(n), 1e-10) << "vertex " << j;
  }
}

TEST(ConformalSolver, StopsAtTheRoundOffOfTheAngleSumsAndSaysSo)
{
  // A tolerance below what double precision resolves: the solve stops once the error no
  // longer decreases, within its round-off bound, and reports it; it does not throw or
  // run to the iteration limit.
  const Roof_problem roof(3000);
  std::vector<double> u;
  QL::Discrete_conformal_map_solver<Mesh> solver(1e-18, 30);
  const QL::Conformal_solve_report r = roof.solve(solver, u);
  std::printf("[round-off] stopped after %zu Newton steps at a max angle error of %.3g, bound %.3g\n", r.iterations,
              r.max_angle_error, r.angle_error_bound);
  EXPECT_TRUE(r.stopped_at_round_off);
  EXPECT_GT(r.max_angle_error, 1e-18);
  EXPECT_GT(r.angle_error_bound, 0);
  EXPECT_LT(r.angle_error_bound, 1e-12) << "a bound of the round-off, not of the discretization";
  EXPECT_LE(r.max_angle_error, 4 * r.angle_error_bound);
  EXPECT_LT(r.iterations, 30u);
  // The bound is a bound: a perturbation of u by one rounding changes the angle sums by
  // less than it.
  QL::internal::Conformal_energy energy(roof.table->corner_vertex, roof.table->side_edge, roof.log_length, roof.target);
  QL::internal::Conformal_evaluation at, perturbed;
  energy.evaluate(u, at, false);
  std::vector<double> v = u;
  for(std::size_t i = 0; i < v.size(); ++i) v[i] = i % 2 ? std::nextafter(v[i], 1e300) : std::nextafter(v[i], -1e300);
  energy.evaluate(v, perturbed, false);
  const std::vector<double> bound = energy.angle_error_round_off_bounds(u);
  for(std::size_t i = 0; i < v.size(); ++i) ASSERT_LE(std::abs(perturbed.gradient[i] - at.gradient[i]), bound[i]) << i;
}

// ---------------------------------------------------------------------------------------
// Boundary angles and Gauss-Bonnet.

TEST(BoundaryAngles, InteriorAngleFormula)
{
  // Walking counterclockwise along +u (alpha = pi/2) and turning left by 60 degrees
  // (direction (1/2, sqrt(3)/2): tan alpha = du/dv, alpha = pi/6) leaves an interior
  // angle of 120 degrees.
  EXPECT_NEAR(QL::boundary_interior_angle(pi / 2, pi / 6, 2.0), 2 * pi / 3, 1e-15);
  // Turning right by 60 degrees: 240 degrees.
  EXPECT_NEAR(QL::boundary_interior_angle(pi / 2, -pi / 6, 4.0), 4 * pi / 3, 1e-15);
  // The representative modulo pi closest to the surface angle: a right angle or 3/2 pi.
  EXPECT_NEAR(QL::boundary_interior_angle(pi / 2, 0, 1.4), pi / 2, 1e-15);
  EXPECT_NEAR(QL::boundary_interior_angle(pi / 2, 0, 4.4), 3 * pi / 2, 1e-15);
  // Straight on: pi; and never zero, however small the surface angle.
  EXPECT_NEAR(QL::boundary_interior_angle(0.3, 0.3, 3.0), pi, 1e-15);
  EXPECT_NEAR(QL::boundary_interior_angle(0.3, 0.3, 0.2), pi, 1e-15);
  EXPECT_NEAR(QL::boundary_interior_angle(0.3, 0.3, 6.0), 2 * pi, 1e-15);
}

TEST(BoundaryAngles, GaussBonnetBookkeepingAndErrors)
{
  // The paraboloid's curvature lines turn by 0 along its boundary: it needs +2 pi of cones.
  const Reference_mesh& ref = reference("paraboloid", 3000);
  auto r = prepare(ref);
  auto theta = r->mesh.add_property_map<vertex_descriptor, double>("v:theta").first;
  const QL::Boundary_angles_summary s = QL::compute_boundary_angles(r->mesh, r->alpha, theta);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(s.boundary_curvature_over_pi, 0);
  EXPECT_EQ(s.required_cone_curvature_over_pi, 2);
  EXPECT_NEAR(s.boundary_curvature, 0, 1e-10);
  EXPECT_LE(s.max_deviation_from_surface, pi / 2);
  const std::vector<Cone> cones = cones_at_umbilics(ref, r->mesh);
  ASSERT_EQ(cones.size(), 2u);
  const QL::Gauss_bonnet_balance b = QL::check_gauss_bonnet(s, cones);
  EXPECT_NEAR(b.residual, 0, 1e-10);
  EXPECT_EQ(b.cone_curvature_over_pi, 2);
  for(const std::vector<Cone>& wrong : {std::vector<Cone>{}, std::vector<Cone>{cones[0]},
                                        std::vector<Cone>{{cones[0].vertex, -1}, {cones[1].vertex, -1}}})
  {
    try
    {
      QL::check_gauss_bonnet(s, wrong);
      ADD_FAILURE() << "no error";
    }
    catch(const QL::Gauss_bonnet_error& e)
    {
      EXPECT_NE(std::string(e.what()).find("must add up to a curvature of 2 pi"), std::string::npos) << e.what();
    }
  }
  // The parameterization refuses the missing cones before any work.
  EXPECT_THROW(parameterize(*r, {}), QL::Gauss_bonnet_error);
}

// ---------------------------------------------------------------------------------------
// The layout on the isothermic surfaces.

TEST(Parameterization, IsothermicSurfacesGiveTheExactIsothermicCoordinates)
{
  for(const std::string& name : Reference_surfaces::isothermic_surface_names())
  {
    const Reference_mesh& ref = reference(name, 3000);
    auto r = lay_out(ref);
    const double fit = fit_to_exact_coordinates(ref, *r);
    const auto& c = r->report.conformal;
    std::printf("[%s] V=%zu modulus mean %.3g max %.3g std %.3g; fit %.3g; Newton %zu, angle error %.2g, "
                "boundary alignment %.2g, flipped %zu\n",
                name.c_str(), r->mesh.number_of_vertices(), r->modulus.mean, r->modulus.max,
                r->modulus.standard_deviation, fit, c.iterations, c.max_angle_error,
                r->report.max_boundary_alignment_error, r->report.flipped_triangles);
    EXPECT_EQ(r->report.boundary.required_cone_curvature_over_pi, 0) << name;
    EXPECT_LE(r->modulus.mean, 0.002) << name;
    EXPECT_LE(r->modulus.max, 0.03) << name;
    EXPECT_LE(fit, 5e-4) << name;
    EXPECT_EQ(r->report.flipped_triangles, 0u) << name;
    EXPECT_LE(c.iterations, 10u) << name;
    EXPECT_LE(c.max_angle_error, 1e-10) << name;
    EXPECT_EQ(c.symbolic_analyses, 1u) << name;
    EXPECT_EQ(r->report.seam_edges, 0u) << name;
    // Every boundary edge meets the v axis at its alpha, recomputed from the corners.
    EXPECT_LE(r->report.max_boundary_alignment_error, 1e-9) << name;
    EXPECT_LE(r->modulus.boundary_max, 1e-9) << name;
    EXPECT_EQ(r->modulus.edges, r->mesh.number_of_edges());
  }
}

TEST(Parameterization, EstimatedDirectionsGiveTheExactCurvatureLines)
{
  // The whole chain as a user runs it: the default curvature estimator's directions give
  // alpha, the layout follows them, and its modulus is measured against the exact
  // principal directions (the test above feeds the exact ones).
  for(const std::string& name : Reference_surfaces::isothermic_surface_names())
  {
    const Reference_mesh& ref = reference(name, 3000);
    auto r = prepare(ref);
    const auto exact_alpha = r->mesh.add_property_map<Mesh::Edge_index, double>("e:exact_alpha").first;
    for(auto e : r->mesh.edges()) exact_alpha[e] = r->alpha[e];
    auto kmax = r->mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
    auto kmin = r->mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
    auto dmax = r->mesh.property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
    auto dmin = r->mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;
    QL::estimate_principal_curvatures(r->mesh, kmax, kmin, dmax, dmin);
    QL::compute_curvature_line_angles(r->mesh, dmax, r->alpha);
    parameterize(*r, {});
    const QL::Modulus_statistics against_exact = QL::compute_modulus(r->mesh, exact_alpha, r->uv);
    const double fit = fit_to_exact_coordinates(ref, *r);
    std::printf("[%s, estimated directions] modulus against the exact directions: mean %.3g max %.3g; "
                "against the estimated ones: mean %.3g; fit %.3g; Newton %zu, flipped %zu\n",
                name.c_str(), against_exact.mean, against_exact.max, r->modulus.mean, fit,
                r->report.conformal.iterations, r->report.flipped_triangles);
    EXPECT_EQ(r->report.boundary.required_cone_curvature_over_pi, 0) << name;
    EXPECT_LE(against_exact.mean, 0.002) << name;
    EXPECT_LE(against_exact.max, 0.03) << name;
    EXPECT_EQ(r->report.flipped_triangles, 0u) << name;
    EXPECT_LE(r->report.conformal.iterations, 10u) << name;
    EXPECT_LE(r->report.conformal.max_angle_error, 1e-10) << name;
  }
}

TEST(Parameterization, ConvergesToTheIsothermicCoordinatesUnderRefinement)
{
  std::vector<double> fit, mean;
  std::vector<std::size_t> sizes;
  for(int n : {1000, 4000, 16000})
  {
    const Reference_mesh& ref = reference("enneper", n);
    auto r = lay_out(ref);
    fit.push_back(fit_to_exact_coordinates(ref, *r));
    mean.push_back(r->modulus.mean);
    sizes.push_back(r->mesh.number_of_vertices());
    std::printf("[refinement] enneper V=%zu: fit %.3g, mean modulus %.3g, Newton %zu\n", sizes.back(), fit.back(),
                mean.back(), r->report.conformal.iterations);
  }
  // Four times the vertices halve the edge length; a second-order method divides the error by 4.
  for(std::size_t k = 1; k < fit.size(); ++k)
  {
    const double order = std::log(fit[k - 1] / fit[k]) / std::log(std::sqrt(double(sizes[k]) / sizes[k - 1]));
    std::printf("[refinement] observed order of the fit error: %.2f\n", order);
    EXPECT_GT(order, 1.5);
    EXPECT_LT(mean[k], mean[k - 1]);
  }
}

TEST(Parameterization, InvariantUnderRigidMotionScalingAndReindexing)
{
  const Reference_mesh& ref = reference("torus-polygon", 1500);
  auto base = lay_out(ref);
  const Eigen::Matrix3d rotation =
    Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const double scale = 37.5;
  auto moved = prepare(ref, scale, rotation, Vec3(-4, 11, 2.5));
  parameterize(*moved, {});
  double worst_uv = 0, worst_u = 0, extent = 0;
  for(auto h : base->mesh.halfedges())
  {
    if(base->mesh.is_border(h)) continue;
    worst_uv = std::max(worst_uv, std::sqrt(CGAL::squared_distance(base->uv[h], moved->uv[h])));
    extent = std::max(extent, std::abs(base->uv[h].x()) + std::abs(base->uv[h].y()));
  }
  for(auto v : base->mesh.vertices())
    worst_u = std::max(worst_u, std::abs(base->log_scale[v] - std::log(scale) - moved->log_scale[v]));
  EXPECT_LT(worst_uv, 1e-9 * extent);
  EXPECT_LT(worst_u, 1e-9);
  EXPECT_NEAR(base->modulus.mean, moved->modulus.mean, 1e-12);

  // Vertex and face re-indexing: the same layout up to a similarity (the first face differs).
  Reference_mesh shuffled = ref;
  std::vector<int> order(ref.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  std::vector<int> new_index(order.size());
  for(std::size_t k = 0; k < order.size(); ++k)
  {
    shuffled.points[k] = ref.points[order[k]];
    shuffled.parameters[k] = ref.parameters[order[k]];
    shuffled.frames[k] = ref.frames[order[k]];
    new_index[order[k]] = int(k);
  }
  for(auto& t : shuffled.triangles)
    for(int& i : t) i = new_index[i];
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), std::mt19937(6));
  auto re = lay_out(shuffled);
  std::vector<std::complex<double>> z, w;
  for(auto v : base->mesh.vertices())
  {
    const auto p = vertex_uv(*base, v);
    const auto q = vertex_uv(*re, vertex_descriptor(Mesh::size_type(new_index[v])));
    z.emplace_back(p.x(), p.y());
    w.emplace_back(q.x(), q.y());
  }
  EXPECT_LT(similarity_fit_error(z, w), 1e-9);
  EXPECT_NEAR(base->modulus.mean, re->modulus.mean, 1e-10);
}

// ---------------------------------------------------------------------------------------
// Cones: the quadrics need two +pi cones, at their umbilics.

TEST(Parameterization, ConesMakeUpTheBoundaryCurvature)
{
  for(const std::string name : {"paraboloid", "ellipsoid"})
  {
    const Reference_mesh& ref = reference(name, 3000);
    auto r = prepare(ref);
    const std::vector<Cone> cones = cones_at_umbilics(ref, r->mesh);
    ASSERT_EQ(cones.size(), 2u);
    EXPECT_EQ(cones[0].curvature_over_pi + cones[1].curvature_over_pi, 2);
    EXPECT_THROW(parameterize(*r, {}), QL::Gauss_bonnet_error);
    parameterize(*r, cones);
    std::printf("[%s] two +pi cones: modulus mean %.3g max %.3g; Newton %zu, angle error %.2g; %zu seam edges; "
                "flipped %zu\n",
                name.c_str(), r->modulus.mean, r->modulus.max, r->report.conformal.iterations,
                r->report.conformal.max_angle_error, r->report.seam_edges, r->report.flipped_triangles);
    EXPECT_NEAR(r->report.gauss_bonnet.residual, 0, 1e-10);
    EXPECT_EQ(r->report.flipped_triangles, 0u);
    EXPECT_LE(r->report.conformal.max_angle_error, 1e-10);
    EXPECT_LE(r->report.max_boundary_alignment_error, 1e-9);
    EXPECT_LE(r->modulus.mean, 0.02);
    EXPECT_GT(r->report.seam_edges, 0u);

    // The cut graph: a forest whose every component reaches the boundary and holds a cone.
    std::map<vertex_descriptor, vertex_descriptor> parent;
    std::function<vertex_descriptor(vertex_descriptor)> find = [&](vertex_descriptor v) {
      if(!parent.count(v)) parent[v] = v;
      return parent[v] == v ? v : parent[v] = find(parent[v]);
    };
    std::size_t seam_edges = 0;
    for(auto e : r->mesh.edges())
    {
      if(!r->seam[e]) continue;
      ++seam_edges;
      const auto a = find(r->mesh.vertex(e, 0)), b = find(r->mesh.vertex(e, 1));
      EXPECT_NE(a, b) << "the cut graph has a cycle";
      parent[a] = b;
      EXPECT_FALSE(r->mesh.is_border(e)) << "a cut runs along the boundary";
    }
    EXPECT_EQ(seam_edges, r->report.seam_edges);
    std::set<vertex_descriptor> roots_on_boundary, roots_with_cone;
    for(auto& [v, p] : parent)
      if(r->mesh.is_border(v)) roots_on_boundary.insert(find(v));
    for(const Cone& c : cones) roots_with_cone.insert(find(c.vertex));
    for(auto root : roots_with_cone) EXPECT_TRUE(roots_on_boundary.count(root)) << "a cut does not reach the boundary";

    // Across a cut from a +pi cone the two sides differ by a rotation by pi: the halfedge
    // vectors on both sides coincide (they would be opposite without the rotation).
    double worst = 0;
    for(auto e : r->mesh.edges())
    {
      if(!r->seam[e]) continue;
      const auto h = r->mesh.halfedge(e), o = r->mesh.opposite(h);
      const auto vh = r->uv[h] - r->uv[r->mesh.prev(h)], vo = r->uv[o] - r->uv[r->mesh.prev(o)];
      worst = std::max(worst, std::sqrt((vh - vo).squared_length() / vh.squared_length()));
    }
    EXPECT_LT(worst, 1e-8);
  }
}

TEST(Parameterization, RejectsInvalidConesAndSurfacesOfHigherGenus)
{
  const Reference_mesh& ref = reference("enneper", 400);
  auto r = prepare(ref);
  vertex_descriptor border, inner;
  for(auto v : r->mesh.vertices()) (r->mesh.is_border(v) ? border : inner) = v;
  auto message = [&](const std::vector<Cone>& cones) -> std::string {
    try
    {
      parameterize(*r, cones);
    }
    catch(const std::invalid_argument& e)
    {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message({{border, 1}, {inner, -1}}).find("on the boundary"), std::string::npos);
  EXPECT_NE(message({{inner, 1}, {inner, -1}}).find("given twice"), std::string::npos);
  EXPECT_NE(message({{inner, 0}}).find("curvature 0"), std::string::npos);
  EXPECT_NE(message({{inner, 2}}).find("at most pi"), std::string::npos);

  auto topology_message = [](Mesh& m) -> std::string {
    auto alpha = m.add_property_map<Mesh::Edge_index, double>("e:alpha", 0.0).first;
    auto uv = m.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
    auto u = m.add_property_map<vertex_descriptor, double>("v:log_scale").first;
    auto seam = m.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
    try
    {
      QL::Quasiisothermic_parameterization<Mesh>().parameterize(m, alpha, {}, uv, u, seam);
    }
    catch(const std::invalid_argument& e)
    {
      return e.what();
    }
    return "no error";
  };
  Mesh closed;
  CGAL::make_icosahedron(closed, Kernel::Point_3(0, 0, 0), 1.0);
  // A closed surface is taken, but not without cones: Gauss-Bonnet asks for 4 pi of them.
  EXPECT_NE(topology_message(closed).find("closed surface of Euler characteristic 2"), std::string::npos)
    << topology_message(closed);
  EXPECT_NE(topology_message(closed).find("4 pi"), std::string::npos) << topology_message(closed);

  Mesh annulus;
  Reference_surfaces::copy_to_polygon_mesh(ref, annulus);
  for(auto f : annulus.faces())
  {
    bool interior = true;
    for(auto v : CGAL::vertices_around_face(annulus.halfedge(f), annulus)) interior = interior && !annulus.is_border(v);
    if(interior)
    {
      CGAL::Euler::remove_face(annulus.halfedge(f), annulus);
      break;
    }
  }
  annulus.collect_garbage();
  // An annulus is taken: whatever the outcome with alpha = 0, it is not about its topology.
  EXPECT_EQ(topology_message(annulus).find("genus"), std::string::npos) << topology_message(annulus);

  // A torus with one face removed: one boundary loop, genus 1.
  Mesh handle;
  const int N = 8;
  std::vector<vertex_descriptor> vs;
  for(int i = 0; i < N; ++i)
    for(int j = 0; j < N; ++j)
    {
      const double a = 2 * pi * i / N, b = 2 * pi * j / N;
      vs.push_back(handle.add_vertex(Kernel::Point_3((2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b))));
    }
  auto at = [&](int i, int j) { return vs[((i + N) % N) * N + (j + N) % N]; };
  bool skipped = false;
  for(int i = 0; i < N; ++i)
    for(int j = 0; j < N; ++j)
    {
      handle.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      if(!skipped) skipped = true;
      else handle.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  // Taken too (whatever the outcome with alpha = 0, not refused for its topology).
  EXPECT_EQ(topology_message(handle).find("genus"), std::string::npos) << topology_message(handle);
}

TEST(Parameterization, ProjectiveWeightsPreserveCircumcircles)
{
  const Reference_mesh& ref = reference("paraboloid", 1500);
  auto r = prepare(ref);
  parameterize(*r, cones_at_umbilics(ref, r->mesh));
  double worst_projective = 0, worst_affine = 0, worst_length = 0;
  for(auto f : r->mesh.faces())
  {
    std::array<Vec3, 3> p;
    std::array<Vec2, 3> q;
    std::array<double, 3> w;
    int k = 0;
    for(auto h : CGAL::halfedges_around_face(r->mesh.halfedge(f), r->mesh))
    {
      const auto& x = r->mesh.point(r->mesh.target(h));
      p[k] = Vec3(x.x(), x.y(), x.z());
      q[k] = Vec2(r->uv[h].x(), r->uv[h].y());
      w[k] = QL::projective_weight(r->log_scale[r->mesh.target(h)]);
      ++k;
    }
    // |uv_i - uv_j| = exp((u_i + u_j)/2) l_ij.
    for(int i = 0; i < 3; ++i)
    {
      const int j = (i + 1) % 3;
      const double predicted = std::exp(-0.5 * (std::log(w[i]) + std::log(w[j]))) * (p[i] - p[j]).norm();
      worst_length = std::max(worst_length, std::abs((q[i] - q[j]).norm() / predicted - 1));
    }
    // The circumcircle of the surface triangle, mapped projectively, must be the
    // circumcircle of the layout triangle.
    const Vec3 a = p[1] - p[0], b = p[2] - p[0], n = a.cross(b);
    const Vec3 centre = p[0] + (b.squaredNorm() * n.cross(a) + a.squaredNorm() * b.cross(n)) / (2 * n.squaredNorm());
    const double radius = (p[0] - centre).norm();
    const Vec2 a2 = q[1] - q[0], b2 = q[2] - q[0];
    const double d = 2 * (a2.x() * b2.y() - a2.y() * b2.x());
    const Vec2 c2 = q[0] + Vec2(b2.y() * a2.squaredNorm() - a2.y() * b2.squaredNorm(),
                                a2.x() * b2.squaredNorm() - b2.x() * a2.squaredNorm()) / d;
    const double radius2 = (q[0] - c2).norm();
    const Vec3 e1 = a.normalized(), e2 = n.normalized().cross(e1);
    Eigen::Matrix2d M;
    M << a.dot(e1), b.dot(e1), a.dot(e2), b.dot(e2);
    for(int s = 0; s < 8; ++s)
    {
      const double t = 2 * pi * (s + 0.3) / 8;
      const Vec3 x = centre + radius * (std::cos(t) * e1 + std::sin(t) * e2);
      const Eigen::Vector2d coeff = M.fullPivLu().solve(Eigen::Vector2d((x - p[0]).dot(e1), (x - p[0]).dot(e2)));
      const std::array<double, 3> bary{1 - coeff[0] - coeff[1], coeff[0], coeff[1]};
      Vec2 proj = Vec2::Zero(), affine = Vec2::Zero();
      double weight = 0;
      for(int i = 0; i < 3; ++i)
      {
        proj += bary[i] * w[i] * q[i];
        weight += bary[i] * w[i];
        affine += bary[i] * q[i];
      }
      proj /= weight;
      worst_projective = std::max(worst_projective, std::abs((proj - c2).norm() / radius2 - 1));
      worst_affine = std::max(worst_affine, std::abs((affine - c2).norm() / radius2 - 1));
    }
  }
  EXPECT_LT(worst_length, 1e-8);
  EXPECT_LT(worst_projective, 1e-7);
  EXPECT_GT(worst_affine, 1e-3) << "the affine map must not preserve circles here, or the test proves nothing";
  std::printf("[projective] circumcircle error %.2g (affine interpolation: %.2g)\n", worst_projective, worst_affine);
}

TEST(Parameterization, GridSpacingRule)
{
  const Reference_mesh& ref = reference("enneper", 3000);
  auto r = prepare(ref);
  QL::Parameterization_options cells;
  cells.cells = 250;
  parameterize(*r, {}, cells);
  EXPECT_NEAR(r->report.parameter_area, 250, 1e-6);
  EXPECT_NEAR(r->report.grid_spacing, std::sqrt(r->report.surface_area / 250), 1e-12);
  QL::Parameterization_options spacing;
  spacing.spacing_in_mean_edge_lengths = 4;
  parameterize(*r, {}, spacing);
  EXPECT_NEAR(r->report.grid_spacing, 4 * r->report.mean_edge_length, 1e-12);
  EXPECT_NEAR(r->report.parameter_area, r->report.surface_area / std::pow(r->report.grid_spacing, 2), 1e-6);
  parameterize(*r, {});
  EXPECT_NEAR(r->report.grid_spacing,
              std::max(r->report.mean_edge_length, std::sqrt(r->report.surface_area / 1000)), 1e-12);
  // On a coarse mesh the floor decides: no cell narrower than a mean input edge.
  auto coarse = prepare(reference("enneper", 500));
  parameterize(*coarse, {});
  EXPECT_GT(coarse->report.mean_edge_length, std::sqrt(coarse->report.surface_area / 1000));
  EXPECT_NEAR(coarse->report.grid_spacing, coarse->report.mean_edge_length, 1e-12);
}

// ---------------------------------------------------------------------------------------
// The layout stage of the pipeline (Quasiisothermic_mesh_layout), and qiso's files of it.

namespace {

using Layout = QL::Quasiisothermic_mesh_layout<Mesh>;

// The reference mesh with its exact principal directions given to the pipeline.
struct Exact_layout
{
  Mesh mesh;
  std::unique_ptr<Layout> layout;

  explicit Exact_layout(const Reference_mesh& ref)
  {
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:exact_dmax").first;
    auto dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:exact_dmin").first;
    auto kmax = mesh.add_property_map<vertex_descriptor, double>("v:exact_kmax").first;
    auto kmin = mesh.add_property_map<vertex_descriptor, double>("v:exact_kmin").first;
    for(auto v : mesh.vertices())
    {
      const Vec3 d = ref.frames[v].dmax, e = ref.frames[v].dmin;
      dmax[v] = Kernel::Vector_3(d.x(), d.y(), d.z());
      dmin[v] = Kernel::Vector_3(e.x(), e.y(), e.z());
      kmax[v] = ref.frames[v].kmax;
      kmin[v] = ref.frames[v].kmin;
    }
    layout = std::make_unique<Layout>(mesh);
    layout->set_principal_curvatures(kmax, kmin, dmax, dmin);
  }
};

std::string write_text(const fs::path& path, const std::string& text)
{
  std::ofstream(path) << text;
  return path.string();
}

std::string slurp_file(const fs::path& path)
{
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

} // namespace

TEST(LayoutStage, QisoWritesTheLibraryLayoutWithItsOptions)
{
  // qiso with a cone file, a quad count and --stage layout writes the layout that the
  // pipeline computes with the same options: layout.obj (v in vertex order, one vt per
  // corner, f v/vt) holds its corners, cones.txt its cones, report.json its sections.
  const fs::path dir = fresh_directory("stage");
  const Reference_mesh& ref = reference("paraboloid", 3000);
  const fs::path off = dir / "paraboloid.off";
  Reference_surfaces::write_off(ref, off.string());
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
  const std::vector<Cone> cones = cones_at_umbilics(ref, mesh);
  std::ostringstream cone_text;
  cone_text << "# two lemons\n";
  for(const Cone& c : cones) cone_text << std::size_t(c.vertex) << ' ' << c.curvature_over_pi << '\n';
  const std::string cone_file = write_text(dir / "cones.txt", cone_text.str());
  const fs::path out = dir / "out";
  const std::string command = std::string(QISO_EXECUTABLE) + " '" + off.string() + "' --stage layout --quads 400 --cones '" +
                              cone_file + "' --quiet -o '" + out.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  Layout layout(mesh);
  layout.set_cones(cones);
  QL::Quasiisothermic_layout_options options;
  options.last_stage = QL::Pipeline_stage::layout;
  options.cones = QL::Cone_choice::given;
  options.grid.cells = 400;
  const auto& report = layout.compute(options);
  EXPECT_EQ(report.cones.size(), 2u);
  EXPECT_FALSE(report.cone_detection);
  EXPECT_EQ(report.stages_run.back(), QL::Pipeline_stage::layout);
  EXPECT_NEAR(report.parameterization.parameter_area, 400, 40);

  std::ifstream in(out / "layout.obj");
  ASSERT_TRUE(in);
  std::vector<Kernel::Point_3> v;
  std::vector<Kernel::Point_2> vt;
  std::vector<std::array<std::pair<std::size_t, std::size_t>, 3>> f;
  for(std::string line; std::getline(in, line);)
  {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if(key == "v")
    {
      double x, y, z;
      ASSERT_TRUE(bool(ss >> x >> y >> z)) << line;
      v.emplace_back(x, y, z);
    }
    else if(key == "vt")
    {
      double x, y;
      ASSERT_TRUE(bool(ss >> x >> y)) << line;
      vt.emplace_back(x, y);
    }
    else if(key == "f")
    {
      std::array<std::pair<std::size_t, std::size_t>, 3> face;
      for(auto& c : face)
      {
        std::string token;
        ASSERT_TRUE(bool(ss >> token)) << line;
        const auto slash = token.find('/');
        ASSERT_NE(slash, std::string::npos) << line;
        c = {std::stoul(token.substr(0, slash)), std::stoul(token.substr(slash + 1))};
      }
      std::string extra;
      EXPECT_FALSE(bool(ss >> extra)) << "not a triangle: " << line;
      f.push_back(face);
    }
    else
      EXPECT_TRUE(key.empty() || key[0] == '#') << line;
  }
  ASSERT_EQ(v.size(), mesh.number_of_vertices());
  ASSERT_EQ(vt.size(), 3 * mesh.number_of_faces());
  ASSERT_EQ(f.size(), mesh.number_of_faces());
  for(auto x : mesh.vertices()) EXPECT_EQ(v[x], mesh.point(x));
  std::size_t k = 0;
  double worst = 0;
  for(auto face : mesh.faces())
  {
    int c = 0;
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(face), mesh))
    {
      EXPECT_EQ(f[k][c].first, std::size_t(mesh.target(h)) + 1);
      worst = std::max(worst, std::sqrt(CGAL::squared_distance(vt.at(f[k][c].second - 1), get(layout.uv(), h))));
      ++c;
    }
    ++k;
  }
  EXPECT_LT(worst, 1e-12);

  // cones.txt lists the cones in the file's order; the report has the layout's sections.
  std::ifstream cones_file(out / "cones.txt");
  for(const Cone& c : report.cones)
  {
    std::size_t vertex;
    int curvature;
    ASSERT_TRUE(bool(cones_file >> vertex >> curvature));
    EXPECT_EQ(vertex, std::size_t(c.vertex));
    EXPECT_EQ(curvature, c.curvature_over_pi);
  }
  const std::string json = slurp_file(out / "report.json");
  for(const std::string& key : std::vector<std::string>{"\"boundary\"", "\"cones\"", "\"conformal\"", "\"layout\"",
                                                       "\"modulus\"", "\"seamless\"", "\"required_cone_curvature_over_pi\": 2",
                                                       "\"source\": \"" + cone_file + "\"", "\"theta_min\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_EQ(json.find("\"remesh\""), std::string::npos) << "the remesh stage did not run";
}

TEST(LayoutStage, AutoConesFindTheUmbilicsAndMakeTheLayoutSeamless)
{
  // The paraboloid z = 2x^2 + y^2 has two umbilics, lemons of index +1/2: two +pi cones.
  const Reference_mesh& ref = reference("paraboloid", 3000);
  Exact_layout run(ref);
  QL::Quasiisothermic_layout_options options;
  options.last_stage = QL::Pipeline_stage::layout;
  const auto& report = run.layout->compute(options);
  EXPECT_TRUE(report.given_curvatures);
  ASSERT_EQ(report.cones.size(), 2u);
  ASSERT_TRUE(report.cone_detection);
  double mean_edge = 0;
  const Mesh& m = run.mesh;
  for(auto e : m.edges()) mean_edge += std::sqrt(CGAL::squared_distance(m.point(m.source(m.halfedge(e))),
                                                                         m.point(m.target(m.halfedge(e)))));
  mean_edge /= double(m.number_of_edges());
  for(const auto& c : report.cones)
  {
    EXPECT_EQ(c.curvature_over_pi, 1);
    double nearest = std::numeric_limits<double>::infinity();
    // The cone's vertex may be one inserted at the umbilic, after the input's vertices.
    const auto& q = m.point(c.vertex);
    for(const auto& u : ref.umbilics)
      nearest = std::min(nearest, (Eigen::Vector3d(q.x(), q.y(), q.z()) - u.position).norm());
    EXPECT_LT(nearest, 3 * mean_edge);
  }
  ASSERT_TRUE(report.seamless);
  EXPECT_LT(report.seamless->max_seam_defect, 1e-9);
  EXPECT_LT(report.modulus.mean, 0.05);
}

TEST(LayoutStage, BadConeFilesAreRefusedAndWriteNothing)
{
  const fs::path dir = fresh_directory("bad_cones");
  const Reference_mesh& ref = reference("paraboloid", 3000);
  Mesh tmp;
  Reference_surfaces::copy_to_polygon_mesh(ref, tmp);
  const auto good = cones_at_umbilics(ref, tmp);
  std::size_t border = 0;
  for(auto v : tmp.vertices())
    if(tmp.is_border(v)) border = v;
  const std::string g0 = std::to_string(std::size_t(good[0].vertex)), g1 = std::to_string(std::size_t(good[1].vertex));
  const std::vector<std::pair<std::string, std::string>> cases = {
    {g0 + " 0.5\n" + g1 + " 1\n", "integer multiple of pi"},
    {g0 + " 1\n" + std::to_string(tmp.number_of_vertices() + 5) + " 1\n", "out of range"},
    {g0 + " 1\n" + std::to_string(border) + " 1\n", "on the boundary"},
    {g0 + " 1\n" + g0 + " 1\n", "already a cone"},
    {g0 + " 1 7\n", "expected 'vertex_index curvature_over_pi'"},
    {"-3 1\n", "non-negative integer"},
    {g0 + " 1\n", "Gauss-Bonnet fails"},
    {g0 + " -1\n" + g1 + " -1\n", "Gauss-Bonnet fails"},
  };
  const fs::path off = dir / "paraboloid.off";
  Reference_surfaces::write_off(ref, off.string());
  const qiso::Input_mesh input = qiso::read_input_mesh(off.string());
  int index = 0;
  for(const auto& [text, expected] : cases)
  {
    const std::string file = write_text(dir / ("cones" + std::to_string(index++) + ".txt"), text);
    // In process: qiso's reader refuses the malformed files; the pipeline refuses cones that
    // contradict Gauss-Bonnet, before any layout.
    try
    {
      const std::vector<Cone> cones = qiso::read_cone_file(file, input);
      Exact_layout run(ref);
      run.layout->set_cones(cones);
      QL::Quasiisothermic_layout_options options;
      options.last_stage = QL::Pipeline_stage::layout;
      options.cones = QL::Cone_choice::given;
      run.layout->compute(options);
      ADD_FAILURE() << "no error for " << text;
    }
    catch(const std::exception& e)
    {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }

    // Through the qiso executable: exit 1, one error line, no output directory.
    const fs::path outdir = dir / ("cli" + std::to_string(index));
    const std::string command = std::string(QISO_EXECUTABLE) + " '" + off.string() + "' --stage layout --quiet --cones '" +
                                file + "' -o '" + outdir.string() + "' 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[512];
    while(std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = ::pclose(pipe);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << output;
    EXPECT_EQ(output.rfind("qiso: error: ", 0), 0u) << output;
    EXPECT_NE(output.find(expected), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(outdir)) << output;
  }
}

// ---------------------------------------------------------------------------------------
// The intrinsic Delaunay fallback (Ptolemy flips) for angles that have no flat metric on
// the input connectivity.

namespace {

// A perturbed flat grid of (cells + 1)^2 vertices on [0, 1]^2 with one extra vertex at the
// centroid of a triangle near (0.3, 0.3): that vertex has valence 3.
Mesh flat_grid_with_a_valence_3_vertex(int cells, vertex_descriptor& valence_3)
{
  Mesh mesh;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  std::vector<vertex_descriptor> grid;
  const double h = 1.0 / cells;
  for(int j = 0; j <= cells; ++j)
    for(int i = 0; i <= cells; ++i)
    {
      const bool interior = i > 0 && j > 0 && i < cells && j < cells;
      const double dx = interior ? jitter(rng) * h : 0, dy = interior ? jitter(rng) * h : 0;
      grid.push_back(mesh.add_vertex(Kernel::Point_3(i * h + dx, j * h + dy, 0)));
    }
  auto at = [&](int i, int j) { return grid[std::size_t(j * (cells + 1) + i)]; };
  Mesh::Face_index target_face;
  const int ti = int(0.3 * cells), tj = int(0.3 * cells);
  for(int j = 0; j < cells; ++j)
    for(int i = 0; i < cells; ++i)
    {
      const auto f = mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      if(i == ti && j == tj) target_face = f;
    }
  Kernel::Vector_3 centroid(0, 0, 0);
  for(auto v : CGAL::vertices_around_face(mesh.halfedge(target_face), mesh))
    centroid = centroid + (mesh.point(v) - CGAL::ORIGIN) / 3.0;
  const auto h0 = CGAL::Euler::add_center_vertex(mesh.halfedge(target_face), mesh);
  valence_3 = mesh.target(h0);
  mesh.point(valence_3) = CGAL::ORIGIN + centroid;
  return mesh;
}

// The signed angle at corner h (target) in the layout.
double layout_angle(const Mesh& mesh, const Mesh::Property_map<Mesh::Halfedge_index, Kernel::Point_2>& uv,
                    Mesh::Halfedge_index h)
{
  const auto p = uv[h], q = uv[mesh.next(h)], r = uv[mesh.prev(h)];
  const auto a = q - p, b = r - p;
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
}

} // namespace

TEST(IntrinsicDelaunay, PtolemyFlipOfACocircularQuadKeepsLengthsAndEnergy)
{
  // Four points on a circle: the Ptolemy length of the other diagonal is its Euclidean
  // length, and the energy (with its -pi x terms) is the same on both triangulations.
  Mesh quad;
  std::vector<vertex_descriptor> v;
  for(double t : {0.3, 1.9, 3.0, 4.4})
    v.push_back(quad.add_vertex(Kernel::Point_3(1.7 * std::cos(t), 1.7 * std::sin(t), 0)));
  quad.add_face(v[0], v[1], v[2]);
  quad.add_face(v[0], v[2], v[3]);
  const QL::internal::Indexed_triangle_mesh table = QL::internal::make_indexed_triangle_mesh(quad);
  std::vector<double> log_length(table.number_of_edges());
  int diagonal = -1;
  for(std::size_t e = 0; e < log_length.size(); ++e)
  {
    const auto a = table.edge_vertices[e][0], b = table.edge_vertices[e][1];
    log_length[e] = std::log(std::sqrt(CGAL::squared_distance(quad.point(v[a]), quad.point(v[b]))));
    if(std::abs(a - b) == 2) diagonal = int(e);
  }
  ASSERT_GE(diagonal, 0);
  const QL::internal::Intrinsic_triangulation before(table, log_length, {});
  QL::internal::Intrinsic_triangulation after = before;
  after.flip(diagonal);
  const auto ends = after.edge_vertices[diagonal];
  EXPECT_EQ(std::min(ends[0], ends[1]), 1);
  EXPECT_EQ(std::max(ends[0], ends[1]), 3);
  EXPECT_NEAR(std::exp(after.log_length[diagonal]), std::sqrt(CGAL::squared_distance(quad.point(v[1]), quad.point(v[3]))),
              1e-13);
  const std::vector<double> target{0.5 * pi, pi, 0.5 * pi, pi}; // any: they enter linearly
  const std::vector<double> u(4, 0.0);                           // the cocircular metric itself
  QL::internal::Conformal_evaluation e1, e2;
  QL::internal::evaluate_intrinsic_energy(before, target, u, e1);
  QL::internal::evaluate_intrinsic_energy(after, target, u, e2);
  EXPECT_NEAR(e1.energy, e2.energy, 1e-12);
  for(int i = 0; i < 4; ++i) EXPECT_NEAR(e1.gradient[i], e2.gradient[i], 1e-12);
  // The energy's gradient is target minus angle sums, also on a flipped triangulation.
  const std::vector<double> w = random_vector(4, 0.3, 2);
  QL::internal::Conformal_evaluation at_w, plus, minus;
  QL::internal::evaluate_intrinsic_energy(after, target, w, at_w);
  for(int i = 0; i < 4; ++i)
  {
    std::vector<double> wp = w, wm = w;
    wp[i] += 1e-6;
    wm[i] -= 1e-6;
    QL::internal::evaluate_intrinsic_energy(after, target, wp, plus);
    QL::internal::evaluate_intrinsic_energy(after, target, wm, minus);
    EXPECT_NEAR((plus.energy - minus.energy) / 2e-6, at_w.gradient[i], 1e-7);
  }
}

namespace {

// A cone of angle 3 pi at a vertex of valence 3 needs three angles of pi there: on the
// input connectivity the conformal metric degenerates, and a layout of its lengths does
// not close up around the neighbouring vertices (the "texture coordinates differ between
// faces that no cut edge separates" of the seamless correction). A +pi cone balances it.
struct Valence_3_cone
{
  vertex_descriptor star, lemon;
  Mesh mesh = flat_grid_with_a_valence_3_vertex(16, star);
  std::vector<Cone> cones;
  Mesh::Property_map<Mesh::Edge_index, double> alpha;

  Valence_3_cone()
  {
    double best = std::numeric_limits<double>::infinity();
    for(auto v : mesh.vertices())
    {
      const double d = CGAL::squared_distance(mesh.point(v), Kernel::Point_3(0.7, 0.65, 0));
      if(d < best && mesh.degree(v) == 6)
      {
        best = d;
        lemon = v;
      }
    }
    cones = {{star, -1}, {lemon, 1}};
    // Plane, max-curvature direction y: alpha is the angle of the edge from the y axis.
    alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
    for(auto e : mesh.edges())
    {
      const auto d = mesh.point(mesh.vertex(e, 1)) - mesh.point(mesh.vertex(e, 0));
      alpha[e] = QL::internal::line_angle(d.x(), d.y());
    }
  }

  // The conformal solve on the input connectivity with the parameterization's targets and
  // lengths; false when it throws.
  template <class Solver>
  bool solve_without_flips(Solver& solver, QL::Conformal_solve_report& report) const
  {
    std::vector<double> target(mesh.number_of_vertices(), 2 * pi), length(mesh.number_of_edges()), u(target.size(), 0);
    std::vector<double> theta(target.size());
    QL::compute_boundary_angles(mesh, alpha, CGAL::make_property_map(theta));
    for(auto v : mesh.vertices())
      if(mesh.is_border(v)) target[v] = theta[v];
    target[star] = 3 * pi;
    target[lemon] = pi;
    for(auto e : mesh.edges())
      length[e] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
    try
    {
      report = solver.solve(mesh, CGAL::make_property_map(length), CGAL::make_property_map(target),
                            CGAL::make_property_map(u));
      return true;
    }
    catch(const QL::Conformal_map_error&)
    {
      return false;
    }
  }
};

} // namespace

TEST(Parameterization, FallsBackToIntrinsicDelaunayFlipsWhenTheFixedMeshHasNoFlatMetric)
{
  Valence_3_cone c;
  Mesh& mesh = c.mesh;
  const vertex_descriptor star = c.star, lemon = c.lemon;
  const std::vector<Cone>& cones = c.cones;
  ASSERT_EQ(mesh.degree(star), 3u);
  auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto log_scale = mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;

  // The fixed-connectivity solve alone cannot give a flat metric here.
  {
    QL::Discrete_conformal_map_solver<Mesh> solver;
    QL::Conformal_solve_report alone;
    EXPECT_TRUE(!c.solve_without_flips(solver, alone) || alone.degenerate_triangles > 0);
  }

  QL::Quasiisothermic_parameterization<Mesh> parameterization;
  const QL::Parameterization_report r = parameterization.parameterize(mesh, c.alpha, cones, uv, log_scale, seam);
  std::printf("valence-3 cone of angle 3 pi: %zu degenerate triangles without flips, %zu Ptolemy flips, %zu Newton steps, "
              "angle error %.2g, closure %.2g, %zu flipped input triangles\n",
              r.conformal.degenerate_triangles_without_flips, r.conformal.intrinsic_flips, r.conformal.iterations,
              r.conformal.max_angle_error, r.max_layout_closure_error, r.flipped_triangles);
  EXPECT_GT(r.conformal.intrinsic_flips, 0u);
  EXPECT_EQ(r.conformal.degenerate_triangles, 0u);
  EXPECT_LE(r.conformal.max_angle_error, 1e-10);
  EXPECT_LE(r.max_layout_closure_error, 1e-8);
  EXPECT_LE(r.max_boundary_alignment_error, 1e-9);

  // The layout itself, independently of the solver's report: around every interior vertex
  // the angles of the input triangles add up to its prescribed angle sum. At the star, three
  // straight input triangles cannot span 3 pi without one of them folding: there the sum
  // holds modulo 2 pi.
  double worst = 0;
  for(auto v : mesh.vertices())
  {
    if(mesh.is_border(v)) continue;
    double sum = 0;
    for(auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) sum += layout_angle(mesh, uv, h);
    const double expected = v == star ? 3 * pi : v == lemon ? pi : 2 * pi;
    worst = std::max(worst, v == star ? std::abs(std::remainder(sum - expected, 2 * pi)) : std::abs(sum - expected));
  }
  EXPECT_LT(worst, 1e-8);

  // The seamless correction accepts it: the corners of every wedge agree.
  const QL::Seamless_layout_report s = QL::make_seamless(mesh, uv, seam, cones);
  EXPECT_LT(s.max_seam_defect, 1e-8);
  EXPECT_LT(s.max_cone_offset, 1e-8);
}

namespace {

// Eigen's simplicial LDL^T (the package's traits) with a count of the factorizations it was
// asked for, shared by the copies.
struct Counting_ldlt_traits
{
  using NT = QL::Simplicial_ldlt_solver_traits::NT;
  using Matrix = QL::Simplicial_ldlt_solver_traits::Matrix;
  using Vector = QL::Simplicial_ldlt_solver_traits::Vector;

  QL::Simplicial_ldlt_solver_traits ldlt;
  std::shared_ptr<std::size_t> factorizations = std::make_shared<std::size_t>(0);

  bool factor(const Matrix& A, NT& D)
  {
    ++*factorizations;
    return ldlt.factor(A, D);
  }
  bool linear_solver(const Vector& B, Vector& X) { return ldlt.linear_solver(B, X); }
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) { return factor(A, D) && linear_solver(B, X); }
};

// The same, with one count for all instances.
struct Globally_counting_ldlt_traits : Counting_ldlt_traits
{
  Globally_counting_ldlt_traits() { factorizations = all(); }
  static const std::shared_ptr<std::size_t>& all()
  {
    static const std::shared_ptr<std::size_t> count = std::make_shared<std::size_t>(0);
    return count;
  }
};

// A user's model of ConformalSolver with the optional `Solver_traits` type but without
// access to a traits object (its own solve uses the default linear algebra): the intrinsic
// solve of the parameterization makes one of that type.
struct Solver_with_traits_type
{
  using Solver_traits = Globally_counting_ldlt_traits;
  QL::Discrete_conformal_map_solver<Mesh> solver;

  template <class EdgeLengthMap, class VertexAngleMap, class VertexLogScaleMap>
  QL::Conformal_solve_report solve(const Mesh& tm, EdgeLengthMap lengths, VertexAngleMap targets, VertexLogScaleMap u)
  {
    return solver.solve(tm, lengths, targets, u);
  }
  std::string name() const { return solver.name(); }
};

// The layout of the valence-3 cone by a parameterization with `Solver`, per halfedge.
template <class Solver>
std::vector<Kernel::Point_2> valence_3_layout(Valence_3_cone& c, QL::Quasiisothermic_parameterization<Mesh, Solver>& p,
                                              QL::Parameterization_report& report)
{
  auto uv = c.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto log_scale = c.mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  auto seam = c.mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
  report = p.parameterize(c.mesh, c.alpha, c.cones, uv, log_scale, seam);
  std::vector<Kernel::Point_2> layout;
  for(auto h : c.mesh.halfedges())
    if(!c.mesh.is_border(h)) layout.push_back(uv[h]);
  c.mesh.remove_property_map(uv);
  c.mesh.remove_property_map(log_scale);
  c.mesh.remove_property_map(seam);
  return layout;
}

double largest_distance(const std::vector<Kernel::Point_2>& a, const std::vector<Kernel::Point_2>& b)
{
  double d = 0;
  for(std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::sqrt(CGAL::squared_distance(a[i], b[i])));
  return d;
}

} // namespace

TEST(Parameterization, IntrinsicFlipsFactorizeWithTheLinearAlgebraOfTheConformalSolver)
{
  Valence_3_cone c;
  QL::Parameterization_report reference_report;
  QL::Quasiisothermic_parameterization<Mesh> by_default;
  const std::vector<Kernel::Point_2> reference = valence_3_layout(c, by_default, reference_report);
  ASSERT_GT(reference_report.conformal.intrinsic_flips, 0u);

  // The factorizations beyond those of the solve on the input connectivity (which the
  // parameterization does first, with the same targets) are the intrinsic solve's: they go
  // through the solver's traits, and the report counts them.
  {
    using Solver = QL::Discrete_conformal_map_solver<Mesh, Counting_ldlt_traits>;
    Solver alone;
    QL::Conformal_solve_report alone_report;
    const bool solved = c.solve_without_flips(alone, alone_report);
    const std::size_t without_flips = *alone.solver_traits().factorizations;
    QL::Quasiisothermic_parameterization<Mesh, Solver> counted;
    QL::Parameterization_report r;
    const std::vector<Kernel::Point_2> layout = valence_3_layout(c, counted, r);
    const std::size_t with_flips = *counted.conformal_solver().solver_traits().factorizations;
    std::printf("counting traits: %zu factorizations on the input connectivity, %zu in all\n", without_flips, with_flips);
    EXPECT_GT(without_flips, 0u);
    EXPECT_GT(with_flips, without_flips);
    EXPECT_EQ(r.conformal.factorizations, (solved ? alone_report.factorizations : 0) + (with_flips - without_flips));
    EXPECT_GT(r.conformal.intrinsic_flips, 0u);
    EXPECT_LT(largest_distance(layout, reference), 1e-8);
  }
  {
    using Solver = QL::Discrete_conformal_map_solver<Mesh, QL::Simplicial_ldlt_solver_traits>;
    Solver alone;
    QL::Conformal_solve_report alone_report;
    c.solve_without_flips(alone, alone_report);
    const std::size_t without_flips = alone.solver_traits().numeric_factorizations();
    QL::Quasiisothermic_parameterization<Mesh, Solver> ldlt;
    QL::Parameterization_report r;
    const std::vector<Kernel::Point_2> layout = valence_3_layout(c, ldlt, r);
    EXPECT_GT(ldlt.conformal_solver().solver_traits().numeric_factorizations(), without_flips);
    // The flips change the sparsity pattern: the traits analyse it again.
    EXPECT_GT(ldlt.conformal_solver().solver_traits().symbolic_analyses(), alone.solver_traits().symbolic_analyses());
    EXPECT_LT(largest_distance(layout, reference), 1e-8);
  }
  // A model with only the `Solver_traits` type: the intrinsic solve makes one.
  {
    const std::size_t before = *Globally_counting_ldlt_traits::all();
    QL::Quasiisothermic_parameterization<Mesh, Solver_with_traits_type> own;
    QL::Parameterization_report r;
    const std::vector<Kernel::Point_2> layout = valence_3_layout(c, own, r);
    EXPECT_GT(*Globally_counting_ldlt_traits::all(), before);
    EXPECT_GT(r.conformal.intrinsic_flips, 0u);
    EXPECT_LT(largest_distance(layout, reference), 1e-8);
  }
}

TEST(InputMesh, PolygonFilledAsAHoleLeavesNoGarbage)
{
  // A fuzzer finding: a pentagon with a spike vertex, whose triangulation falls back to
  // filling the polygon as a hole; the mesh was handed on marked as holding garbage. It must
  // leave the reader as a clean triangle mesh whose vertex map still holds (file vertex 6,
  // a duplicate of vertex 3, merged into it).
  const std::string obj = "v 0 0 0\nv 1 4  4 0\nv 0 1 0\nv 1 0 0\nv 4 1 0\nv 0 1 0\nf 1 2  4 5 6\n";
  const qiso::Input_mesh input = qiso::parse_input_mesh(obj, "obj", "pentagon.obj");
  const qiso::Mesh& m = input.mesh;
  EXPECT_FALSE(m.has_garbage());
  EXPECT_TRUE(m.is_valid(false));
  EXPECT_TRUE(CGAL::is_triangle_mesh(m));
  EXPECT_EQ(m.number_of_faces(), 3u);
  EXPECT_EQ(input.repairs.triangulated_polygons, 1u);
  ASSERT_EQ(input.mesh_vertex_of_file_vertex.size(), input.file_vertices);
  for(std::size_t i = 0; i < input.file_vertices; ++i)
    ASSERT_LT(input.mesh_vertex_of_file_vertex[i], m.number_of_vertices());
}

TEST(InputMesh, StlCornersAndVertexMaps)
{
  // Two facets of a square, in ASCII and binary STL: four distinct points, in the order of
  // their first occurrence, the two corners on the diagonal merged.
  const std::string ascii = "solid square\n"
                            "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 0 0\nendloop\nendfacet\n"
                            "FACET NORMAL nan nan nan\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX +1 1 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\n"
                            "endsolid square\n";
  std::string binary(80, '\0');
  auto put = [&binary](auto value) { binary.append(reinterpret_cast<const char*>(&value), sizeof value); };
  put(std::uint32_t(2));
  for(const auto& facet : {std::array<float, 9>{1, 0, 0, 1, 1, 0, 0, 0, 0}, std::array<float, 9>{0, 0, 0, 1, 1, 0, 0, 1, 0}})
  {
    for(int k = 0; k < 3; ++k) put(0.0f);
    for(float c : facet) put(c);
    put(std::uint16_t(0));
  }
  for(const std::string& content : {ascii, binary})
  {
    const qiso::Input_mesh input = qiso::parse_input_mesh(content, "stl", "square.stl");
    EXPECT_EQ(input.file_vertices, 4u);
    EXPECT_EQ(input.file_faces, 2u);
    EXPECT_EQ(input.repairs.merged_stl_corners, 2u);
    EXPECT_EQ(input.repairs.merged_vertices, 0u);
    EXPECT_TRUE(input.has_file_vertex_order());
    ASSERT_EQ(input.mesh.number_of_vertices(), 4u);
    EXPECT_EQ(input.mesh.point(input.vertex_of_file_vertex(0)), qiso::Point_3(1, 0, 0));
    EXPECT_EQ(input.mesh.point(input.vertex_of_file_vertex(3)), qiso::Point_3(0, 1, 0));
  }
  EXPECT_THROW(qiso::parse_input_mesh(ascii.substr(0, ascii.size() - 20), "stl", "cut.stl"), qiso::Input_error);
  EXPECT_THROW(qiso::parse_input_mesh(binary.substr(0, binary.size() - 1), "stl", "cut.stl"), qiso::Input_error);

  // Vertex 0 of no face, then a 4 x 4 grid of quads without the quads (1, 1) and (2, 2),
  // whose faces form two fans at the grid vertex (2, 2), file vertex 13.
  std::ostringstream grid;
  grid << "OFF\n26 28 0\n9 9 9\n";
  for(int j = 0; j < 5; ++j)
    for(int i = 0; i < 5; ++i) grid << i << ' ' << j << " 0\n";
  for(int j = 0; j < 4; ++j)
    for(int i = 0; i < 4; ++i)
      if(i != j || (i != 1 && i != 2))
      {
        const int a = 1 + 5 * j + i, b = a + 1, c = a + 6, d = a + 5;
        grid << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
      }
  const std::string off = grid.str();
  const qiso::Input_mesh input = qiso::parse_input_mesh(off, "off", "pinch.off");
  EXPECT_EQ(input.repairs.unreferenced_vertices, 1u);
  EXPECT_EQ(input.repairs.split_non_manifold_vertices, 1u);
  EXPECT_EQ(input.repairs.split_vertex_copies, 1u);
  EXPECT_FALSE(input.has_file_vertex_order());
  EXPECT_FALSE(input.has_mesh_vertex(0));
  EXPECT_EQ(input.vertex_of_file_vertex(0), qiso::Mesh::null_vertex());
  EXPECT_EQ(input.unreferenced_point(0), qiso::Point_3(9, 9, 9));
  EXPECT_EQ(input.mesh_vertex_count(13), 2u);
  EXPECT_EQ(input.mesh_vertex_count(1), 1u);
  ASSERT_EQ(input.mesh.number_of_vertices(), 26u);
  ASSERT_EQ(input.file_vertex_of_mesh_vertex.size(), 26u);
  EXPECT_EQ(input.file_vertex_of_mesh_vertex[25], 13u) << "the copy is appended and stands for file vertex 13";
  for(std::size_t i = 1; i < 26; ++i) EXPECT_EQ(input.file_vertex_of_mesh_vertex[input.mesh_vertex_of_file_vertex[i]], i);
}

TEST(InputMesh, PlainOffReaderAgreesWithCgal)
{
  // The one-pass reader of plain ASCII OFF must give the soup CGAL's reader gives, bit for
  // bit, and must hand every other OFF variant to it (returning false, nothing read).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::ostringstream plain;
  const int n = 400;
  plain << "OFF\n" << n << ' ' << n - 2 << " 0\n";
  for(int i = 0; i < n; ++i)
  {
    // Coordinates as writers print them: shortest round trip, fixed, scientific, integers.
    const double x = uniform(random) * std::pow(10.0, int(i % 13) - 6), y = uniform(random), z = std::round(100 * uniform(random));
    std::ostringstream fixed, scientific;
    fixed << std::fixed << std::setprecision(i % 9) << y;
    scientific << std::scientific << std::setprecision(17) << x;
    plain << (i % 2 ? scientific.str() : std::to_string(x)) << (i % 3 ? " " : " \t ") << fixed.str() << ' ' << z
          << (i % 5 ? "\n" : " \r\n");
  }
  for(int f = 0; f < n - 2; ++f) plain << "3 " << f << ' ' << f + 1 << ' ' << f + 2 << (f % 4 ? "\n" : "  \n");
  plain << "\n \n";
  const std::string content = plain.str();

  std::vector<qiso::Point_3> fast_points, cgal_points;
  std::vector<std::vector<std::size_t>> fast_faces, cgal_faces;
  ASSERT_TRUE(qiso::internal::read_plain_off(content, fast_points, fast_faces));
  std::istringstream in(content);
  ASSERT_TRUE(CGAL::IO::read_OFF(in, cgal_points, cgal_faces));
  ASSERT_EQ(fast_points.size(), cgal_points.size());
  for(std::size_t i = 0; i < fast_points.size(); ++i)
    for(int c = 0; c < 3; ++c) ASSERT_EQ(fast_points[i][c], cgal_points[i][c]) << "vertex " << i;
  EXPECT_EQ(fast_faces, cgal_faces);

  const std::string triangle = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_TRUE(qiso::internal::read_plain_off(triangle, fast_points, fast_faces));
  const std::vector<std::string> others = {
    "# comment\n" + triangle,                        // a comment
    "OFF\n3 1 0\n0 0 0 # origin\n1 0 0\n0 1 0\n3 0 1 2\n",
    "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",     // the counts on the keyword's line
    "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 1 0 0\n0 1 0 1 0 0\n3 0 1 2\n",
    "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n", // a face color
    "OFF\n3 1 0\n+0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",  // a sign CGAL reads, from_chars not
    "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    "OFF\n3 1 0\n1e999 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", // out of range
    "OFF\n3 1 0\n0 0 0 1 0 0\n0 1 0\n3 0 1 2\n",    // two vertices on a line
    "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",   // an index out of range
    "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",     // truncated
    "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\nextra\n",
    "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",   // a face missing
    "OFF\n300000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",     // a face of two vertices
    "OFF\x0e" "BINARY\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"};
  for(const std::string& text : others)
  {
    EXPECT_FALSE(qiso::internal::read_plain_off(text, fast_points, fast_faces)) << text;
    EXPECT_TRUE(fast_points.empty() && fast_faces.empty()) << text;
  }
  // The reader's result is the same mesh either way: with and without a comment line.
  const qiso::Input_mesh a = qiso::parse_input_mesh(content, "off", "plain.off");
  const qiso::Input_mesh b = qiso::parse_input_mesh("# a comment sends it to CGAL's reader\n" + content, "off", "commented.off");
  ASSERT_EQ(a.mesh.number_of_vertices(), b.mesh.number_of_vertices());
  ASSERT_EQ(a.mesh.number_of_faces(), b.mesh.number_of_faces());
  for(auto v : a.mesh.vertices()) ASSERT_EQ(a.mesh.point(v), b.mesh.point(v));
}
