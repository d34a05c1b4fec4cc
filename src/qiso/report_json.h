// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// report.json: the serialisation of what the package's steps reported
// (`Quasiisothermic_layout_report`), with qiso's own sections (input, options, times and
// memory). Every key is documented in doc/Quasiisothermic_layout/report_json.md.

#ifndef QISO_REPORT_JSON_H
#define QISO_REPORT_JSON_H

#include "input_mesh.h"
#include "json.h"
#include "layout.h"
#include "options.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace qiso {

/// What qiso measured of its input, beside the mesh.
struct Input_description
{
  double mean_edge_length = 0;
  double bbox_diagonal = 0;
  std::size_t boundary_edges = 0;
  QL::Surface_topology topology;
};

/// The numbers of the vertices of the components' meshes in qiso's outputs. A vertex of the
/// input has, in cones.txt and report.json, its vertex in the input file (for the copies of
/// a split non-manifold vertex, the vertex they were split from), and in layout.obj its
/// position in the repaired mesh. The vertices the layouts inserted come after the input's,
/// component after component, each component's in the order of their insertion.
class Vertex_numbering
{
public:
  Vertex_numbering(const Input_mesh& input, const Component_layouts& layouts)
    : input_(input), layouts_(layouts)
  {
    for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
    {
      const Mesh& mesh = layouts.component_mesh(c);
      std::size_t own = 0;
      for(Mesh::Vertex_index v : mesh.vertices()) own += layouts.input_vertex(c, v) != Mesh::null_vertex() ? 1 : 0;
      first_inserted_.push_back(inserted_);
      input_vertices_.push_back(own);
      inserted_ += mesh.number_of_vertices() - own;
    }
  }

  /// Vertices of component `c` that are vertices of the input (the others were inserted).
  std::size_t input_vertices(std::size_t c) const { return input_vertices_[c]; }
  /// Vertices the layouts inserted, over all components.
  std::size_t inserted_vertices() const { return inserted_; }

  /// The number of vertex `v` of component `c` in cones.txt and report.json.
  std::size_t output_index(std::size_t c, Mesh::Vertex_index v) const
  {
    const Mesh::Vertex_index w = layouts_.input_vertex(c, v);
    return w != Mesh::null_vertex() ? input_.file_vertex_of_mesh_vertex[std::size_t(w)]
                                    : input_.file_vertices + inserted_index(c, v);
  }
  /// Its position among the vertices of layout.obj, from 0.
  std::size_t mesh_position(std::size_t c, Mesh::Vertex_index v) const
  {
    const Mesh::Vertex_index w = layouts_.input_vertex(c, v);
    return w != Mesh::null_vertex() ? std::size_t(w) : input_.file_vertex_of_mesh_vertex.size() + inserted_index(c, v);
  }
  /// `output_index()` of component `c`.
  std::function<std::size_t(Mesh::Vertex_index)> output_index_of(std::size_t c) const
  {
    return [this, c](Mesh::Vertex_index v) { return output_index(c, v); };
  }

private:
  // Inserted vertices come after a component's own ones in its mesh.
  std::size_t inserted_index(std::size_t c, Mesh::Vertex_index v) const
  {
    return first_inserted_[c] + (std::size_t(v) - input_vertices_[c]);
  }

  const Input_mesh& input_;
  const Component_layouts& layouts_;
  std::vector<std::size_t> first_inserted_, input_vertices_;
  std::size_t inserted_ = 0;
};

/// The number in cones.txt and report.json of a vertex of one layout's mesh.
using Output_vertex_index = std::function<std::size_t(Mesh::Vertex_index)>;

