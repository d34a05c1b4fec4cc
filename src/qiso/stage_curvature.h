// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The curvature stage of qiso: principal curvatures and directions per vertex, the
// per-edge angle alpha of the paper's eq. (1), curvature.ply and the "curvature" section
// of the report.

#ifndef QISO_STAGE_CURVATURE_H
#define QISO_STAGE_CURVATURE_H

#include "pipeline.h"
#include "text_output.h"

#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

namespace qiso {

namespace internal {

inline CGAL::Quasiisothermic_layout::Principal_curvature_method curvature_method(const std::string& name)
{
  using Method = CGAL::Quasiisothermic_layout::Principal_curvature_method;
  if(name == "auto") return Method::adaptive_jet_fitting;
  if(name == "jet") return Method::jet_fitting;
  if(name == "normal-cycle") return Method::normal_cycle;
  throw Usage_error("unknown curvature estimator '" + name + "' (auto, jet or normal-cycle)");
}

inline void write_curvature_ply(std::ostream& os, const Input_mesh& input,
                                const Mesh::Property_map<Mesh::Vertex_index, double>& kmax,
                                const Mesh::Property_map<Mesh::Vertex_index, double>& kmin,
                                const Mesh::Property_map<Mesh::Vertex_index, Kernel::Vector_3>& dmax)
{
  Text_writer out(os);
  out << "ply\nformat ascii 1.0\ncomment qiso principal curvatures; dmax: unit direction of maximal curvature\n"
      << "element vertex " << input.file_vertices << '\n';
  for(const char* name : {"x", "y", "z", "kmax", "kmin", "dmax_x", "dmax_y", "dmax_z"})
    out << "property double " << name << '\n';
  out << "end_header\n";
  for(std::size_t i = 0; i < input.file_vertices; ++i) // in file order; merged duplicates repeat their vertex
  {
    const Mesh::Vertex_index v = input.vertex_of_file_vertex(i);
    const Point_3& p = input.mesh.point(v);
    const Kernel::Vector_3& d = dmax[v];
    out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << kmax[v] << ' ' << kmin[v] << ' ' << d.x() << ' ' << d.y()
        << ' ' << d.z() << '\n';
  }
}

} // namespace internal

/// Estimates the principal curvatures of p.input.mesh with the estimator of --curvature
/// and --radius, leaves "v:kmax", "v:kmin", "v:dmax", "v:dmin" and "e:alpha" on the mesh,
/// writes curvature.ply and fills the "curvature" section of the report.
inline void run_curvature_stage(Pipeline& p, Output_files& out)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  Mesh& m = p.input.mesh;
  QL::Principal_curvature_options options;
  options.method = internal::curvature_method(p.options.curvature);
  options.radius = p.options.radius;

  auto kmax = m.add_property_map<Mesh::Vertex_index, double>("v:kmax", 0.0).first;
  auto kmin = m.add_property_map<Mesh::Vertex_index, double>("v:kmin", 0.0).first;
  auto dmax = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmax", CGAL::NULL_VECTOR).first;
  auto dmin = m.add_property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmin", CGAL::NULL_VECTOR).first;
  auto alpha = m.add_property_map<Mesh::Edge_index, double>("e:alpha", 0.0).first;

  QL::Principal_curvature_report r;
  std::string alpha_from;
  try
  {
    if(options.method == QL::Principal_curvature_method::normal_cycle)
    {
      // The paper's choice: the tensor at edge midpoints gives the line of each edge.
      QL::Normal_cycle_options o;
      o.radius = options.radius;
      const QL::Normal_cycle_curvature_estimator<Mesh> estimator(m, o);
      r = estimator.estimate_all(kmax, kmin, dmax, dmin);
      auto edge_dmax = m.add_property_map<Mesh::Edge_index, Kernel::Vector_3>("e:qiso_dmax", CGAL::NULL_VECTOR).first;
      estimator.estimate_all_edges(edge_dmax);
      QL::compute_curvature_line_angles_from_edge_lines(m, edge_dmax, alpha);
      m.remove_property_map(edge_dmax);
      alpha_from = "normal cycle at edge midpoints";
    }
    else
    {
      r = QL::estimate_principal_curvatures(m, kmax, kmin, dmax, dmin, options);
      QL::compute_curvature_line_angles(m, dmax, alpha);
      alpha_from = "vertex directions";
    }
  }
  catch(const std::invalid_argument& e)
  {
    throw Input_error(std::string("'") + p.input.path + "': " + e.what());
  }

  for(Mesh::Vertex_index v : m.vertices())
  {
    const Kernel::Vector_3& d = dmax[v];
    if(!std::isfinite(kmax[v]) || !std::isfinite(kmin[v]) || !std::isfinite(d.x()) || !std::isfinite(d.y()) ||
       !std::isfinite(d.z()))
      throw std::runtime_error("curvature estimation produced a non-finite value at vertex " +
                               std::to_string(std::size_t(v)));
  }
  for(Mesh::Edge_index e : m.edges())
    if(!std::isfinite(alpha[e]))
      throw std::runtime_error("curvature line angle is not finite at edge " + std::to_string(std::size_t(e)));

  out.write("curvature.ply", [&](std::ostream& os) { internal::write_curvature_ply(os, p.input, kmax, kmin, dmax); });

  Json& j = p.report["curvature"];
  j["method"] = QL::method_name(r.method);
  j["vertices"] = r.vertices;
  if(r.method != QL::Principal_curvature_method::normal_cycle) j["degree"] = r.degree;
  if(r.rings > 0) j["rings"] = r.rings;
  else
  {
    j["radius"] = r.radius; // in mean edge lengths; the mean choice for the adaptive estimator
    j["min_radius"] = r.min_radius;
    j["max_radius"] = r.max_radius;
  }
  if(r.method == QL::Principal_curvature_method::adaptive_jet_fitting)
  {
    j["noise_estimate"] = r.noise_estimate; // in mean edge lengths
    Json& by_degree = j["vertices_by_degree"];
    for(int d = 2; d <= 4; ++d) by_degree[std::to_string(d)] = r.vertices_by_degree[d];
  }
  j["enlarged_neighbourhoods"] = r.enlarged_neighbourhoods;
  j["alpha_from"] = alpha_from;
  j["mean_edge_length"] = r.mean_edge_length;
  j["seconds"] = r.seconds;
}

} // namespace qiso

#endif // QISO_STAGE_CURVATURE_H
