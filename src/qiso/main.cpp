// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// qiso: quasiisothermic quad layout of a triangulated surface, from the command line. It
// reads and checks a mesh, runs the package's pipeline (Quasiisothermic_mesh_layout) on each
// of its connected components (Connected_component_layouts) up to the requested stage, and
// writes the results and report.json into OUTDIR, all or nothing.

#include "cone_file.h"
#include "input_mesh.h"
#include "layout.h"
#include "options.h"
#include "output_files.h"
#include "outputs.h"
#include "progress.h"
#include "report_json.h"

#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/surface_topology.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/bounding_box.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <dlfcn.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <memory>
#include <tbb/global_control.h>
#endif

#ifndef QISO_BUNDLED_MESH
#define QISO_BUNDLED_MESH "roof.off"
#endif
#ifndef QISO_VERSION
#define QISO_VERSION "0.0.0"
#endif

namespace qiso {
namespace {

using Stopwatch = CGAL::Quasiisothermic_layout::internal::Stopwatch;

Input_description describe(const Input_mesh& input)
{
  const Mesh& m = input.mesh;
  Input_description d;
  double length = 0;
  for(auto e : edges(m))
  {
    length += CGAL::Polygon_mesh_processing::edge_length(e, m);
    if(m.is_border(e)) ++d.boundary_edges;
  }
  d.mean_edge_length = length / double(m.number_of_edges());
  d.topology = CGAL::Quasiisothermic_layout::internal::surface_topology(
    CGAL::Quasiisothermic_layout::internal::make_indexed_triangle_mesh(m));
  const auto box = CGAL::bbox_3(m.points().begin(), m.points().end());
  d.bbox_diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                              CGAL::square(box.zmax() - box.zmin()));
  if(!(d.mean_edge_length > 0) || !(d.bbox_diagonal > 0))
    throw Input_error("'" + input.path + "' has no extent (all vertices coincide)");
  return d;
}

int run(const Options& options)
{
  Output_files out(options.output_directory);
  const Stopwatch total;
  Json report = Json::object();
  report["qiso"]["version"] = QISO_VERSION;
  Progress progress(options.quiet);

  const std::string path = options.input.empty() ? std::string(QISO_BUNDLED_MESH) : options.input;
  progress.begin("reading " + path);
  const Stopwatch reading;
  Input_mesh input = read_input_mesh(path);
  const Input_description description = describe(input);
  const QL::Quasiisothermic_layout_options layout_options = qiso::layout_options(options);
  Component_layouts layouts(input.mesh);
  if(layout_options.cones == QL::Cone_choice::given) layouts.set_cones(read_cone_file(options.cones, input));
  report["input"] = internal::input_json(input, description);
  report["options"] = internal::options_json(options);
  report["seconds"]["read"] = reading.seconds();
  progress.end(reading.seconds());

  Stage_monitor monitor(progress);
  try
  {
    layouts.compute(layout_options, monitor);
  }
  catch(const std::invalid_argument& e) // the mesh is not one the method can take
  {
    throw Input_error("'" + path + "': " + e.what());
  }

  const Stopwatch writing;
  const Vertex_numbering numbering(input, layouts);
  write_outputs(out, layouts, input, numbering, description);
  add_layouts_report(report, layouts, numbering, description, layout_options, options.cones);
  std::vector<std::string> warnings;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
  {
    const Layout_report& result = layouts.report(c);
    for(QL::Pipeline_stage s : result.stages_run)
    {
      Json& seconds = report["seconds"][QL::stage_name(s)];
      seconds = (c == 0 ? 0.0 : seconds.number()) + result.seconds(s);
      report["peak_memory_mib"][QL::stage_name(s)] = monitor.peak_memory().at(s);
    }
    const std::string component =
      layouts.number_of_components() == 1 ? "" : "component " + std::to_string(c + 1) + ": ";
    for(const std::string& w : result.warnings) warnings.push_back(component + w);
  }
  report["seconds"]["write"] = writing.seconds();
  report["seconds"]["total"] = total.seconds();
  report["peak_memory_mib"]["total"] = peak_memory_mib();
  for(const std::string& w : warnings) report["warnings"].push_back(w);
  out.write("report.json", [&](std::ostream& os) { os << report.dump(); });
  out.commit();
  for(const std::string& w : warnings) std::cerr << "qiso: warning: " << w << '\n';
  return 0;
}

// CHOLMOD's supernodal factorizations run in the BLAS. OpenBLAS's threads wait for work
// by spinning: on a busy machine that made the S-isothermic stage of a 1000-quad mesh 25
// times slower (60 s instead of 2.5 s), for at most 1 s gained on a 400k-triangle layout
// when idle. So qiso runs the BLAS on one thread, or on --threads N, unless
// OPENBLAS_NUM_THREADS says otherwise (looked up at run time: any BLAS may be the system's).
void limit_blas_threads(int threads)
{
  if(threads <= 0 && std::getenv("OPENBLAS_NUM_THREADS")) return;
  using Set_threads = void (*)(int);
  if(void* f = ::dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<Set_threads>(f)(std::max(threads, 1));
}

} // namespace
} // namespace qiso

int main(int argc, char** argv)
{
  using namespace qiso;
  Options options;
  try
  {
    options = parse_options(std::vector<std::string>(argv + 1, argv + argc));
  }
  catch(const Usage_error& e)
  {
    std::cerr << "qiso: error: " << e.what() << " (see qiso --help)\n";
    return 2;
  }
  if(options.help)
  {
    std::cout << usage_text();
    return 0;
  }
  if(options.version)
  {
    std::cout << "qiso " << QISO_VERSION << '\n';
    return 0;
  }
#ifdef CGAL_LINKED_WITH_TBB
  std::unique_ptr<tbb::global_control> threads;
  if(options.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    std::size_t(options.threads));
#endif
  limit_blas_threads(options.threads);
  try
  {
    return run(options);
  }
  catch(const std::bad_alloc&)
  {
    std::cerr << "qiso: error: out of memory\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "qiso: error: " << e.what() << '\n';
  }
  catch(...)
  {
    std::cerr << "qiso: error: internal error (unknown exception)\n";
  }
  return 1;
}
