// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "scale": whole processes on the same OFF file of the roof reference
// surface at every --triangles size, as a user runs them, reading the mesh included:
// - the yardsticks: CGAL's Discrete_conformal_map_parameterizer_3 as its examples use it
//   (default circular border, SparseLU) and LSCM_parameterizer_3, each read-map-write
//   (the program qiso_cgal_parameterization), and one sparse Cholesky factorization of the
//   mesh's cotangent Laplacian with the library the conformal solver uses;
// - `qiso --stage layout` and the whole `qiso` pipeline at the default spacing, with each
//   stage's seconds, the process's peak memory at the end of the stage and the stage's
//   numeric factorizations taken from report.json.
// It prints the issue's ratios at every size and the time exponent of every series (the
// least-squares slope of log seconds against log triangles).
//
// The meshes are written by the qiso_reference_mesh program; a size above 400k whose
// quarter size exists is that mesh refined 1-to-4 on the exact roof instead (the generator
// costs more than linear time). The files stay in --work and are reused.
//
// Peak memory: the launcher keeps no mesh in memory; every peak still includes the
// launcher's resident memory at the fork (the row note gives it), because Linux carries a
// peak across exec.

#ifndef QISO_BENCH_SCALE_H
#define QISO_BENCH_SCALE_H

#include "bench_conformal.h"
#include "benchmark_support.h"
#include "reference_surfaces.h"

#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

