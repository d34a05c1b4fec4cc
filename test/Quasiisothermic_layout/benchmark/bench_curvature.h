// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "curvature": every principal curvature estimator of the package on
// the roof reference surface (clean, and with 1% normal noise for the adaptive default),
// next to the yardstick a user would otherwise write: CGAL's Monge_via_jet_fitting of
// degree 3 over 3-rings gathered through the graph interface, one thread. Each row also
// gives seconds per 100k vertices and the mean line error against the exact directions,
// and the qiso curvature stage runs as a whole process.

#ifndef QISO_BENCH_CURVATURE_H
#define QISO_BENCH_CURVATURE_H

#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <sys/resource.h>
#include <filesystem>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace curvature {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

inline double since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline double cpu_seconds()
{
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage); // all threads of the process
  return double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec) + double(usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_stime.tv_usec);
}

// Measures `work` in a child; the time is the one `work` reports. Counters give it per
// 100k vertices, and the processor time (all threads) per 100k vertices, which other
// processes on the machine do not inflate.
inline Measurement timed(std::size_t vertices, const std::function<double(std::map<std::string, double>&)>& work)
{
  Measurement m = measure_in_child([&](std::map<std::string, double>& counters) {
    const double cpu = cpu_seconds();
    counters["seconds"] = work(counters);
    counters["cpu_s_per_100k_vertices"] = (cpu_seconds() - cpu) / double(vertices) * 1e5;
  });
  if(m.counters.count("seconds"))
  {
    m.seconds = m.counters["seconds"];
    m.counters.erase("seconds");
    m.counters["s_per_100k_vertices"] = m.seconds / double(vertices) * 1e5;
  }
  return m;
}

// The table prints counters to one decimal: the accuracy goes into figures.
inline void add_accuracy_figures(Table& table, const std::string& section, const std::string& what, int triangles,
                                 Measurement m)
{
  const std::pair<const char*, const char*> figures[] = {{"mean_error_deg", "mean line error (deg), "},
                                                         {"noise_estimate", "noise estimate (edge lengths), "}};
  for(const auto& f : figures)
    if(m.counters.count(f.first))
    {
      table.add_figure(section, f.second + what + " @" + std::to_string(triangles), m.counters[f.first]);
      m.counters.erase(f.first);
    }
  table.add(section, what, triangles, m);
}

// Mean angle between estimated and exact maximal curvature lines, at the vertices where
// the exact |kmax - kmin| exceeds a tenth of its median (the tests' measure).
inline double mean_line_error_degrees(const Reference_surfaces::Reference_mesh& ref, const Mesh& m,
                                      const Mesh::Property_map<Mesh::Vertex_index, Kernel::Vector_3>& dmax)
{
  std::vector<double> gap;
  for(const auto& f : ref.frames) gap.push_back(f.kmax - f.kmin);
  std::vector<double> sorted = gap;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  double sum = 0;
  std::size_t count = 0;
  for(auto v : m.vertices())
  {
    if(!(gap[v] > 0.1 * sorted[sorted.size() / 2])) continue;
    const auto& f = ref.frames[v];
    Eigen::Vector3d d(dmax[v].x(), dmax[v].y(), dmax[v].z());
    d -= d.dot(f.normal) * f.normal;
    sum += std::atan2(d.cross(f.dmax).norm(), std::abs(d.dot(f.dmax)));
    ++count;
  }
  return count ? sum / double(count) * 180 / Reference_surfaces::pi : 0;
}

template <class ConcurrencyTag>
double run_estimator(Mesh& m, const Reference_surfaces::Reference_mesh& ref,
                     const QL::Principal_curvature_options& options, std::map<std::string, double>& counters)
{
  auto kmax = m.add_property_map<Mesh::Vertex_index, double>("v:kmax").first;
  auto kmin = m.add_property_map<Mesh::Vertex_index, double>("v:kmin").first;
  auto dmax = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
  auto dmin = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmin").first;
  const auto start = std::chrono::steady_clock::now();
  const QL::Principal_curvature_report r =
    QL::estimate_principal_curvatures<ConcurrencyTag>(m, kmax, kmin, dmax, dmin, options);
  const double seconds = since(start);
  counters["mean_error_deg"] = mean_line_error_degrees(ref, m, dmax);
  if(options.method == QL::Principal_curvature_method::adaptive_jet_fitting)
  {
    counters["mean_radius"] = r.radius;
    counters["noise_estimate"] = r.noise_estimate;
  }
  return seconds;
}

