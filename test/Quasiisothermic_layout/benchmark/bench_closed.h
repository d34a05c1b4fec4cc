// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Benchmark section "closed": `qiso --stage layout` (curvature, cones, conformal map,
// seamless correction) as a whole process on a closed surface of genus 0, the triaxial
// ellipsoid with semi-axes 1.5, 1.2, 0.8 (four +pi cones at its umbilics), against the roof
// disk of the scale section (two lemons, two stars) at every --triangles size, in the same
// run. It prints the time ratio closed / disk at every size (target <= 1.3; also in
// processor time, which other jobs on the machine disturb less), the memory ratio, and the
// exponents of the closed surface's time and peak memory against the triangle count (the
// least-squares slope of the logarithms; target about 1, linear).
//
// The meshes are those of the scale section's reference_file(): written by qiso_reference_mesh
// up to 400k triangles, refined 1-to-4 on the exact surface above; they stay in --work.
// The peak memory is the process's, with the launcher's resident memory at the fork in it.

#ifndef QISO_BENCH_CLOSED_H
#define QISO_BENCH_CLOSED_H

#include "bench_scale.h"
#include "benchmark_support.h"

#include <cmath>
#include <string>
#include <vector>

namespace qiso_benchmark {
namespace closed {

namespace fs = std::filesystem;

// The least-squares slope of log(peak memory) against log(triangles) of one series.
inline double memory_exponent(const std::vector<std::pair<int, Measurement>>& series)
{
  std::vector<double> x, y;
  for(const auto& [triangles, m] : series)
    if(m.ok && m.peak_mib > 0)
    {
      x.push_back(std::log(double(triangles)));
      y.push_back(std::log(m.peak_mib));
    }
  if(x.size() < 2) return NAN;
  double mx = 0, my = 0;
  for(std::size_t i = 0; i < x.size(); ++i) mx += x[i] / double(x.size()), my += y[i] / double(x.size());
  double sxy = 0, sxx = 0;
  for(std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

inline void run(const Config& config, Table& table)
{
  const std::string section = "closed";
  std::string generator;
#ifdef QISO_REFERENCE_MESH
  generator = QISO_REFERENCE_MESH;
#endif
  if(generator.empty() || config.qiso_executable.empty())
  {
    std::cerr << "benchmark: closed: needs the qiso and qiso_reference_mesh programs\n";
    return;
  }
  const fs::path work = fs::absolute(config.work_directory);
  const std::string closed_row = "qiso --stage layout, closed ellipsoid";
  const std::string disk_row = "qiso --stage layout, roof disk";
  std::vector<std::pair<int, Measurement>> closed_series;

  // One whole-process layout stage: the measurement, its cones and seamless seconds noted.
  auto layout = [&](const fs::path& off, const std::string& name) {
    const fs::path dir = work / "closed_out" / name;
    fs::remove_all(dir); // no report of an earlier size may stand in for a failed run
    Measurement m =
      measure_process({config.qiso_executable, off.string(), "--stage", "layout", "--quiet", "-o", dir.string()});
    const Json_numbers report = Json_numbers::from_file((dir / "report.json").string());
    m.counters["cones"] = report("cones.count");
    m.counters["seamless_s"] = report("seamless.seconds");
    return m;
  };

  for(int requested : config.triangle_counts)
  {
    const fs::path closed_off = scale::reference_file(work, "closed-ellipsoid", requested, generator);
    const fs::path disk_off = scale::reference_file(work, "roof", requested, generator);
    if(closed_off.empty() || disk_off.empty()) continue;
    const int T = scale::off_triangles(closed_off.string()), disk_T = scale::off_triangles(disk_off.string());
    std::cerr << "benchmark: closed: " << T << " triangles closed, " << disk_T << " on the disk\n";

    const Measurement c = layout(closed_off, "closed_" + std::to_string(requested));
    const Measurement d = layout(disk_off, "disk_" + std::to_string(requested));
    table.add(section, closed_row, T, c, scale::launcher_note());
    table.add(section, disk_row, disk_T, d, scale::launcher_note());
    closed_series.emplace_back(T, c);
    if(c.ok && d.ok)
    {
      table.add_figure(section, "time: closed / disk @" + std::to_string(T), c.seconds / d.seconds,
                       "target <= 1.3; disk " + std::to_string(disk_T) + " triangles");
      table.add_figure(section, "cpu: closed / disk @" + std::to_string(T), c.cpu_seconds / d.cpu_seconds,
                       "processor time: less disturbed by other jobs");
      table.add_figure(section, "memory: closed / disk @" + std::to_string(T), c.peak_mib / d.peak_mib, "");
    }
  }
  table.add_figure(section, "time exponent: " + closed_row, table.scaling_exponent(section, closed_row),
                   "target about 1");
  table.add_figure(section, "memory exponent: " + closed_row, memory_exponent(closed_series), "target about 1");
}

inline Register_section register_closed("closed", run);

} // namespace closed
} // namespace qiso_benchmark

#endif // QISO_BENCH_CLOSED_H