namespace qiso_benchmark {
namespace scale {

namespace fs = std::filesystem;
using Solver_traits = CGAL::Quasiisothermic_layout::Default_sparse_cholesky_solver_traits;

inline std::string launcher_note()
{
  char note[96];
  std::snprintf(note, sizeof note, "(launcher %.0f MiB)", resident_mib());
  return note;
}

// The triangle count in the header of an OFF file of triangles.
inline int off_triangles(const std::string& path)
{
  std::ifstream in(path);
  std::string magic;
  long vertices = 0, faces = 0;
  in >> magic >> vertices >> faces;
  return in ? int(faces) : 0;
}

// Writes the triangle mesh of `in` refined 1-to-4, every edge midpoint moved onto the
// exact surface by `lift`: four times the triangles without the generator's cost, which
// grows faster than linearly. The fine scale is regular.
inline void write_refined_off(const std::string& in, const std::string& out,
                              const std::function<Reference_surfaces::Vec3(const Reference_surfaces::Vec3&)>& lift)
{
  std::ifstream is(in);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  is >> magic >> nv >> nf >> ne;
  if(!is || magic != "OFF") throw std::runtime_error("cannot read " + in);
  std::vector<Reference_surfaces::Vec3> points(nv);
  for(auto& p : points) is >> p.x() >> p.y() >> p.z();
  std::vector<std::array<std::size_t, 3>> triangles(nf);
  for(auto& t : triangles)
  {
    int degree = 0;
    is >> degree >> t[0] >> t[1] >> t[2];
    if(degree != 3) throw std::runtime_error(in + " has a face that is not a triangle");
  }
  if(!is) throw std::runtime_error("cannot read " + in);
  std::unordered_map<std::uint64_t, std::size_t> midpoint;
  midpoint.reserve(2 * nf);
  auto middle = [&](std::size_t a, std::size_t b) {
    const std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::uint64_t(std::max(a, b));
    const auto [it, inserted] = midpoint.emplace(key, points.size());
    if(inserted) points.push_back(lift(0.5 * (points[a] + points[b])));
    return it->second;
  };
  std::ofstream os(out);
  os.precision(17);
  std::vector<std::array<std::size_t, 3>> refined;
  refined.reserve(4 * nf);
  for(const auto& t : triangles)
  {
    const std::size_t a = middle(t[1], t[2]), b = middle(t[2], t[0]), c = middle(t[0], t[1]);
    refined.push_back({t[0], c, b});
    refined.push_back({t[1], a, c});
    refined.push_back({t[2], b, a});
    refined.push_back({a, b, c});
  }
  os << "OFF\n" << points.size() << ' ' << refined.size() << " 0\n";
  for(const auto& p : points) os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for(const auto& t : refined) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if(!os) throw std::runtime_error("cannot write " + out);
}

// The roof of `in` refined 1-to-4 on the exact roof (a height field: its parameters are x, y).
inline void write_refined_roof(const std::string& in, const std::string& out)
{
  const Reference_surfaces::Surface roof = Reference_surfaces::make_surface("roof");
  write_refined_off(in, out, [&](const Reference_surfaces::Vec3& m) { return roof.position(m.x(), m.y()); });
}

// The OFF file of the roof ("roof") or of the closed ellipsoid with semi-axes 1.5, 1.2, 0.8
// ("closed-ellipsoid") with about `requested` triangles in `work`, written by the generator
// unless it is there; above 400k, when the quarter size is there, that mesh refined 1-to-4 on
// the exact surface. Empty when it cannot be written.
inline fs::path reference_file(const fs::path& work, const std::string& surface, int requested,
                               const std::string& generator)
{
  const bool closed = surface == "closed-ellipsoid";
  const std::string stem = closed ? "closed_ellipsoid_" : "scale_roof_";
  const fs::path off = work / (stem + std::to_string(requested) + ".off");
  const fs::path quarter = work / (stem + std::to_string(requested / 4) + ".off");
  if(!fs::exists(off) && requested > 400000 && fs::exists(quarter))
  {
    std::cerr << "benchmark: refining " << quarter.string() << " 1-to-4\n";
    const std::string part = off.string() + ".part";
    const Measurement g = measure_in_child([&](std::map<std::string, double>&) {
      if(closed)
      {
        const Reference_surfaces::Vec3 axes(1.5, 1.2, 0.8); // onto the ellipsoid along the ray from its centre
        write_refined_off(quarter.string(), part, [&](const Reference_surfaces::Vec3& m) {
          return Reference_surfaces::Vec3(m / axes.cwiseInverse().cwiseProduct(m).norm());
        });
      }
      else
        write_refined_roof(quarter.string(), part);
    });
    if(!g.ok)
    {
      std::cerr << "benchmark: refinement failed: " << g.error << '\n';
      return {};
    }
    fs::rename(part, off);
  }
  if(!fs::exists(off))
  {
    std::cerr << "benchmark: writing a " << surface << " with about " << requested << " triangles\n";
    const std::string part = off.string() + ".part";
    // A closed mesh has F = 2V - 4; the roof's border costs ~4%.
    const long vertices = closed ? long(requested / 2 + 2) : long(requested * 0.5225);
    const Measurement g = measure_process({generator, surface, std::to_string(vertices), part});
    if(!g.ok)
    {
      std::cerr << "benchmark: qiso_reference_mesh failed: " << g.error << '\n';
      return {};
    }
    fs::rename(part, off);
  }
  return off;
}

// One factorization of the cotangent Laplacian of the mesh in `off`, reading included in
// the peak memory, not in the time.
template <class EigenCholesky>
Measurement one_factorization(const std::string& off)
{
  return conformal::timed([&](std::map<std::string, double>&) {
    conformal::Case c;
    if(!CGAL::IO::read_polygon_mesh(off, c.mesh)) throw std::runtime_error("cannot read " + off);
    c.length = c.mesh.add_property_map<conformal::Mesh::Edge_index, double>("e:length").first;
    for(auto e : c.mesh.edges())
      c.length[e] =
        std::sqrt(CGAL::squared_distance(c.mesh.point(c.mesh.vertex(e, 0)), c.mesh.point(c.mesh.vertex(e, 1))));
    return conformal::one_factorization<EigenCholesky>(c);
  });
}

// A stage of a qiso run, from its report: seconds, the peak at the end of the stage.
inline Measurement stage_row(const Json_numbers& report, const std::string& stage, const std::string& seconds_key,
                             const std::string& factorizations_key)
{
  Measurement m;
  m.seconds = report(seconds_key);
  m.peak_mib = report("peak_memory_mib." + stage);
  if(!factorizations_key.empty()) m.counters["factorizations"] = report(factorizations_key);
  m.ok = std::isfinite(m.seconds);
  if(!m.ok) m.error = "no " + seconds_key + " in report.json";
  return m;
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "scale";
  std::string generator, yardstick;
#ifdef QISO_REFERENCE_MESH
  generator = QISO_REFERENCE_MESH;
#endif
#ifdef QISO_CGAL_PARAMETERIZATION
  yardstick = QISO_CGAL_PARAMETERIZATION;
#endif
  if(generator.empty() || yardstick.empty() || config.qiso_executable.empty())
  {
    std::cerr << "benchmark: scale: needs the qiso, qiso_reference_mesh and qiso_cgal_parameterization programs\n";
    return;
  }
  const fs::path work = fs::absolute(config.work_directory);
  const std::string layout_row = "qiso --stage layout (whole process)";
  const std::string pipeline_row = "qiso whole pipeline (whole process)";
  const std::string dcm_row = "CGAL DCM example: read, DCM, write";
  const std::string lscm_row = "CGAL LSCM example: read, LSCM, write";
  const std::string factor_row = "one Cholesky of the Laplacian (solver's)";
  const std::string simplicial_row = "one Cholesky of the Laplacian (Eigen LDLT)";
  struct Stage_series
  {
    std::string row, stage, seconds, factorizations;
  };
  const std::vector<Stage_series> stages = {
    {"  read (pipeline)", "curvature", "seconds.read", ""},
    {"  curvature stage", "curvature", "seconds.curvature", ""},
    {"  layout stage", "layout", "seconds.layout", "conformal.factorizations"},
    {"    cone detection", "layout", "cones.detection.seconds", ""},
    {"    conformal solve", "layout", "conformal.seconds", "conformal.factorizations"},
    {"    seamless correction", "layout", "seamless.seconds", ""},
    {"  remesh stage", "remesh", "seconds.remesh", ""},
    {"  optimize stage", "optimize", "seconds.optimize", "s_isothermic.factorizations"}};

  for(int requested : config.triangle_counts)
  {
    const fs::path off = reference_file(work, "roof", requested, generator);
    if(off.empty()) continue;
    const int T = off_triangles(off.string());
    std::cerr << "benchmark: scale: " << T << " triangles\n";
    const fs::path out = work / "scale_out";
    fs::create_directories(out);

    table.add(section, dcm_row, T, measure_process({yardstick, off.string(), (out / "dcm.off").string()}),
              launcher_note());
    table.add(section, lscm_row, T,
              measure_process({yardstick, "--lscm", off.string(), (out / "lscm.off").string()}), launcher_note());
    table.add(section, factor_row, T, one_factorization<Solver_traits::Solver>(off.string()),
              "factorization only; " + Solver_traits::name());
    table.add(section, simplicial_row, T,
              one_factorization<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(off.string()),
              "factorization only");

    {
      const fs::path dir = out / "layout";
      fs::remove_all(dir); // no report of an earlier size may stand in for a failed run
      Measurement m = measure_process({config.qiso_executable, off.string(), "--stage", "layout", "--quiet", "-o", dir.string()});
      const Json_numbers report = Json_numbers::from_file((dir / "report.json").string());
      m.counters["factorizations"] = report("conformal.factorizations");
      table.add(section, layout_row, T, m, launcher_note());
    }
    {
      const fs::path dir = out / "pipeline";
      fs::remove_all(dir);
      Measurement m = measure_process({config.qiso_executable, off.string(), "--quiet", "-o", dir.string()});
      const Json_numbers report = Json_numbers::from_file((dir / "report.json").string());
      m.counters["factorizations"] = report("conformal.factorizations") + report("s_isothermic.factorizations");
      m.counters["quads"] = report("s_isothermic.quads");
      table.add(section, pipeline_row, T, m, launcher_note());
      if(m.ok)
        for(const Stage_series& s : stages)
          table.add(section, s.row, T, stage_row(report, s.stage, s.seconds, s.factorizations),
                    "peak: the process's at the end of the stage");
    }

    enum Quantity { wall, memory, processor };
    auto ratio = [&](const std::string& a, const std::string& b, Quantity q, const std::string& what,
                     const std::string& note) {
      const Measurement* x = table.find(section, a, T);
      const Measurement* y = table.find(section, b, T);
      if(!x || !y || !x->ok || !y->ok) return;
      const double v = q == memory ? x->peak_mib / y->peak_mib
                     : q == wall   ? x->seconds / y->seconds
                                   : x->cpu_seconds / y->cpu_seconds;
      table.add_figure(section, what + " @" + std::to_string(T), v, note);
    };
    ratio(layout_row, dcm_row, wall, "time: qiso layout / CGAL DCM example", "target <= 1.0 at 400k");
    ratio(layout_row, dcm_row, processor, "cpu: qiso layout / CGAL DCM example", "processor time, all threads");
    ratio(layout_row, dcm_row, memory, "memory: qiso layout / CGAL DCM example", "target <= 1.5 at 400k");
    ratio(pipeline_row, dcm_row, wall, "time: qiso pipeline / CGAL DCM example", "target <= 2.0 at 400k");
    ratio(pipeline_row, dcm_row, processor, "cpu: qiso pipeline / CGAL DCM example", "processor time, all threads");
    ratio(pipeline_row, dcm_row, memory, "memory: qiso pipeline / CGAL DCM example", "");
    ratio(layout_row, lscm_row, wall, "time: qiso layout / CGAL LSCM example", "");
    ratio("    conformal solve", factor_row, wall, "time: conformal solve / one Cholesky", "target <= 6");
    ratio(dcm_row, factor_row, wall, "time: CGAL DCM example / one Cholesky", "");
    ratio(layout_row, factor_row, wall, "time: qiso layout / one Cholesky", "");
  }

  for(const std::string& row : {dcm_row, lscm_row, factor_row, simplicial_row, layout_row, pipeline_row})
    table.add_figure(section, "time exponent: " + row, table.scaling_exponent(section, row), "target <= 1.2");
  for(const Stage_series& s : stages)
    table.add_figure(section, "time exponent:" + s.row, table.scaling_exponent(section, s.row), "target <= 1.2");
}

inline Register_section register_scale("scale", run);

} // namespace scale
} // namespace qiso_benchmark

#endif // QISO_BENCH_SCALE_H