// The yardstick: what a user writes with CGAL alone, one thread.
inline double plain_cgal_jet_fitting(Mesh& m, const Reference_surfaces::Reference_mesh& ref,
                                     std::map<std::string, double>& counters)
{
  using Monge_fitting = CGAL::Monge_via_jet_fitting<Kernel>;
  auto dmax = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax").first;
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> mark(m.number_of_vertices(), -1);
  std::vector<Mesh::Vertex_index> ring;
  std::vector<Kernel::Point_3> points;
  for(Mesh::Vertex_index v : m.vertices())
  {
    ring.assign(1, v);
    mark[v] = int(v);
    for(std::size_t begin = 0, r = 0; r < 3; ++r)
    {
      const std::size_t end = ring.size();
      for(std::size_t i = begin; i < end; ++i)
        for(Mesh::Vertex_index w : CGAL::vertices_around_target(m.halfedge(ring[i]), m))
          if(mark[w] != int(v))
          {
            mark[w] = int(v);
            ring.push_back(w);
          }
      begin = end;
    }
    points.clear();
    for(Mesh::Vertex_index w : ring) points.push_back(m.point(w));
    if(points.size() < 10) continue;
    Monge_fitting fitting;
    Monge_fitting::Monge_form form = fitting(points.begin(), points.end(), 3, 2);
    form.comply_wrt_given_normal(CGAL::Polygon_mesh_processing::compute_vertex_normal(v, m));
    dmax[v] = form.maximal_principal_direction();
  }
  const double seconds = since(start);
  counters["mean_error_deg"] = mean_line_error_degrees(ref, m, dmax);
  return seconds;
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "curvature";
  using Method = QL::Principal_curvature_method;
  for(int triangles : config.triangle_counts)
  {
    std::cerr << "benchmark: curvature: generating a roof patch with about " << triangles << " triangles\n";
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh("roof", triangles / 2);
    Reference_surfaces::Reference_mesh noisy = ref;
    Reference_surfaces::add_normal_noise(noisy, 0.01);
    Mesh clean_mesh, noisy_mesh;
    Reference_surfaces::copy_to_polygon_mesh(ref, clean_mesh);
    Reference_surfaces::copy_to_polygon_mesh(noisy, noisy_mesh);
    const int T = int(clean_mesh.number_of_faces());
    const std::size_t V = clean_mesh.number_of_vertices();
    auto options = [](Method method) {
      QL::Principal_curvature_options o;
      o.method = method;
      return o;
    };

    add_accuracy_figures(table, section, "adaptive jet (default), TBB", T, timed(V, [&](std::map<std::string, double>& k) {
                return run_estimator<CGAL::Parallel_if_available_tag>(clean_mesh, ref, options(Method::adaptive_jet_fitting), k);
              }));
    add_accuracy_figures(table, section, "adaptive jet (default), 1 thread", T, timed(V, [&](std::map<std::string, double>& k) {
                return run_estimator<CGAL::Sequential_tag>(clean_mesh, ref, options(Method::adaptive_jet_fitting), k);
              }));
    add_accuracy_figures(table, section, "adaptive jet (default), 1% noise, TBB", T, timed(V, [&](std::map<std::string, double>& k) {
                return run_estimator<CGAL::Parallel_if_available_tag>(noisy_mesh, ref, options(Method::adaptive_jet_fitting), k);
              }));
    add_accuracy_figures(table, section, "CGAL Monge jet, degree 4, 3-rings, TBB", T, timed(V, [&](std::map<std::string, double>& k) {
                return run_estimator<CGAL::Parallel_if_available_tag>(clean_mesh, ref, options(Method::jet_fitting), k);
              }));
    add_accuracy_figures(table, section, "normal cycle, radius 4, TBB", T, timed(V, [&](std::map<std::string, double>& k) {
                return run_estimator<CGAL::Parallel_if_available_tag>(clean_mesh, ref, options(Method::normal_cycle), k);
              }));
    add_accuracy_figures(table, section, "yardstick: plain CGAL Monge jet, deg 3, 3-rings", T,
                         timed(V, [&](std::map<std::string, double>& k) { return plain_cgal_jet_fitting(clean_mesh, ref, k); }));
    if(!config.qiso_executable.empty())
    {
      const std::string off =
        (std::filesystem::path(config.work_directory) / ("roof_" + std::to_string(T) + ".off")).string();
      Reference_surfaces::write_off(ref, off);
      table.add(section, "qiso --stage curvature (whole process)", T,
                measure_process({config.qiso_executable, off, "--stage", "curvature", "--quiet", "-o",
                                 (std::filesystem::path(config.work_directory) / "curvature_out").string()}));
    }
    const Measurement* fast = table.find(section, "adaptive jet (default), TBB", T);
    const Measurement* plain = table.find(section, "yardstick: plain CGAL Monge jet, deg 3, 3-rings", T);
    if(fast && plain && fast->ok && plain->ok && fast->seconds > 0)
      table.add_figure(section, "plain CGAL jet / adaptive default @" + std::to_string(T), plain->seconds / fast->seconds,
                       "> 1: the default is faster");
  }
}

inline Register_section register_curvature("curvature", run);

} // namespace curvature
} // namespace qiso_benchmark

#endif // QISO_BENCH_CURVATURE_H
