// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "s_isothermic": the S-isothermic optimisation of 2.5k and 10k-quad
// meshes (a curvature-line grid of Enneper's surface, and a lattice of the roof height
// field that follows no curvature lines), against the reference triangulation with the
// first --triangles count. It reports the Levenberg–Marquardt iterations to convergence
// and the cost of an iteration in units of one numeric factorization of the same normal
// equations, with the same factorization library, timed in the same process (by wall
// clock and by processor time; the whole optimisation, residual measurements included,
// counts against the iterations).

#ifndef QISO_BENCH_S_ISOTHERMIC_H
#define QISO_BENCH_S_ISOTHERMIC_H

#include "benchmark_support.h"
#include "quad_grids.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace s_isothermic {

namespace QL = CGAL::Quasiisothermic_layout;
using Mesh = Quad_grids::Mesh;

inline double since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Processor time of the whole process (all threads), in seconds: less disturbed than wall
// time by other jobs on a shared machine.
inline double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

struct Factorization_times
{
  double first = 0, numeric = 0, numeric_cpu = 0;
};

// Seconds of one symbolic analysis + numeric factorization and of one numeric
// factorization alone (wall and processor time) of J^T J + mu D for the S-isothermic
// terms of `m` at its positions.
template <class Solver>
Factorization_times factorization_seconds(const Mesh& m, const Mesh& reference)
{
  QL::Energy_sum sum;
  sum.add(QL::Planarity_energy(m));
  sum.add(QL::Incircle_energy(m));
  sum.add(QL::Touching_incircles_energy(m));
  sum.add(QL::Closeness_energy<Quad_grids::Kernel>(m, reference, 0.05));
  sum.add(QL::Displacement_energy(m));
  Eigen::VectorXd x(3 * Eigen::Index(m.number_of_vertices()));
  for(auto v : m.vertices()) x.segment<3>(3 * Eigen::Index(v.idx())) << m.point(v).x(), m.point(v).y(), m.point(v).z();
  Eigen::VectorXd r;
  std::vector<double> terms;
  std::vector<QL::Jacobian_triplets::Triplet> triplets;
  sum.evaluate(x, r, terms, &triplets, nullptr);
  Eigen::SparseMatrix<double> J(r.size(), x.size());
  J.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> Jt = J.transpose();
  Eigen::SparseMatrix<double> A = Jt * J;
  Eigen::SparseMatrix<double> D(x.size(), x.size());
  D.setIdentity();
  D.diagonal() = 1e-4 * A.diagonal();
  const typename Solver::Matrix M(Eigen::SparseMatrix<double>(A + D));
  Solver solver;
  double scale;
  Factorization_times times;
  auto start = std::chrono::steady_clock::now();
  solver.factor(M, scale);
  times.first = since(start);
  start = std::chrono::steady_clock::now();
  const double cpu = cpu_seconds();
  solver.factor(M, scale);
  times.numeric_cpu = cpu_seconds() - cpu;
  times.numeric = since(start);
  return times;
}

template <class Solver>
void run_with(const Config& config, Table& table)
{
  const int triangles = config.triangle_counts.empty() ? 25000 : config.triangle_counts.front();
  struct Case
  {
    std::string surface, grid;
    int quads;
  };
  const std::vector<Case> cases = {{"enneper", "curvature-line grid", 2500},
                                   {"enneper", "curvature-line grid", 10000},
                                   {"roof", "lattice", 10000}};
  for(const Case& c : cases)
  {
    Measurement m = measure_in_child([&](std::map<std::string, double>& counters) {
      Mesh reference;
      Reference_surfaces::copy_to_polygon_mesh(Reference_surfaces::make_reference_mesh(c.surface, triangles / 2),
                                               reference);
      counters["reference_triangles"] = double(reference.number_of_faces());
      Mesh quads = c.grid == "lattice" ? Quad_grids::graph_lattice(c.surface, c.quads, 0.0)
                                       : Quad_grids::isothermic_chart_grid(c.surface, c.quads);
      counters["quads"] = double(quads.number_of_faces());
      const double cpu = cpu_seconds();
      const QL::S_isothermic_report report = QL::optimize_s_isothermic(quads, reference, QL::S_isothermic_options(),
                                                                           CGAL::parameters::sparse_linear_solver(Solver()));
      const double cpu_per_iteration = (cpu_seconds() - cpu) / std::max(1, report.optimization.iterations);
      const Factorization_times f = factorization_seconds<Solver>(quads, reference);
      const double per_iteration = report.optimization.seconds / std::max(1, report.optimization.iterations);
      counters["iterations"] = report.optimization.iterations;
      counters["factorizations"] = report.optimization.factorizations;
      counters["converged"] = report.optimization.converged;
      counters["optimizer_ms"] = 1e3 * report.optimization.seconds;
      counters["ms_per_iteration"] = 1e3 * per_iteration;
      counters["factorization_ms"] = 1e3 * f.numeric;
      counters["analysis_and_factorization_ms"] = 1e3 * f.first;
      counters["iteration_in_factorizations"] = per_iteration / f.numeric;
      counters["cpu_iteration_in_factorizations"] = cpu_per_iteration / f.numeric_cpu;
      counters["max_residual_after"] =
        std::max({report.after.planarity.max, report.after.incircle.max, report.after.touch.max});
      counters["max_distance_after"] = report.max_distance_after;
    });
    // Figures the table would round away go into the note.
    auto take = [&](const std::string& key) {
      const double v = m.counters.count(key) ? m.counters[key] : 0;
      m.counters.erase(key);
      return v;
    };
    const double reference_triangles = take("reference_triangles");
    char note[256];
    std::snprintf(note, sizeof note, "largest residual after %.1e, distance to the input %.1e of the diagonal",
                  take("max_residual_after"), take("max_distance_after"));
    table.add("s_isothermic", std::to_string(c.quads) + " quads, " + c.surface + " " + c.grid + ", " + Solver::name(),
              int(reference_triangles), m, note);
  }
}

// The default factorization and, where it is CHOLMOD's supernodal one, Eigen's simplicial
// LDL^T next to it: on these small systems the supernodal code can lose, with a reference
// BLAS, to its dense kernels' overhead.
inline void run(const Config& config, Table& table)
{
  run_with<QL::Default_sparse_cholesky_solver_traits>(config, table);
#ifdef CGAL_QISO_USE_CHOLMOD
  run_with<QL::Simplicial_ldlt_solver_traits>(config, table);
#endif
}

inline Register_section section("s_isothermic", run);

} // namespace s_isothermic
} // namespace qiso_benchmark

#endif // QISO_BENCH_S_ISOTHERMIC_H
