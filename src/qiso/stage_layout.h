// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The layout stage of qiso: boundary angles from the curvature line angles "e:alpha", the
// cones (--cones none|auto|FILE), the discrete conformal map, the cut graph and the layout
// in grid units (--spacing H | --quads N). It hands "h:uv", "v:log_scale" and "e:seam" to
// the next stages, writes cones.txt and layout.obj, and the report sections "boundary",
// "cones", "conformal", "layout" and "modulus".

#ifndef QISO_STAGE_LAYOUT_H
#define QISO_STAGE_LAYOUT_H

#include "figures.h"
#include "pipeline.h"
#include "stage_cones.h"
#include "text_output.h"

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/split_boundary_slivers.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_invoke.h>
#endif

#include <cctype>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

using Layout_cone = CGAL::Quasiisothermic_layout::Cone<Mesh::Vertex_index>;

namespace internal {

inline bool is_integer_token(const std::string& t, bool allow_sign)
{
  std::size_t i = (allow_sign && !t.empty() && (t[0] == '-' || t[0] == '+')) ? 1 : 0;
  if(i == t.size() || t.size() > 12) return false;
  for(std::size_t k = i; k < t.size(); ++k)
    if(!std::isdigit((unsigned char)t[k])) return false;
  return true;
}

/// split_boundary_slivers() on the pipeline's mesh, with the curvature maps of every new
/// vertex the means of its edge's ends (the directions as lines: a sliver's plane says
/// nothing of the tangent plane), and "e:alpha" of the new edges from them. Returns the
/// number of splits.
inline std::size_t split_boundary_slivers(Mesh& mesh)
{
  Curvature_maps maps(mesh, "the boundary sliver split");
  auto mean_line = [](const Kernel::Vector_3& x, const Kernel::Vector_3& y) {
    const Kernel::Vector_3 sum = x + (x * y < 0 ? -y : y);
    const double length = std::sqrt(sum.squared_length());
    return length > 0 ? sum / length : x;
  };
  const std::size_t old_edges = mesh.number_of_edges();
  const auto inserted = CGAL::Quasiisothermic_layout::split_boundary_slivers(mesh);
  for(const auto& [v, a, b] : inserted)
  {
    maps.kmax[v] = 0.5 * (maps.kmax[a] + maps.kmax[b]);
    maps.kmin[v] = 0.5 * (maps.kmin[a] + maps.kmin[b]);
    maps.dmax[v] = mean_line(maps.dmax[a], maps.dmax[b]);
    if(maps.have_dmin) maps.dmin[v] = mean_line(maps.dmin[a], maps.dmin[b]);
  }
  if(!inserted.empty()) maps.set_alpha_of_new_edges(mesh, old_edges);
  return inserted.size();
}

} // namespace internal

/// Reads a cone file: one `vertex_index curvature_over_pi` per line, the index counted in
/// the input file's vertex order (blank lines and lines starting with '#' are skipped).
/// Refuses, naming the line: malformed lines, non-integer curvatures, vertices out of range
/// or on the boundary, a vertex given twice, curvature 0 (no cone) or above 1 (a cone angle
/// must stay positive).
inline std::vector<Layout_cone> read_cone_file(const std::string& path, const Input_mesh& input)
{
  const Mesh& mesh = input.mesh;
  std::ifstream in(path);
  if(!in) throw std::runtime_error("cannot read cone file '" + path + "'");
  std::vector<Layout_cone> cones;
  std::map<std::size_t, std::size_t> line_of_vertex;
  std::string line;
  std::size_t number = 0;
  while(std::getline(in, line))
  {
    ++number;
    const std::string where = "cone file '" + path + "' line " + std::to_string(number) + ": ";
    std::istringstream ss(line);
    std::vector<std::string> tokens;
    for(std::string t; ss >> t;) tokens.push_back(t);
    if(tokens.empty() || tokens[0][0] == '#') continue;
    if(tokens.size() != 2)
      throw std::runtime_error(where + "expected 'vertex_index curvature_over_pi', got '" + line + "'");
    if(!internal::is_integer_token(tokens[0], false))
      throw std::runtime_error(where + "the vertex index must be a non-negative integer, got '" + tokens[0] + "'");
    if(!internal::is_integer_token(tokens[1], true))
      throw std::runtime_error(where + "the curvature must be an integer multiple of pi (1 or -1 for the cones of "
                               "a curvature line field), got '" + tokens[1] + "'");
    const std::size_t file_vertex = std::stoull(tokens[0]);
    const int curvature = std::stoi(tokens[1]);
    if(file_vertex >= input.file_vertices)
      throw std::runtime_error(where + "vertex " + tokens[0] + " is out of range (the mesh has " +
                               std::to_string(input.file_vertices) + " vertices)");
    const Mesh::Vertex_index v = input.vertex_of_file_vertex(file_vertex);
    const std::size_t vertex = std::size_t(v);
    if(mesh.is_border(v, false))
      throw std::runtime_error(where + "vertex " + tokens[0] + " is on the boundary; cones must be interior vertices");
    if(line_of_vertex.count(vertex))
      throw std::runtime_error(where + "vertex " + tokens[0] + " is already a cone (line " +
                               std::to_string(line_of_vertex[vertex]) + ")");
    if(curvature == 0) throw std::runtime_error(where + "curvature 0 is no cone");
    if(curvature > 1)
      throw std::runtime_error(where + "curvature " + tokens[1] + " pi would make the cone angle " +
                               std::to_string(2 - curvature) + " pi; it must stay positive (curvature at most 1)");
    line_of_vertex[vertex] = number;
    cones.push_back({v, curvature});
  }
  return cones;
}

