// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "conformal": the discrete conformal solve against one sparse Cholesky
// factorization of the same mesh's cotangent Laplacian (same factorization library), the
// whole parameterization against CGAL's Discrete_conformal_map_parameterizer_3 (as in its
// simple_parameterization example: circular border, SparseLU) and LSCM_parameterizer_3 (two
// fixed vertices) on the same meshes, and the qiso layout stage as a whole process against
// CGAL's DCM example program (read, map, write) on the same file. The surface is Enneper's
// with its exact curvature line angles.

#ifndef QISO_BENCH_CONFORMAL_H
#define QISO_BENCH_CONFORMAL_H

#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/conformal_energy.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace conformal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

struct Case
{
  Mesh mesh;
  Mesh::Property_map<Mesh::Edge_index, double> alpha, length;
  Mesh::Property_map<Mesh::Vertex_index, double> target;
  std::string off;
};

inline void prepare(Case& c, const Reference_surfaces::Reference_mesh& ref)
{
  Reference_surfaces::copy_to_polygon_mesh(ref, c.mesh);
  auto dmax = c.mesh.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
  for(auto v : c.mesh.vertices())
    dmax[v] = Kernel::Vector_3(ref.frames[v].dmax.x(), ref.frames[v].dmax.y(), ref.frames[v].dmax.z());
  c.alpha = c.mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(c.mesh, dmax, c.alpha);
  c.length = c.mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
  for(auto e : c.mesh.edges())
    c.length[e] = std::sqrt(CGAL::squared_distance(c.mesh.point(c.mesh.vertex(e, 0)), c.mesh.point(c.mesh.vertex(e, 1))));
  // The targets the parameterization prescribes: 2 pi inside, theta_j on the boundary.
  c.target = c.mesh.add_property_map<Mesh::Vertex_index, double>("v:target", 2 * QL::internal::pi).first;
  QL::compute_boundary_angles(c.mesh, c.alpha, c.target);
}

// Measures `work` in a child; the time is the one `work` reports in counters["seconds"].
inline Measurement timed(const std::function<double(std::map<std::string, double>&)>& work)
{
  Measurement m = measure_in_child([&](std::map<std::string, double>& counters) { counters["seconds"] = work(counters); });
  if(m.counters.count("seconds"))
  {
    m.seconds = m.counters["seconds"];
    m.counters.erase("seconds");
  }
  return m;
}

inline double since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One factorization (ordering included) of the cotangent Laplacian of the input metric,
// with one vertex removed as in the solver.
template <class EigenCholesky>
double one_factorization(const Case& c)
{
  const QL::internal::Indexed_triangle_mesh table = QL::internal::make_indexed_triangle_mesh(c.mesh);
  const QL::internal::Indexed_triangle_mesh_descriptors<Mesh> handles(c.mesh, table);
  const std::size_t n = table.number_of_vertices();
  std::vector<double> log_length(table.number_of_edges()), target(n, 0.0), u(n, 0.0);
  for(std::size_t e = 0; e < log_length.size(); ++e) log_length[e] = std::log(c.length[handles.edge_handles[e]]);
  QL::internal::Conformal_energy energy(table.corner_vertex, table.side_edge, log_length, target);
  QL::internal::Conformal_evaluation at;
  energy.evaluate(u, at, true);
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> diagonal(n, 0.0);
  const int gauge = int(n) - 1;
  for(std::size_t e = 0; e < log_length.size(); ++e)
  {
    const int a = table.edge_vertices[e][0], b = table.edge_vertices[e][1];
    diagonal[a] += at.edge_weight[e];
    diagonal[b] += at.edge_weight[e];
    if(a == gauge || b == gauge) continue;
    triplets.emplace_back(a, b, -at.edge_weight[e]);
    triplets.emplace_back(b, a, -at.edge_weight[e]);
  }
  for(int i = 0; i < gauge; ++i) triplets.emplace_back(i, i, diagonal[i]);
  Eigen::SparseMatrix<double> L(gauge, gauge);
  L.setFromTriplets(triplets.begin(), triplets.end());
  EigenCholesky cholesky;
  const auto start = std::chrono::steady_clock::now();
  cholesky.compute(L);
  const double seconds = since(start);
  if(cholesky.info() != Eigen::Success) throw std::runtime_error("the Laplacian factorization failed");
  return seconds;
}

