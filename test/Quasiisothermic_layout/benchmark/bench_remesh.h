// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "remesh": the quad extraction on Enneper patches with their exact
// isothermic coordinates as the layout, at about a thousand cells (the default spacing:
// time against input triangles) and at one cell per eight triangles (output growing with
// the input: time against triangles + faces), next to the conformal solve of the same mesh
// (the step before it in the pipeline), the remesh stage of qiso as a whole process, and
// qiso on the roof (estimated curvature, four cones) with its remesh stage against its
// conformal solve.

#ifndef QISO_BENCH_REMESH_H
#define QISO_BENCH_REMESH_H

#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace remesh {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

inline double since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The layout uv = k (s,t) + shift with the exact log scale factors log(k / |X_s|).
inline void set_isothermic_layout(Mesh& mesh, const Reference_surfaces::Reference_mesh& ref,
                                  const Reference_surfaces::Surface& S, double k)
{
  auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto u = mesh.add_property_map<Mesh::Vertex_index, double>("v:log_scale").first;
  for(auto h : mesh.halfedges())
    if(!mesh.is_border(h))
    {
      const Reference_surfaces::Vec2 p = k * ref.parameters[mesh.target(h)] + Reference_surfaces::Vec2(0.31, 0.17);
      uv[h] = Kernel::Point_2(p.x(), p.y());
    }
  for(auto v : mesh.vertices())
  {
    const Reference_surfaces::Vec2 st = ref.parameters[v];
    u[v] = std::log(k / S.evaluate(st.x(), st.y()).Xs.norm());
  }
}