/// Writes the layout as OBJ: the vertices in mesh order, one `vt` per face corner, faces
/// `f v/vt v/vt v/vt` in mesh order; the texture coordinates in grid units.
template <class UVMap>
void write_layout_obj(std::ostream& os, const Mesh& mesh, UVMap uv)
{
  Text_writer out(os);
  out << "# qiso layout: per-corner texture coordinates in grid units (grid lines at integers)\n";
  for(auto v : mesh.vertices())
  {
    const auto& p = mesh.point(v);
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for(auto f : mesh.faces())
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      out << "vt " << uv[h].x() << ' ' << uv[h].y() << '\n';
  std::size_t corner = 1;
  for(auto f : mesh.faces())
  {
    out << 'f';
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      out << ' ' << (std::size_t(mesh.target(h)) + 1) << '/' << corner++;
    out << '\n';
  }
}

inline void run_layout_stage(Pipeline& p, Output_files& out)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  Mesh& mesh = p.input.mesh;

  const auto [alpha, have_alpha] = mesh.property_map<Mesh::Edge_index, double>("e:alpha");
  if(!have_alpha)
    throw std::runtime_error("the layout stage needs the curvature line angles 'e:alpha' of the curvature stage");

  // The cones: from a file (checked before any work), none, or those of the curvature line field.
  std::vector<Layout_cone> cones;
  Json cone_report = Json::object();
  const std::string& choice = p.options.cones;
  if(choice == "none")
    cone_report["source"] = "none";
  else if(choice != "auto")
  {
    cones = read_cone_file(choice, p.input);
    cone_report["source"] = choice;
  }

  // Boundary triangles flatter than 150 degrees across their boundary edge (slivers of CAD
  // exports and local refinements) are split first; no other mesh has them.
  const std::size_t sliver_splits = internal::split_boundary_slivers(mesh);

  QL::Parameterization_options options;
  options.spacing_in_mean_edge_lengths = p.options.spacing;
  options.cells = p.options.quads > 0 ? std::size_t(p.options.quads) : 0;

  // Results go into local maps first: nothing is handed on if the stage fails.
  Mesh::Property_map<Mesh::Halfedge_index, Kernel::Point_2> uv;
  Mesh::Property_map<Mesh::Vertex_index, double> log_scale;
  Mesh::Property_map<Mesh::Edge_index, bool> seam;
  auto remove_results = [&] {
    mesh.remove_property_map(uv);
    mesh.remove_property_map(log_scale);
    mesh.remove_property_map(seam);
  };
  QL::Parameterization_report r;
  // Automatic cones closer to each other than the grid resolves cannot all sit on
  // half-integer points: the seamless correction then folds triangles between them, and the
  // quad extraction would refuse the layout. The cones are then found again on a coarser
  // scale (a larger cancellation radius and smoothing length), at most twice; a clean field
  // keeps the cones of the first round. Vertices inserted at umbilics in an earlier round
  // stay: they lie on the input's triangles.
  QL::Curvature_line_singularity_parameters detection;
  Json seamless_report;
  const int max_coarsenings = choice == "auto" ? 2 : 0;
  for(int coarsening = 0;; ++coarsening)
  {
    if(choice == "auto")
    {
      Detected_cones detected = detect_cones_for_pipeline(p, detection);
      cones = std::move(detected.cones);
      cone_report["source"] = "auto";
      cone_report["detection"] = std::move(detected.report);
      cone_report["detection"]["coarsenings"] = coarsening;
    }
    bool created;
    std::tie(uv, created) = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv", Kernel::Point_2(0, 0));
    std::tie(log_scale, created) = mesh.add_property_map<Mesh::Vertex_index, double>("v:log_scale", 0.0);
    std::tie(seam, created) = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam", false);
    try
    {
      // A temporary: its conformal solver keeps the factorization of the Hessian, which is
      // released here, before the seamless correction factorizes its own system.
      r = QL::Quasiisothermic_parameterization<Mesh>(options).parameterize(mesh, alpha, cones, uv, log_scale, seam);
      p.cones = cones;
      // With cones the layout has cuts; the seamless correction makes the grid continue across them.
      if(r.seam_edges > 0) seamless_report = make_layout_seamless(p);
    }
    catch(...)
    {
      remove_results();
      throw;
    }
    const bool folded = r.seam_edges > 0 && seamless_report["flipped_triangles"].number() > 0;
    if(!folded || coarsening == max_coarsenings) break;
    remove_results();
    detection.cancellation_radius *= 8.0 / 3.0;
    detection.smoothing_length *= 1.5;
  }
  if(r.seam_edges > 0) p.report["seamless"] = std::move(seamless_report);
  std::vector<double> edge_modulus(mesh.number_of_edges() + mesh.number_of_removed_edges(), 0.0);
  const QL::Modulus_statistics modulus = QL::compute_modulus(
    mesh, alpha, uv, boost::make_iterator_property_map(edge_modulus.begin(), get(boost::edge_index, mesh)));

  Json& b = p.report["boundary"];
  b["vertices"] = r.boundary.boundary_vertices;
  b["split_slivers"] = sliver_splits;
  b["theta_min"] = r.boundary.min_angle;
  b["theta_max"] = r.boundary.max_angle;
  b["theta_mean"] = r.boundary.mean_angle;
  b["max_deviation_from_surface_angle"] = r.boundary.max_deviation_from_surface;
  b["boundary_curvature_over_pi"] = r.boundary.boundary_curvature_over_pi;
  b["euler_characteristic"] = r.boundary.euler_characteristic;
  b["required_cone_curvature_over_pi"] = r.boundary.required_cone_curvature_over_pi;
  b["gauss_bonnet_residual"] = r.gauss_bonnet.residual;

  cone_report["count"] = cones.size();
  cone_report["total_curvature_over_pi"] = r.gauss_bonnet.cone_curvature_over_pi;
  Json list = Json::array();
  for(const Layout_cone& c : cones)
  {
    Json item = Json::array();
    item.push_back(output_vertex_index(p.input, c.vertex));
    item.push_back(c.curvature_over_pi);
    list.push_back(item);
  }
  cone_report["cones"] = list;
  p.report["cones"] = cone_report;

  Json& c = p.report["conformal"];
  c["solver"] = r.conformal.solver;
  c["iterations"] = r.conformal.iterations;
  c["max_angle_error"] = r.conformal.max_angle_error;
  c["initial_max_angle_error"] = r.conformal.initial_max_angle_error;
  c["factorizations"] = r.conformal.factorizations;
  c["symbolic_analyses"] = r.conformal.symbolic_analyses;
  c["linear_solver_iterations"] = r.conformal.linear_solver_iterations;
  c["steps_with_earlier_factorization"] = r.conformal.steps_with_earlier_factorization;
  c["gauss_bonnet_residual"] = r.conformal.gauss_bonnet_residual;
  c["stopped_at_round_off"] = r.conformal.stopped_at_round_off;
  c["angle_error_bound"] = r.conformal.angle_error_bound;
  c["factorization_seconds"] = r.conformal.factorization_seconds;
  c["energy_seconds"] = r.conformal.energy_seconds;
  c["line_search_halvings"] = r.conformal.line_search_halvings;
  c["degenerate_triangles"] = r.conformal.degenerate_triangles;
  c["degenerate_triangles_without_flips"] = r.conformal.degenerate_triangles_without_flips;
  c["intrinsic_flips"] = r.conformal.intrinsic_flips;
  c["seconds"] = r.conformal.seconds;

  Json& l = p.report["layout"];
  l["grid_spacing"] = r.grid_spacing;
  l["grid_spacing_in_mean_edge_lengths"] = r.grid_spacing / r.mean_edge_length;
  l["cells"] = r.parameter_area;
  l["layout_scale"] = r.layout_scale;
  l["seam_edges"] = r.seam_edges;
  l["flipped_triangles"] = r.flipped_triangles;
  l["max_boundary_alignment_error"] = r.max_boundary_alignment_error;
  l["max_layout_closure_error"] = r.max_layout_closure_error;

  Json& m = p.report["modulus"];
  m["mean"] = modulus.mean;
  m["max"] = modulus.max;
  m["std"] = modulus.standard_deviation;
  m["boundary_max"] = modulus.boundary_max;
  m["edges"] = modulus.edges;
  m["boundary_edges"] = modulus.boundary_edges;
  m["against"] = "estimated curvature directions (e:alpha)";

  out.write("cones.txt", [&](std::ostream& os) {
    for(const Layout_cone& k : cones)
      os << output_vertex_index(p.input, k.vertex) << ' ' << k.curvature_over_pi << '\n';
  });
  // layout.obj and the figures only read the mesh: written side by side.
  auto write_obj = [&] { out.write("layout.obj", [&](std::ostream& os) { write_layout_obj(os, mesh, uv); }); };
  auto write_figures = [&] { write_layout_figures(p, out, edge_modulus, modulus); };
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_invoke(write_obj, write_figures);
#else
  write_obj();
  write_figures();
#endif
}

} // namespace qiso

#endif // QISO_STAGE_LAYOUT_H