template <class SolverTraits>
double conformal_solve(Case& c, std::map<std::string, double>& counters)
{
  auto u = c.mesh.add_property_map<Mesh::Vertex_index, double>("v:u", 0.0).first;
  QL::Discrete_conformal_map_solver<Mesh, SolverTraits> solver;
  const QL::Conformal_solve_report r = solver.solve(c.mesh, c.length, c.target, u);
  counters["iterations"] = double(r.iterations);
  counters["factorizations"] = double(r.factorizations);
  counters["analyses"] = double(r.symbolic_analyses);
  counters["angle_error"] = r.max_angle_error;
  return r.seconds;
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "conformal";
  for(int triangles : config.triangle_counts)
  {
    std::cerr << "benchmark: conformal: generating an Enneper patch with about " << triangles << " triangles\n";
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh("enneper", triangles / 2);
    Case c;
    prepare(c, ref);
    const int T = int(c.mesh.number_of_faces());
    c.off = (std::filesystem::path(config.work_directory) / ("enneper_" + std::to_string(T) + ".off")).string();
    Reference_surfaces::write_off(ref, c.off);

    using Simplicial = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
    table.add(section, "Laplacian: one Cholesky (Eigen SimplicialLDLT)", T,
              timed([&](std::map<std::string, double>&) { return one_factorization<Simplicial>(c); }));
    table.add(section, "conformal solve (Eigen SimplicialLDLT)", T, timed([&](std::map<std::string, double>& k) {
                return conformal_solve<QL::Simplicial_ldlt_solver_traits>(c, k);
              }));
#ifdef CGAL_QISO_USE_CHOLMOD
    using Supernodal = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>;
    table.add(section, "Laplacian: one Cholesky (CHOLMOD supernodal)", T,
              timed([&](std::map<std::string, double>&) { return one_factorization<Supernodal>(c); }));
    table.add(section, "conformal solve (CHOLMOD supernodal)", T, timed([&](std::map<std::string, double>& k) {
                return conformal_solve<QL::Cholmod_supernodal_solver_traits>(c, k);
              }));
#endif
    table.add(section, "parameterization (boundary, solve, cut, layout, Q)", T,
              timed([&](std::map<std::string, double>& k) {
                auto uv = c.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
                auto u = c.mesh.add_property_map<Mesh::Vertex_index, double>("v:log_scale").first;
                auto seam = c.mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
                const auto start = std::chrono::steady_clock::now();
                QL::Quasiisothermic_parameterization<Mesh> p;
                const auto r = p.parameterize(c.mesh, c.alpha, {}, uv, u, seam);
                const auto q = QL::compute_modulus(c.mesh, c.alpha, uv);
                const double seconds = since(start);
                k["Q_mean"] = q.mean;
                k["flipped"] = double(r.flipped_triangles);
                return seconds;
              }));
    table.add(section, "CGAL Discrete_conformal_map_parameterizer_3", T, timed([&](std::map<std::string, double>&) {
                auto uv = c.mesh.add_property_map<Mesh::Vertex_index, Kernel::Point_2>("v:cgal_uv").first;
                const auto start = std::chrono::steady_clock::now();
                const auto border = CGAL::Polygon_mesh_processing::longest_border(c.mesh).first;
                const auto status = CGAL::Surface_mesh_parameterization::parameterize(c.mesh, border, uv);
                const double seconds = since(start);
                if(status != CGAL::Surface_mesh_parameterization::OK) throw std::runtime_error("DCM failed");
                return seconds;
              }));
    table.add(section, "CGAL LSCM_parameterizer_3 (two fixed vertices)", T, timed([&](std::map<std::string, double>&) {
                namespace SMP = CGAL::Surface_mesh_parameterization;
                auto uv = c.mesh.add_property_map<Mesh::Vertex_index, Kernel::Point_2>("v:cgal_uv").first;
                const auto start = std::chrono::steady_clock::now();
                const auto border = CGAL::Polygon_mesh_processing::longest_border(c.mesh).first;
                SMP::LSCM_parameterizer_3<Mesh, SMP::Two_vertices_parameterizer_3<Mesh>> lscm;
                const auto status = SMP::parameterize(c.mesh, lscm, border, uv);
                const double seconds = since(start);
                if(status != SMP::OK) throw std::runtime_error("LSCM failed");
                return seconds;
              }));
    if(!config.qiso_executable.empty())
      table.add(section, "qiso --stage layout (whole process)", T,
                measure_process({config.qiso_executable, c.off, "--stage", "layout", "--quiet", "-o",
                                 (std::filesystem::path(config.work_directory) / "conformal_out").string()}));
#ifdef QISO_CGAL_PARAMETERIZATION
    table.add(section, "CGAL DCM example: read, DCM, write (whole process)", T,
              measure_process({QISO_CGAL_PARAMETERIZATION, c.off,
                               (std::filesystem::path(config.work_directory) / "conformal_dcm.off").string()}));
#endif

    auto ratio = [&](const std::string& a, const std::string& b, const std::string& what, const std::string& note) {
      const Measurement* x = table.find(section, a, T);
      const Measurement* y = table.find(section, b, T);
      if(x && y && x->ok && y->ok && y->seconds > 0)
        table.add_figure(section, what + " @" + std::to_string(T), x->seconds / y->seconds, note);
    };
    ratio("conformal solve (Eigen SimplicialLDLT)", "Laplacian: one Cholesky (Eigen SimplicialLDLT)",
          "solve / one factorization, Eigen", "target <= 6");
    ratio("conformal solve (CHOLMOD supernodal)", "Laplacian: one Cholesky (CHOLMOD supernodal)",
          "solve / one factorization, CHOLMOD", "target <= 6");
    ratio("parameterization (boundary, solve, cut, layout, Q)", "CGAL Discrete_conformal_map_parameterizer_3",
          "parameterization / CGAL DCM", "< 1: faster");
    ratio("parameterization (boundary, solve, cut, layout, Q)", "CGAL LSCM_parameterizer_3 (two fixed vertices)",
          "parameterization / CGAL LSCM", "< 1: faster");
    ratio("qiso --stage layout (whole process)", "CGAL Discrete_conformal_map_parameterizer_3",
          "qiso layout process / CGAL DCM (in process)", "< 1: faster; DCM without its file I/O");
    // Enneper's surface has no umbilic: the layout stage finds no cone, so it is the
    // parameterization alone (boundary angles, conformal map, layout), without a seamless
    // correction; the scale section measures the stage with cones on the roof.
    ratio("qiso --stage layout (whole process)", "CGAL DCM example: read, DCM, write (whole process)",
          "qiso layout process / CGAL DCM example process", "target <= 1.0 at 400k (no cones)");
  }
}

inline Register_section register_conformal("conformal", run);

} // namespace conformal
} // namespace qiso_benchmark

#endif // QISO_BENCH_CONFORMAL_H