inline double parameter_area(const Reference_surfaces::Reference_mesh& ref)
{
  double a = 0;
  for(const auto& t : ref.triangles)
  {
    const auto p = ref.parameters[std::size_t(t[0])], q = ref.parameters[std::size_t(t[1])],
               r = ref.parameters[std::size_t(t[2])];
    a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

/// The extraction timed inside the child: the first call (as in the pipeline, memory not
/// yet touched) is the measurement; counters: the best of three further calls (warm_ms),
/// faces, quads in percent, and microseconds per (triangle + face) of the first call.
inline Measurement extraction(const Mesh& mesh)
{
  Measurement m = measure_in_child([&](std::map<std::string, double>& counters) {
    const auto uv = mesh.property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
    const auto u = mesh.property_map<Mesh::Vertex_index, double>("v:log_scale").first;
    double first = 0, best = 1e300;
    std::size_t faces = 0;
    double quads_fraction = 0;
    for(int run = 0; run < 4; ++run)
    {
      Mesh quads;
      const auto start = std::chrono::steady_clock::now();
      const auto r = QL::extract_quad_mesh(mesh, uv, u, quads);
      const double seconds = since(start);
      if(run == 0) first = seconds;
      else best = std::min(best, seconds);
      faces = r.faces;
      quads_fraction = r.quad_fraction();
    }
    counters["seconds"] = first;
    counters["warm_ms"] = 1e3 * best;
    counters["faces"] = double(faces);
    counters["quad_pct"] = 100 * quads_fraction;
    counters["us_per_tri+face"] = 1e6 * first / double(mesh.number_of_faces() + faces);
  });
  if(m.counters.count("seconds"))
  {
    m.seconds = m.counters["seconds"];
    m.counters.erase("seconds");
  }
  return m;
}

/// The conformal solve of the parameterization of the same mesh (exact curvature line
/// angles at the boundary), as the yardstick.
inline Measurement conformal_solve(const Mesh& input, const Reference_surfaces::Reference_mesh& ref)
{
  Measurement m = measure_in_child([&](std::map<std::string, double>& counters) {
    Mesh mesh = input;
    auto dmax = mesh.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
    for(auto v : mesh.vertices())
      dmax[v] = Kernel::Vector_3(ref.frames[v].dmax.x(), ref.frames[v].dmax.y(), ref.frames[v].dmax.z());
    auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
    QL::compute_curvature_line_angles(mesh, dmax, alpha);
    auto length = mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
    for(auto e : mesh.edges())
      length[e] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
    auto target = mesh.add_property_map<Mesh::Vertex_index, double>("v:target", 2 * CGAL::Quasiisothermic_layout::internal::pi).first;
    QL::compute_boundary_angles(mesh, alpha, target);
    auto u = mesh.add_property_map<Mesh::Vertex_index, double>("v:u", 0.0).first;
    QL::Discrete_conformal_map_solver<Mesh> solver;
    const auto r = solver.solve(mesh, length, target, u);
    counters["seconds"] = r.seconds;
    counters["iterations"] = double(r.iterations);
  });
  if(m.counters.count("seconds"))
  {
    m.seconds = m.counters["seconds"];
    m.counters.erase("seconds");
  }
  return m;
}

/// The value of `"key": number` in the object `"section": {...}` of a report.json text.
inline double report_number(const std::string& text, const std::string& section, const std::string& key)
{
  const std::size_t at = text.find("\"" + section + "\": {");
  if(at == std::string::npos) return NAN;
  const std::size_t end = text.find('}', at);
  std::smatch m;
  const std::string object = text.substr(at, end - at);
  if(!std::regex_search(object, m, std::regex("\"" + key + "\": ([-0-9.eE+]+)"))) return NAN;
  return std::stod(m[1]);
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "remesh";
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface("enneper");
  for(int triangles : config.triangle_counts)
  {
    std::cerr << "benchmark: remesh: generating an Enneper patch with about " << triangles << " triangles\n";
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, triangles / 2);
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    const int T = int(mesh.number_of_faces());
    const double area = parameter_area(ref);

    set_isothermic_layout(mesh, ref, S, std::sqrt(1000 / area));
    table.add(section, "extract quad mesh, ~1000 cells", T, extraction(mesh));
    set_isothermic_layout(mesh, ref, S, std::sqrt(T / 8.0 / area));
    table.add(section, "extract quad mesh, cells = triangles / 8", T, extraction(mesh));
    table.add(section, "conformal solve (default solver)", T, conformal_solve(mesh, ref));

    if(!config.qiso_executable.empty())
    {
      const std::filesystem::path off = std::filesystem::path(config.work_directory) / ("remesh_enneper_" + std::to_string(T) + ".off");
      const std::filesystem::path out = std::filesystem::path(config.work_directory) / "remesh_out";
      Reference_surfaces::write_off(ref, off.string());
      Measurement m = measure_process({config.qiso_executable, off.string(), "--stage", "remesh", "--quiet", "-o", out.string()});
      std::ifstream in(out / "report.json");
      std::stringstream text;
      text << in.rdbuf();
      const double layout = report_number(text.str(), "seconds", "layout");
      const double remesh = report_number(text.str(), "seconds", "remesh");
      m.counters["layout_ms"] = 1e3 * layout;
      m.counters["remesh_ms"] = 1e3 * remesh;
      table.add(section, "qiso --stage remesh (whole process)", T, m);
      if(layout > 0) table.add_figure(section, "qiso remesh stage / layout stage @" + std::to_string(T), remesh / layout, "well below 1");
    }
    if(!config.qiso_executable.empty())
    {
      // The roof as a user runs it: estimated curvature, four cones, default spacing; the
      // remesh stage against the conformal solve of the same run.
      const Reference_surfaces::Reference_mesh roof =
        Reference_surfaces::make_reference_mesh(Reference_surfaces::make_surface("roof"), triangles / 2);
      const std::filesystem::path off = std::filesystem::path(config.work_directory) / ("remesh_roof_" + std::to_string(T) + ".off");
      const std::filesystem::path out = std::filesystem::path(config.work_directory) / "remesh_roof_out";
      Reference_surfaces::write_off(roof, off.string());
      Measurement m = measure_process({config.qiso_executable, off.string(), "--stage", "remesh", "--quiet", "-o", out.string()});
      std::ifstream in(out / "report.json");
      std::stringstream text;
      text << in.rdbuf();
      const double remesh = report_number(text.str(), "seconds", "remesh");
      const double conformal = report_number(text.str(), "conformal", "seconds");
      m.counters["remesh_ms"] = 1e3 * remesh;
      m.counters["conformal_ms"] = 1e3 * conformal;
      m.counters["faces"] = report_number(text.str(), "remesh", "faces");
      table.add(section, "qiso --stage remesh, roof with cones (whole process)", T, m);
      if(conformal > 0)
        table.add_figure(section, "roof: remesh stage / conformal solve @" + std::to_string(T), remesh / conformal, "well below 1");
    }
    const Measurement* x = table.find(section, "extract quad mesh, ~1000 cells", T);
    const Measurement* y = table.find(section, "conformal solve (default solver)", T);
    if(x && y && x->ok && y->ok && y->seconds > 0)
      table.add_figure(section, "extraction (~1000 cells) / conformal solve @" + std::to_string(T), x->seconds / y->seconds,
                       "well below 1");
  }
  table.add_figure(section, "time exponent vs triangles, ~1000 cells",
                   table.scaling_exponent(section, "extract quad mesh, ~1000 cells"), "1 = linear");
  table.add_figure(section, "time exponent vs triangles + faces (cells = T/8)",
                   table.scaling_exponent(section, "extract quad mesh, cells = triangles / 8"), "1 = linear");
}

inline Register_section register_remesh("remesh", run);

} // namespace remesh
} // namespace qiso_benchmark

#endif // QISO_BENCH_REMESH_H
