// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "handles": the holonomy-constrained solve of a surface with handles
// against the unconstrained conformal solve it starts from, on the same mesh in the same
// run (target: at most 2 times). The surface is the closed torus of revolution with radii
// 3 and 1 and a +pi cone on its outer equator and a -pi cone on its inner one, whose
// conformal metric turns along the handle loops otherwise than its curvature lines do.
// Both times are the parameterization's own (`Conformal_solve_report::seconds`,
// `Handle_holonomy_report::seconds`), with the exact curvature line angles.

#ifndef QISO_BENCH_HANDLES_H
#define QISO_BENCH_HANDLES_H

#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace handles {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

// The vertex of `mesh` nearest to p.
inline Mesh::Vertex_index nearest(const Mesh& mesh, const Kernel::Point_3& p)
{
  Mesh::Vertex_index best = *mesh.vertices().begin();
  for(auto v : mesh.vertices())
    if(CGAL::squared_distance(mesh.point(v), p) < CGAL::squared_distance(mesh.point(best), p)) best = v;
  return best;
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "handles";
  for(int triangles : config.triangle_counts)
  {
    std::cerr << "benchmark: handles: generating a closed torus with about " << triangles << " triangles\n";
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_closed_torus_mesh(3, 1, triangles / 2);
    const Measurement m = measure_in_child([&](std::map<std::string, double>& counters) {
      Mesh mesh;
      Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
      auto dmax = mesh.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
      for(auto v : mesh.vertices())
        dmax[v] = Kernel::Vector_3(ref.frames[v].dmax.x(), ref.frames[v].dmax.y(), ref.frames[v].dmax.z());
      auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
      QL::compute_curvature_line_angles(mesh, dmax, alpha);
      const std::vector<QL::Cone<Mesh::Vertex_index>> cones{{nearest(mesh, Kernel::Point_3(4, 0, 0)), 1},
                                                            {nearest(mesh, Kernel::Point_3(-2, 0, 0)), -1}};
      auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
      auto u = mesh.add_property_map<Mesh::Vertex_index, double>("v:u").first;
      auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
      QL::Quasiisothermic_parameterization<Mesh> parameterization;
      const QL::Parameterization_report r = parameterization.parameterize(mesh, alpha, cones, uv, u, seam);
      double worst_before = 0, worst_after = 0;
      for(double x : r.handles.residual_before) worst_before = std::max(worst_before, std::abs(x));
      for(double x : r.handles.residual_after) worst_after = std::max(worst_after, std::abs(x));
      counters["conformal_seconds"] = r.conformal.seconds;
      counters["conformal_iterations"] = double(r.conformal.iterations);
      counters["constrained_seconds"] = r.handles.seconds;
      counters["constrained_iterations"] = double(r.handles.iterations);
      counters["residual_before"] = worst_before;
      counters["residual_after"] = worst_after;
    });
    if(!m.ok)
    {
      table.add(section, "holonomy-constrained solve, closed torus with 2 cones", triangles, m);
      continue;
    }
    auto counter = [&](const char* key) { return m.counters.count(key) ? m.counters.at(key) : NAN; };
    Measurement unconstrained, constrained;
    unconstrained.seconds = counter("conformal_seconds");
    unconstrained.counters["iterations"] = counter("conformal_iterations");
    constrained.seconds = counter("constrained_seconds");
    constrained.counters["iterations"] = counter("constrained_iterations");
    constrained.counters["residual_before"] = counter("residual_before");
    constrained.counters["residual_after"] = counter("residual_after");
    table.add(section, "conformal solve (unconstrained), closed torus with 2 cones", triangles, unconstrained);
    table.add(section, "holonomy-constrained solve from it", triangles, constrained);
    table.add_figure(section, "constrained / unconstrained at " + std::to_string(triangles) + " triangles",
                     constrained.seconds / unconstrained.seconds, "target <= 2");
  }
}

inline Register_section register_handles("handles", run);

} // namespace handles
} // namespace qiso_benchmark

#endif // QISO_BENCH_HANDLES_H
