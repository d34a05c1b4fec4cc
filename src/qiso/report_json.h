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
#include <string>
#include <thread>

namespace qiso {

/// What qiso measured of its input, beside the mesh.
struct Input_description
{
  double mean_edge_length = 0;
  double bbox_diagonal = 0;
  std::size_t boundary_edges = 0;
  QL::Surface_topology topology;
};

/// The number of a mesh vertex in qiso's outputs (cones.txt, report.json): its vertex in the
/// input file (for the copies of a split non-manifold vertex, the vertex they were split
/// from). The vertices the package inserted come after the file's vertices, in the order of
/// their insertion, as they come after the input's vertices in layout.obj.
inline std::size_t output_vertex_index(const Input_mesh& input, Mesh::Vertex_index v)
{
  const std::size_t i = std::size_t(v), read = input.file_vertex_of_mesh_vertex.size();
  return i < read ? input.file_vertex_of_mesh_vertex[i] : input.file_vertices + (i - read);
}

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

inline Json cones_json(const Layout_report& report, const Input_mesh& input, const std::string& source)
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
    item.push_back(output_vertex_index(input, cone.vertex));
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
  r["unfolding_rounds"] = s.unfolding_rounds;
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

inline Json remesh_json(const Layout_report& report, const Input_mesh& input, double input_mean_edge_length,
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
  r["merged_vertices"] = q.merged_vertices;
  r["border_panels"] = options.border == QL::Border_panels::straight ? "straight" : "exact";
  r["dropped_border_vertices"] = q.dropped_border_vertices;
  r["collapsed_border_edges"] = q.collapsed_border_edges;
  r["removed_border_faces"] = q.removed_border_faces;
  r["max_border_chord_deviation"] = q.max_border_chord_deviation;
  r["max_uv_rounding"] = q.max_uv_rounding;
  Json cones = Json::array();
  for(const auto& c : q.cones)
  {
    Json j = Json::object();
    j["vertex"] = output_vertex_index(input, c.vertex);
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

/// The sections of report.json that serialise the package's report, each written when its
/// stage ran; `cone_source` is the --cones option as given.
inline void add_layout_report(Json& j, const Layout_report& report, const Input_mesh& input,
                              const Input_description& description, const QL::Quasiisothermic_layout_options& options,
                              const std::string& cone_source)
{
  using QL::Pipeline_stage;
  if(report.ran(Pipeline_stage::curvature)) j["curvature"] = internal::curvature_json(report);
  if(report.ran(Pipeline_stage::layout))
  {
    j["boundary"] = internal::boundary_json(report);
    j["cones"] = internal::cones_json(report, input, cone_source);
    j["conformal"] = internal::conformal_json(report.parameterization.conformal);
    j["layout"] = internal::layout_json(report.parameterization);
    if(report.seamless) j["seamless"] = internal::seamless_json(*report.seamless, report.log_scale_refit_rms);
    j["modulus"] = internal::modulus_json(report.modulus);
  }
  if(report.ran(Pipeline_stage::remesh))
    j["remesh"] = internal::remesh_json(report, input, description.mean_edge_length, options.quad_extraction);
  if(report.ran(Pipeline_stage::optimize)) j["s_isothermic"] = internal::s_isothermic_json(report);
  Json stages = Json::array();
  for(Pipeline_stage s : report.stages_run) stages.push_back(QL::stage_name(s));
  j["stages_run"] = stages;
}

} // namespace qiso

#endif // QISO_REPORT_JSON_H
