// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// qiso: quasiisothermic quad layout of a triangulated disk, from the command line.
// It reads a mesh, runs the pipeline up to the requested stage, and writes the results
// and report.json into OUTDIR, all or nothing.

#include "pipeline.h"
#include "stages.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/bounding_box.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <new>
#include <thread>

#include <dlfcn.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <memory>
#endif

#ifndef QISO_BUNDLED_MESH
#define QISO_BUNDLED_MESH "roof.off"
#endif
#ifndef QISO_VERSION
#define QISO_VERSION "0.0.0"
#endif

namespace qiso {
namespace {

void describe_input(Pipeline& p)
{
  const Mesh& m = p.input.mesh;
  double length = 0;
  std::size_t border_edges = 0;
  for(auto e : edges(m))
  {
    length += CGAL::Polygon_mesh_processing::edge_length(e, m);
    if(m.is_border(e)) ++border_edges;
  }
  p.mean_edge_length = length / double(m.number_of_edges());
  const auto box = CGAL::bbox_3(m.points().begin(), m.points().end());
  p.bbox_diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                              CGAL::square(box.zmax() - box.zmin()));
  if(!(p.mean_edge_length > 0) || !(p.bbox_diagonal > 0))
    throw Input_error("'" + p.input.path + "' has no extent (all vertices coincide)");

  Json& in = p.report["input"];
  in["path"] = p.input.path;
  in["format"] = p.input.format;
  in["file_vertices"] = p.input.file_vertices;
  in["vertices"] = m.number_of_vertices();
  in["file_faces"] = p.input.file_faces;
  in["triangulated_polygons"] = p.input.triangulated_faces;
  in["triangles"] = m.number_of_faces();
  in["edges"] = m.number_of_edges();
  in["boundary_edges"] = border_edges;
  in["mean_edge_length"] = p.mean_edge_length;
  in["bbox_diagonal"] = p.bbox_diagonal;
  const Input_repairs& r = p.input.repairs;
  Json& repairs = in["repairs"];
  repairs["merged_vertices"] = r.merged_vertices;
  repairs["collapsed_faces"] = r.collapsed_faces;
  repairs["reoriented_faces"] = r.reoriented_faces;
  repairs["triangulated_polygons"] = r.triangulated_polygons;
  repairs["repaired_degenerate_faces"] = r.repaired_degenerate_faces;
}

void record_options(Pipeline& p)
{
  const Options& o = p.options;
  Json& j = p.report["options"];
  j["stage"] = stage_name(o.last_stage);
  j["curvature"] = o.curvature;
  j["radius"] = o.radius > 0 ? Json(o.radius) : Json("auto");
  j["cones"] = o.cones;
  if(o.quads > 0)
    j["quads"] = o.quads;
  else
    j["spacing"] = o.spacing > 0 ? Json(o.spacing) : Json("default");
  j["border"] = o.border;
  j["incircles"] = o.incircles;
  j["threads"] = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

int run(const Options& options)
{
  Pipeline p;
  p.options = options;
  p.progress = Progress(options.quiet);
  const std::string path = options.input.empty() ? std::string(QISO_BUNDLED_MESH) : options.input;

  // Refuse a request for a stage this build does not have before any work is done.
  if(options.stage_given && stage_function(options.last_stage) == nullptr)
    throw Usage_error(std::string("the ") + stage_name(options.last_stage) +
                      " stage is not available in this version of qiso");

  Output_files out(options.output_directory);
  Stopwatch total;
  p.report["qiso"]["version"] = QISO_VERSION;
  p.progress.begin("reading " + path);
  Stopwatch reading;
  p.input = read_input_mesh(path);
  describe_input(p);
  record_options(p);
  p.report["seconds"]["read"] = reading.seconds();
  p.progress.end(reading.seconds());

  Json stages_run = Json::array();
  for(int s = 0; s <= int(options.last_stage); ++s)
  {
    const Stage stage = Stage(s);
    Stage_function run_stage = stage_function(stage);
    if(!run_stage)
    {
      p.report["stages_unavailable"].push_back(stage_name(stage));
      continue;
    }
    p.progress.begin(std::string(stage_name(stage)) + " stage");
    Stopwatch watch;
    run_stage(p, out);
    p.report["seconds"][stage_name(stage)] = watch.seconds();
    p.report["peak_memory_mib"][stage_name(stage)] = peak_memory_mib();
    p.progress.end(watch.seconds());
    stages_run.push_back(stage_name(stage));
  }
  p.report["stages_run"] = stages_run;
  p.report["seconds"]["total"] = total.seconds();
  p.report["peak_memory_mib"]["total"] = peak_memory_mib();
  for(const std::string& w : p.warnings) p.report["warnings"].push_back(w);
  out.write("report.json", [&](std::ostream& os) { os << p.report.dump(); });
  out.commit();
  for(const std::string& w : p.warnings) std::cerr << "qiso: warning: " << w << '\n';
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
  catch(const Usage_error& e)
  {
    std::cerr << "qiso: error: " << e.what() << '\n';
    return 2;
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
