// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What the stages of qiso hand to each other. Per-element results live as named property
// maps on the input Surface_mesh (for example "v:kmax", "e:alpha", "h:uv"), so that a stage
// only needs the names of what it reads; everything else is a field here.

#ifndef QISO_PIPELINE_H
#define QISO_PIPELINE_H

#include "input_mesh.h"

#include <CGAL/Quasiisothermic_layout/Cone.h>

#include "json.h"
#include "options.h"
#include "output_files.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

namespace qiso {

/// Progress lines on stderr, only when it is a terminal and --quiet is not given.
class Progress
{
public:
  explicit Progress(bool quiet) : enabled_(!quiet && ::isatty(STDERR_FILENO)) {}
  bool enabled() const { return enabled_; }
  void begin(const std::string& what)
  {
    if(enabled_) std::cerr << "qiso: " << what << "..." << std::flush;
  }
  void end(double seconds)
  {
    if(enabled_) std::fprintf(stderr, " %.2f s\n", seconds);
  }
  /// A fraction done, redrawn in place.
  void fraction(const std::string& what, double f)
  {
    if(enabled_) std::fprintf(stderr, "\rqiso: %s... %3d%%", what.c_str(), int(100 * f));
  }

private:
  bool enabled_;
};

/// Peak resident memory of this process so far, in MiB.
inline double peak_memory_mib()
{
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

struct Pipeline
{
  Options options;
  Input_mesh input;
  double mean_edge_length = 0;
  double bbox_diagonal = 0;
  Json report = Json::object();
  Progress progress{true};

  // Results handed from stage to stage that are not per-element property maps.
  std::vector<CGAL::Quasiisothermic_layout::Cone<Mesh::Vertex_index>> cones; // layout stage
  Mesh quads;                                                // remesh stage
  Mesh s_isothermic;                                         // optimize stage
  std::vector<std::string> warnings; // printed on stderr after a run that succeeded
};

/// The number of a mesh vertex in qiso's outputs (cones.txt, report.json): its vertex in the
/// input file. The vertices inserted at umbilics for the cones (--cone-placement umbilic) come
/// after the file's vertices, in the order of their insertion, as they come after the input's
/// vertices in layout.obj.
inline std::size_t output_vertex_index(const Input_mesh& input, Mesh::Vertex_index v)
{
  const std::size_t i = std::size_t(v), read = input.file_vertex_of_mesh_vertex.size();
  return i < read ? input.file_vertex_of_mesh_vertex[i] : input.file_vertices + (i - read);
}

/// Wall-clock timer for a stage.
class Stopwatch
{
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

private:
  std::chrono::steady_clock::time_point start_;
};

} // namespace qiso

#endif // QISO_PIPELINE_H
