// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "cones": the automatic cone detection (smoothing of the curvature line
// field, indices, clusters, localisation) and the seamless integer-grid correction, next to
// the parameterization they sit between, on the roof surface (two lemons, two stars) with
// its exact principal directions.

#ifndef QISO_BENCH_CONES_H
#define QISO_BENCH_CONES_H

#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace cones {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace QL = CGAL::Quasiisothermic_layout;

struct Case
{
  Mesh mesh;
  Mesh::Property_map<vertex_descriptor, double> kmax, kmin;
  Mesh::Property_map<vertex_descriptor, Kernel::Vector_3> dmax;
  Mesh::Property_map<Mesh::Edge_index, double> alpha;
  int required = 0;
};

inline void prepare(Case& c, const Reference_surfaces::Reference_mesh& ref)
{
  Reference_surfaces::copy_to_polygon_mesh(ref, c.mesh);
  c.kmax = c.mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
  c.kmin = c.mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
  c.dmax = c.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  for(auto v : c.mesh.vertices())
  {
    const auto& f = ref.frames[v.idx()];
    c.kmax[v] = f.kmax;
    c.kmin[v] = f.kmin;
    c.dmax[v] = Kernel::Vector_3(f.dmax.x(), f.dmax.y(), f.dmax.z());
  }
  c.alpha = c.mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(c.mesh, c.dmax, c.alpha);
  std::vector<double> theta(c.mesh.number_of_vertices());
  c.required = QL::compute_boundary_angles(c.mesh, c.alpha, CGAL::make_property_map(theta)).required_cone_curvature_over_pi;
}

inline double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

inline void run(const Config& config, Table& table)
{
  const std::string section = "cones";
  for(int triangles : config.triangle_counts)
  {
    std::cerr << "benchmark: cones: generating a roof with about " << triangles << " triangles\n";
    Case c;
    prepare(c, Reference_surfaces::make_reference_mesh("roof", triangles / 2));
    const int T = int(c.mesh.number_of_faces());
    table.add(section, "cone detection", T, timed([&](std::map<std::string, double>& k) {
                const auto start = std::chrono::steady_clock::now();
                const auto r = QL::detect_curvature_line_cones(c.mesh, c.kmax, c.kmin, c.dmax, c.alpha, c.required);
                const double seconds = seconds_since(start);
                k["cones"] = double(r.cones.size());
                k["cg_iterations"] = double(r.field.smoothing_iterations);
                return seconds;
              }));
    // The parameterization with the detected cones, then the seamless correction.
    const auto detected = QL::detect_curvature_line_cones(c.mesh, c.kmax, c.kmin, c.dmax, c.alpha, c.required).cones;
    table.add(section, "parameterization with the cones", T, timed([&](std::map<std::string, double>&) {
                auto uv = c.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
                auto u = c.mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
                auto seam = c.mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
                const auto start = std::chrono::steady_clock::now();
                QL::Quasiisothermic_parameterization<Mesh>().parameterize(c.mesh, c.alpha, detected, uv, u, seam);
                return seconds_since(start);
              }));
    table.add(section, "seamless correction", T, timed([&](std::map<std::string, double>& k) {
                auto uv = c.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
                auto u = c.mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
                auto seam = c.mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
                QL::Quasiisothermic_parameterization<Mesh>().parameterize(c.mesh, c.alpha, detected, uv, u, seam);
                const auto start = std::chrono::steady_clock::now();
                const auto s = QL::make_seamless(c.mesh, uv, seam, detected);
                const double seconds = seconds_since(start);
                k["seam_defect"] = s.max_seam_defect;
                k["flipped"] = double(s.flipped_triangles);
                k["Q_mean"] = QL::compute_modulus(c.mesh, c.alpha, uv).mean;
                return seconds;
              }));
    const Measurement* a = table.find(section, "seamless correction", T);
    const Measurement* b = table.find(section, "parameterization with the cones", T);
    if(a && b && a->ok && b->ok && b->seconds > 0)
      table.add_figure(section, "seamless / parameterization @" + std::to_string(T), a->seconds / b->seconds);
  }
}

inline Register_section register_cones("cones", run);

} // namespace cones
} // namespace qiso_benchmark

#endif // QISO_BENCH_CONES_H