namespace internal {

inline Json input_json(const Input_mesh& input, const Input_description& d)
{
  Json in = Json::object();
  in["path"] = input.path;
  in["format"] = input.format;
  in["file_vertices"] = input.file_vertices;
  in["vertices"] = input.mesh.number_of_vertices();
  in["file_faces"] = input.file_faces;
  in["triangulated_polygons"] = input.triangulated_faces;
  in["triangles"] = input.mesh.number_of_faces();
  in["edges"] = input.mesh.number_of_edges();
  in["boundary_edges"] = d.boundary_edges;
  in["components"] = d.topology.components;
  in["boundary_loops"] = d.topology.boundary_loops;
  in["euler_characteristic"] = d.topology.euler_characteristic;
  in["genus"] = d.topology.genus;
  in["mean_edge_length"] = d.mean_edge_length;
  in["bbox_diagonal"] = d.bbox_diagonal;
  const Input_repairs& r = input.repairs;
  Json& repairs = in["repairs"];
  repairs["merged_stl_corners"] = r.merged_stl_corners;
  repairs["merged_vertices"] = r.merged_vertices;
  repairs["collapsed_faces"] = r.collapsed_faces;
  repairs["unreferenced_vertices"] = r.unreferenced_vertices;
  repairs["split_non_manifold_vertices"] = r.split_non_manifold_vertices;
  repairs["split_vertex_copies"] = r.split_vertex_copies;
  repairs["reoriented_faces"] = r.reoriented_faces;
  repairs["triangulated_polygons"] = r.triangulated_polygons;
  repairs["repaired_degenerate_faces"] = r.repaired_degenerate_faces;
  return in;
}

inline Json options_json(const Options& o)
{
  Json j = Json::object();
  j["stage"] = stage_name(o.last_stage);
  j["curvature"] = o.curvature;
  j["radius"] = o.radius > 0 ? Json(o.radius) : Json("auto");
  j["cones"] = o.cones;
  if(o.quads > 0) j["quads"] = o.quads;
  else j["spacing"] = o.spacing > 0 ? Json(o.spacing) : Json("default");
  j["border"] = o.border;
  j["incircles"] = o.incircles;
  j["threads"] = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  return j;
}

inline Json curvature_json(const Layout_report& report)
{
  const QL::Principal_curvature_report& r = report.curvature;
  Json j = Json::object();
  j["method"] = QL::method_name(r.method);
  j["vertices"] = r.vertices;
  if(r.method != QL::Principal_curvature_method::normal_cycle) j["degree"] = r.degree;
  if(r.rings > 0) j["rings"] = r.rings;
  else
  {
    j["radius"] = r.radius;
    j["min_radius"] = r.min_radius;
    j["max_radius"] = r.max_radius;
  }
  if(r.method == QL::Principal_curvature_method::adaptive_jet_fitting)
  {
    j["noise_estimate"] = r.noise_estimate;
    Json& by_degree = j["vertices_by_degree"];
    for(int d = 2; d <= 4; ++d) by_degree[std::to_string(d)] = r.vertices_by_degree[std::size_t(d)];
  }
  j["enlarged_neighbourhoods"] = r.enlarged_neighbourhoods;
  j["alpha_from"] = report.alpha_from_edge_tensors ? "normal cycle at edge midpoints" : "vertex directions";
  const QL::Curvature_line_smoothing_report& field = report.curvature_line_field;
  Json& directions = j["directions"];
  directions["defined_vertices"] = field.confidence.defined_vertices;
  directions["undefined_vertices"] = field.confidence.undefined_vertices;
  directions["defined_area_fraction"] = field.confidence.defined_area_fraction;
  directions["continuation_iterations"] = field.iterations;
  directions["free_boundary"] = report.free_boundary;
  j["mean_edge_length"] = r.mean_edge_length;
  j["seconds"] = r.seconds;
  return j;
}

inline Json boundary_json(const Layout_report& report)
{
  const QL::Boundary_angles_summary& r = report.parameterization.boundary;
  Json b = Json::object();
  b["vertices"] = r.boundary_vertices;
  b["split_slivers"] = report.split_boundary_slivers;
  b["theta_min"] = r.min_angle;
  b["theta_max"] = r.max_angle;
  b["theta_mean"] = r.mean_angle;
  b["max_deviation_from_surface_angle"] = r.max_deviation_from_surface;
  b["boundary_curvature_over_pi"] = r.boundary_curvature_over_pi;
  Json loops = Json::array();
  for(const QL::Boundary_loop_angles& loop : r.loops)
  {
    Json item = Json::array();
    item.push_back(loop.vertices);
    item.push_back(loop.boundary_curvature_over_pi);
    loops.push_back(item);
  }
  b["loops"] = loops;
  b["euler_characteristic"] = r.euler_characteristic;
  b["required_cone_curvature_over_pi"] = r.required_cone_curvature_over_pi;
  b["gauss_bonnet_residual"] = report.parameterization.gauss_bonnet.residual;
  return b;
}

inline Json cone_detection_json(const QL::Cone_detection_report<Mesh::Vertex_index>& d)
{
  const auto& found = d.detection;
  Json r = Json::object();
  r["required_curvature_over_pi"] = found.required_curvature_over_pi;
  r["total_curvature_over_pi"] = QL::total_curvature_over_pi(found.cones);
  r["gauss_bonnet_residual"] = d.gauss_bonnet_residual;
  r["field_singularities"] = found.field.singularities.size();
  r["field_total_twice_index"] = found.field.total_twice_index;
  r["field_interior_twice_index"] = found.field.interior_twice_index;
  r["cancelled"] = found.cancelled;
  r["moved_inwards"] = found.moved_inwards;
  r["relocated_to_umbilic"] = found.relocated;
  r["moved_to_higher_valence"] = found.moved_to_higher_valence;
  r["removed_to_fit_boundary"] = found.removed;
  r["added_to_fit_boundary"] = found.added;
  r["separated"] = found.separated;
  r["cancelled_pairs_on_closed_surface"] = found.cancelled_pairs;
  r["min_cone_separation"] = d.parameters.min_cone_separation;
  r["smoothing_length"] = d.parameters.smoothing_length;
  r["cancellation_radius"] = d.parameters.cancellation_radius;
  r["coarsenings"] = d.coarsenings;
  r["localisation_radius"] = d.parameters.localisation_radius;
  r["smoothing_iterations"] = found.field.smoothing_iterations;
  Json placement = Json::object();
  placement["method"] = d.placed_at_umbilics ? "umbilic" : "vertex";
  if(d.placed_at_umbilics)
  {
    placement["located_umbilics"] = found.umbilics.size();
    placement["inserted_vertices"] = d.placement.inserted.size();
    placement["face_splits"] = d.placement.face_splits;
    placement["edge_splits"] = d.placement.edge_splits;
    placement["moved_to_corner"] = d.placement.moved_to_corner;
    placement["already_at_corner"] = d.placement.already_at_corner;
    placement["kept"] = d.placement.kept;
  }
  r["placement"] = placement;
  r["seconds"] = d.seconds;
  return r;
}

inline Json cones_json(const Layout_report& report, const Output_vertex_index& vertex_index, const std::string& source)
{
  Json c = Json::object();
  c["source"] = source;
  if(report.cone_detection) c["detection"] = cone_detection_json(*report.cone_detection);
  c["count"] = report.cones.size();
  c["total_curvature_over_pi"] = report.parameterization.gauss_bonnet.cone_curvature_over_pi;
  Json list = Json::array();
  for(const auto& cone : report.cones)
  {
    Json item = Json::array();
    item.push_back(vertex_index(cone.vertex));
    item.push_back(cone.curvature_over_pi);
    list.push_back(item);
  }
  c["cones"] = list;
  return c;
}

inline Json conformal_json(const QL::Conformal_solve_report& r)
{
  Json c = Json::object();
  c["solver"] = r.solver;
  c["iterations"] = r.iterations;
  c["max_angle_error"] = r.max_angle_error;
  c["initial_max_angle_error"] = r.initial_max_angle_error;
  c["factorizations"] = r.factorizations;
  c["symbolic_analyses"] = r.symbolic_analyses;
  c["linear_solver_iterations"] = r.linear_solver_iterations;
  c["steps_with_earlier_factorization"] = r.steps_with_earlier_factorization;
  c["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  c["stopped_at_round_off"] = r.stopped_at_round_off;
  c["angle_error_bound"] = r.angle_error_bound;
  c["factorization_seconds"] = r.factorization_seconds;
  c["energy_seconds"] = r.energy_seconds;
  c["line_search_halvings"] = r.line_search_halvings;
  c["degenerate_triangles"] = r.degenerate_triangles;
  c["degenerate_triangles_without_flips"] = r.degenerate_triangles_without_flips;
  c["intrinsic_flips"] = r.intrinsic_flips;
  c["seconds"] = r.seconds;
  return c;
}

inline Json handles_json(const QL::Handle_holonomy_report& h)
{
  Json j = Json::object();
  j["genus"] = h.genus;
  j["loops"] = h.loops;
  j["cut_edges"] = h.cut_edges;
  j["loop_faces"] = h.loop_faces;
  j["residual_before"] = h.residual_before;
  j["residual_after"] = h.residual_after;
  j["field_margin"] = h.field_margin;
  j["field_winding_over_pi"] = h.field_winding_over_pi;
  j["iterations"] = h.iterations;
  j["factorizations"] = h.factorizations;
  j["flips"] = h.flips;
  j["max_deformation"] = h.max_deformation;
  j["seconds"] = h.seconds;
  return j;
}

inline Json layout_json(const QL::Parameterization_report& r)
{
  Json l = Json::object();
  l["grid_spacing"] = r.grid_spacing;
  l["grid_spacing_in_mean_edge_lengths"] = r.grid_spacing / r.mean_edge_length;
  l["cells"] = r.parameter_area;
  l["layout_scale"] = r.layout_scale;
  l["seam_edges"] = r.seam_edges;
  l["flipped_triangles"] = r.flipped_triangles;
  l["max_boundary_alignment_error"] = r.max_boundary_alignment_error;
  l["max_layout_closure_error"] = r.max_layout_closure_error;
  l["handles"] = handles_json(r.handles);
  return l;
}

inline Json seamless_json(const QL::Seamless_layout_report& s, double log_scale_refit_rms)
{
  Json r = Json::object();
  r["cut_edges"] = s.seam_edges;
  r["transitions"] = s.transitions;
  r["cones_on_half_integer_points"] = s.cones;
  r["rounded_translations"] = s.rounded_translations;
  r["max_seam_defect_before"] = s.max_seam_defect_before;
  r["max_seam_defect"] = s.max_seam_defect;
  r["max_rotation_defect_before"] = s.max_rotation_defect_before;
  r["max_cone_offset"] = s.max_cone_offset;
  r["boundary_directions_exact"] = s.boundary_directions_exact;
  r["max_boundary_direction_change"] = s.max_boundary_direction_change;
  r["max_displacement"] = s.max_displacement;
  r["mean_conformal_distortion"] = s.mean_conformal_distortion;
  r["max_conformal_distortion"] = s.max_conformal_distortion;
  r["max_rotation"] = s.max_rotation;
  r["min_scale"] = s.min_scale;
  r["max_scale"] = s.max_scale;
  r["flipped_triangles_before"] = s.flipped_triangles_before;
  r["flipped_triangles"] = s.flipped_triangles;
  r["flipped_triangles_meeting_grid_lines"] = s.flipped_triangles_meeting_grid_lines;
  r["unfolding_rounds"] = s.unfolding_rounds;
  r["untangled_vertices"] = s.untangled_vertices;
  r["log_scale_refit_rms"] = log_scale_refit_rms;
  r["seconds"] = s.seconds;
  return r;
}

inline Json modulus_json(const QL::Modulus_statistics& modulus)
{
  Json m = Json::object();
  m["mean"] = modulus.mean;
  m["max"] = modulus.max;
  m["std"] = modulus.standard_deviation;
  m["boundary_max"] = modulus.boundary_max;
  m["edges"] = modulus.edges;
  m["boundary_edges"] = modulus.boundary_edges;
  m["left_out_edges"] = modulus.left_out_edges;
  m["against"] = "estimated curvature directions (e:alpha)";
  return m;
}

inline Json remesh_json(const Layout_report& report, const Output_vertex_index& vertex_index, double input_mean_edge_length,
                        const QL::Quad_extraction_options& options)
{
  const auto& q = report.quad_extraction;
  Json r = Json::object();
  r["lifting"] = options.lifting == QL::Lifting::projective ? "projective" : "affine";
  r["vertices"] = q.vertices;
  r["edges"] = q.edges;
  r["faces"] = q.faces;
  Json& sizes = r["faces_by_sides"];
  sizes = Json::object();
  for(const auto& kv : q.faces_by_sides) sizes[std::to_string(kv.first)] = kv.second;
  r["quad_fraction"] = q.quad_fraction();
  r["trimmed_faces"] = q.trimmed_faces;
  r["interior_faces"] = q.interior_faces;
  r["interior_non_quads"] = q.interior_non_quads;
  r["grid_vertices"] = q.grid_vertices;
  r["boundary_crossings"] = q.boundary_crossings;
  r["boundary_input_vertices"] = q.boundary_input_vertices;
  r["euler_characteristic"] = report.quad_mesh_euler_characteristic;
  r["seam_edges"] = q.seam_edges;
  r["slit_segments"] = q.slit_segments;
  r["snapped_border_vertices"] = q.snapped_border_vertices;
  r["folded_triangles_inside_cells"] = q.folded_triangles_inside_cells;
  r["merged_vertices"] = q.merged_vertices;
  r["border_panels"] = options.border == QL::Border_panels::straight ? "straight" : "exact";
  r["dropped_border_vertices"] = q.dropped_border_vertices;
  r["collapsed_border_edges"] = q.collapsed_border_edges;
  r["removed_border_faces"] = q.removed_border_faces;
  r["max_border_chord_deviation"] = q.max_border_chord_deviation;
  r["max_uv_rounding"] = q.max_uv_rounding;
  r["relayouts"] = report.remesh_relayouts;
  Json cones = Json::array();
  for(const auto& c : q.cones)
  {
    Json j = Json::object();
    j["vertex"] = vertex_index(c.vertex);
    j["curvature_over_pi"] = c.curvature_over_pi;
    if(c.is_quad_mesh_vertex) j["quad_mesh_vertex_valence"] = c.valence_or_sides;
    else j["face_sides"] = c.valence_or_sides;
    j["at_border"] = c.at_border;
    cones.push_back(j);
  }
  r["cones"] = cones;
  Json& spacing = r["spacing"];
  spacing["mean_quad_edge_length"] = report.mean_quad_edge_length;
  spacing["in_mean_input_edge_lengths"] =
    input_mean_edge_length > 0 ? report.mean_quad_edge_length / input_mean_edge_length : 0.0;
  r["max_input_distance_to_quads"] = report.max_input_distance_to_quads;
  r["seconds"] = q.seconds;
  return r;
}

inline Json residual_statistics_json(const QL::Residual_statistics& s)
{
  Json j = Json::object();
  j["max"] = s.max;
  j["rms"] = s.rms;
  j["count"] = s.count;
  return j;
}

inline Json s_isothermic_residuals_json(const QL::S_isothermic_residuals& r)
{
  Json j = Json::object();
  j["planarity"] = residual_statistics_json(r.planarity);
  j["incircle"] = residual_statistics_json(r.incircle);
  j["touch"] = residual_statistics_json(r.touch);
  Json all = Json::object();
  all["planarity"] = residual_statistics_json(r.all_planarity);
  all["incircle"] = residual_statistics_json(r.all_incircle);
  all["touch"] = residual_statistics_json(r.all_touch);
  j["all_faces"] = all;
  return j;
}

inline Json s_isothermic_json(const Layout_report& layout)
{
  const QL::S_isothermic_report& report = layout.s_isothermic;
  const auto& o = report.optimization;
  Json j = Json::object();
  j["vertices"] = report.vertices;
  j["faces"] = report.faces;
  j["quads"] = report.quads;
  j["inner_quads"] = report.inner_quads;
  j["vertices_on_boundary_curve"] = report.vertices_on_boundary_curve;
  j["method"] = o.method;
  j["iterations"] = o.iterations;
  j["factorizations"] = o.factorizations;
  j["evaluations"] = o.evaluations;
  j["converged"] = o.converged;
  j["stop_reason"] = o.stop_reason;
  j["residuals_before"] = s_isothermic_residuals_json(report.before);
  j["residuals_after"] = s_isothermic_residuals_json(report.after);
  j["distances_relative_to"] = "bounding-box diagonal of the input";
  j["max_distance_to_input_before"] = report.max_distance_before;
  j["max_distance_to_input"] = report.max_distance_after;
  j["max_displacement"] = report.max_displacement;
  j["incircles"] = layout.incircles;
  j["faces_without_incircle"] = report.faces - layout.incircles;
  j["energy_history"] = o.energy_history;
  j["s_isothermic_energy_history"] = o.constraint_energy_history;
  j["max_residual_history"] = o.max_constraint_residual_history;
  Json& terms = j["term_energy_history"];
  terms = Json::object();
  for(std::size_t t = 0; t < o.term_energy_history.size() && t < o.term_names.size(); ++t)
    terms[o.term_names[t]] = o.term_energy_history[t];
  j["seconds"] = report.seconds;
  return j;
}

} // namespace internal

/// The sections of report.json that serialise the report of one layout, each written when
/// its stage ran; `vertex_index` numbers the vertices of its mesh, `cone_source` is the
/// --cones option as given.
inline void add_layout_report(Json& j, const Layout_report& report, const Output_vertex_index& vertex_index,
                              const Input_description& description, const QL::Quasiisothermic_layout_options& options,
                              const std::string& cone_source)
{
  using QL::Pipeline_stage;
  if(report.ran(Pipeline_stage::curvature)) j["curvature"] = internal::curvature_json(report);
  if(report.ran(Pipeline_stage::layout))
  {
    j["boundary"] = internal::boundary_json(report);
    j["cones"] = internal::cones_json(report, vertex_index, cone_source);
    j["conformal"] = internal::conformal_json(report.parameterization.conformal);
    j["layout"] = internal::layout_json(report.parameterization);
    if(report.seamless) j["seamless"] = internal::seamless_json(*report.seamless, report.log_scale_refit_rms);
    j["modulus"] = internal::modulus_json(report.modulus);
  }
  if(report.ran(Pipeline_stage::remesh))
    j["remesh"] = internal::remesh_json(report, vertex_index, description.mean_edge_length, options.quad_extraction);
  if(report.ran(Pipeline_stage::optimize)) j["s_isothermic"] = internal::s_isothermic_json(report);
  Json stages = Json::array();
  for(Pipeline_stage s : report.stages_run) stages.push_back(QL::stage_name(s));
  j["stages_run"] = stages;
}

namespace internal {

// ---- several components: the top level gathers the components' sections ------------------
// The rules are those of report_json.md, "Several components".

inline bool contains(const std::string& text, const char* word) { return text.find(word) != std::string::npos; }

// Whether the key's values add up over the components: counts, times and the totals of
// Gauss-Bonnet. Intensive figures (means, scales, parameters) do not.
inline bool is_summed(const std::string& key, const Json& value)
{
  if(value.kind() == Json::Kind::integer) return key != "degree" && key != "rings";
  const bool time = key == "seconds" || (key.size() > 8 && key.compare(key.size() - 8, 8, "_seconds") == 0);
  return time || key == "cells" ||
         key == "gauss_bonnet_residual" || contains(key, "curvature_over_pi");
}

// Histories side by side, step by step: the sum (the maximum for a largest residual), a
// history that ended counting with its last value.
inline Json gather_histories(const std::string& key, const std::vector<const Json*>& values)
{
  std::size_t length = 0;
  for(const Json* v : values) length = std::max(length, v->size());
  std::vector<double> gathered(length, 0.0);
  const bool largest = contains(key, "max");
  for(std::size_t i = 0; i < length; ++i)
    for(const Json* v : values)
    {
      if(v->size() == 0) continue;
      const double x = v->items()[std::min(i, v->size() - 1)].number();
      gathered[i] = largest ? std::max(gathered[i], x) : gathered[i] + x;
    }
  return Json(gathered);
}

inline Json gather_numbers(const std::string& key, const std::vector<const Json*>& values)
{
  const bool integers =
    std::all_of(values.begin(), values.end(), [](const Json* v) { return v->kind() == Json::Kind::integer; });
  const bool largest = contains(key, "max"), smallest = !largest && contains(key, "min");
  double x = values[0]->number();
  long long n = values[0]->integer();
  for(std::size_t i = 1; i < values.size(); ++i)
  {
    const double y = values[i]->number();
    const long long m = values[i]->integer();
    x = largest ? std::max(x, y) : smallest ? std::min(x, y) : x + y;
    n = largest ? std::max(n, m) : smallest ? std::min(n, m) : n + m;
  }
  return integers ? Json(n) : Json(x);
}

inline std::optional<Json> gather(const std::string& path, const std::vector<const Json*>& values);

// The members of objects, key by key over the components that have the key; a root mean
// square with its count combines as one.
inline std::optional<Json> gather_objects(const std::string& path, const std::vector<const Json*>& values)
{
  Json j = Json::object();
  std::vector<std::string> keys;
  for(const Json* v : values)
    for(const auto& member : v->members())
      if(std::find(keys.begin(), keys.end(), member.first) == keys.end()) keys.push_back(member.first);
  for(const std::string& key : keys)
  {
    std::vector<const Json*> those;
    for(const Json* v : values)
      if(const Json* m = v->find(key)) those.push_back(m);
    if(std::optional<Json> g = gather(path.empty() ? key : path + "." + key, those)) j[key] = *g;
  }
  const bool root_mean_squares = std::all_of(values.begin(), values.end(), [](const Json* v) {
    return v->find("rms") && v->find("count");
  });
  if(root_mean_squares)
  {
    double squares = 0;
    for(const Json* v : values) squares += v->find("count")->number() * std::pow(v->find("rms")->number(), 2);
    const double count = j.find("count")->number();
    j["rms"] = count > 0 ? std::sqrt(squares / count) : 0.0;
  }
  if(j.size() == 0) return std::nullopt;
  return j;
}

/// One key of the components' sections at the top level, by the rule of its kind; nothing
/// when it has no meaningful value for the whole mesh.
inline std::optional<Json> gather(const std::string& path, const std::vector<const Json*>& values)
{
  const std::string key = path.substr(path.rfind('.') + 1);
  const Json::Kind kind = values[0]->kind();
  const bool same_kind =
    std::all_of(values.begin(), values.end(), [&](const Json* v) { return v->kind() == kind; });
  const bool numbers = std::all_of(values.begin(), values.end(), [](const Json* v) {
    return v->kind() == Json::Kind::integer || v->kind() == Json::Kind::number;
  });
  if(numbers && (contains(key, "max") || contains(key, "min") || is_summed(key, *values[0])))
    return gather_numbers(key, values);
  if(same_kind && kind == Json::Kind::object) return gather_objects(path, values);
  if(same_kind && kind == Json::Kind::array)
  {
    if(contains(path, "history")) return gather_histories(key, values);
    Json all = Json::array();
    for(const Json* v : values)
      for(const Json& item : v->items()) all.push_back(item);
    return all;
  }
  if(same_kind && kind == Json::Kind::boolean)
    return Json(std::all_of(values.begin(), values.end(), [](const Json* v) { return v->boolean(); }));
  if(std::all_of(values.begin(), values.end(), [&](const Json* v) { return *v == *values[0]; })) return *values[0];
  return std::nullopt;
}

// What report.json says of component `c` beside the sections of its layout.
inline Json component_json(const Component_layouts& layouts, std::size_t c, const Vertex_numbering& numbering)
{
  Json j = Json::object();
  const QL::Surface_topology& t = layouts.topology(c);
  j["vertices"] = numbering.input_vertices(c);
  j["triangles"] = layouts.number_of_faces(c);
  j["boundary_loops"] = t.boundary_loops;
  j["euler_characteristic"] = t.euler_characteristic;
  return j;
}

} // namespace internal

/// The sections of report.json that serialise the layouts: with one component, those of its
/// layout; with several, the `components` array of each one's, and at the top level what
/// they make together (report_json.md, "Several components").
inline void add_layouts_report(Json& j, const Component_layouts& layouts, const Vertex_numbering& numbering,
                               const Input_description& description, const QL::Quasiisothermic_layout_options& options,
                               const std::string& cone_source)
{
  const std::size_t n = layouts.number_of_components();
  if(n == 1)
  {
    add_layout_report(j, layouts.report(0), numbering.output_index_of(0), description, options, cone_source);
    return;
  }
  Json components = Json::array();
  for(std::size_t c = 0; c < n; ++c)
  {
    Json one = internal::component_json(layouts, c, numbering);
    add_layout_report(one, layouts.report(c), numbering.output_index_of(c), description, options, cone_source);
    for(QL::Pipeline_stage s : layouts.report(c).stages_run) one["seconds"][QL::stage_name(s)] = layouts.report(c).seconds(s);
    for(const std::string& w : layouts.report(c).warnings) one["warnings"].push_back(w);
    components.push_back(one);
  }
  for(const char* section : {"curvature", "boundary", "cones", "conformal", "layout", "seamless", "modulus", "remesh",
                             "s_isothermic"})
  {
    std::vector<const Json*> values;
    for(const Json& one : components.items())
      if(const Json* v = one.find(section)) values.push_back(v);
    if(values.empty()) continue;
    if(std::optional<Json> g = internal::gather(section, values)) j[section] = *g;
  }
  if(j.find("modulus")) j["modulus"] = internal::modulus_json(combined_modulus(layouts));
  j["stages_run"] = *components.items()[0].find("stages_run");
  j["components"] = components;
}

} // namespace qiso

#endif // QISO_REPORT_JSON_H
