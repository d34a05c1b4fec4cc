// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The remesh stage of qiso: the quad mesh along the integer grid lines of the layout,
// lying on the input surface, written as quads.obj.
//
// Reads from the input mesh the layout stage's maps "h:uv" (Kernel::Point_2, the corner of
// target(h) in face(h), in grid units), "v:log_scale" (double, the conformal log scale
// factors, for the projective lifting; affine lifting without it) and "e:seam" (bool),
// and p.cones. The seams and cones are checked against the layout itself: an edge whose
// two sides differ must be a seam, and the vertices where the charts turn must be the cones.

#ifndef QISO_STAGE_REMESH_H
#define QISO_STAGE_REMESH_H

#include "pipeline.h"
#include "text_output.h"

#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

inline void run_remesh_stage(Pipeline& p, Output_files& out)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  Mesh& mesh = p.input.mesh;
  const auto uv = mesh.property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv");
  if(!uv.second) throw std::runtime_error("the remesh stage needs the layout ('h:uv' is missing); run the layout stage first");
  const auto log_scale = mesh.property_map<Mesh::Vertex_index, double>("v:log_scale");
  const auto seam = mesh.property_map<Mesh::Edge_index, bool>("e:seam");

  // An edge not marked as a seam must have the same corners on both sides.
  if(seam.second)
    for(Mesh::Edge_index e : mesh.edges())
    {
      if(mesh.is_border(e) || seam.first[e]) continue;
      const Mesh::Halfedge_index h = mesh.halfedge(e), o = mesh.opposite(h);
      const Kernel::Point_2 a[2] = {uv.first[h], uv.first[mesh.prev(h)]};
      const Kernel::Point_2 b[2] = {uv.first[mesh.prev(o)], uv.first[o]};
      for(int i = 0; i < 2; ++i)
      {
        const double scale = std::max({1.0, std::abs(a[i].x()), std::abs(a[i].y())});
        if(std::max(std::abs(a[i].x() - b[i].x()), std::abs(a[i].y() - b[i].y())) > 1e-6 * scale)
          throw std::runtime_error("edge " + std::to_string(std::size_t(e)) +
                                   " is not marked as a seam ('e:seam') but its two sides have different uv");
      }
    }

  QL::Quad_extraction_options options;
  options.border = p.options.border == "exact" ? QL::Border_panels::exact : QL::Border_panels::straight;
  p.quads.clear();
  const auto report = log_scale.second ? QL::extract_quad_mesh(mesh, uv.first, log_scale.first, p.quads, options)
                                       : QL::extract_quad_mesh(mesh, uv.first, p.quads, options);

  // The cones of the layout must be the pipeline's.
  for(const auto& c : report.cones)
  {
    const auto it = std::find_if(p.cones.begin(), p.cones.end(), [&](const auto& k) { return k.vertex == c.vertex; });
    if(it == p.cones.end())
      throw std::runtime_error("the layout turns its charts around vertex " + std::to_string(std::size_t(c.vertex)) +
                               ", which is not one of the cones");
    if(double(it->curvature_over_pi) != c.curvature_over_pi)
      throw std::runtime_error("the cone at vertex " + std::to_string(std::size_t(c.vertex)) + " has curvature " +
                               std::to_string(it->curvature_over_pi) + " pi, but the layout has " +
                               std::to_string(c.curvature_over_pi) + " pi there");
  }
  for(const auto& k : p.cones)
    if(std::none_of(report.cones.begin(), report.cones.end(), [&](const auto& c) { return c.vertex == k.vertex; }))
      throw std::runtime_error("the cone at vertex " + std::to_string(std::size_t(k.vertex)) +
                               " is not a cone of the layout (its charts do not turn around it)");

  // Spacing: the mean length of the edges of whole cells.
  std::vector<char> trimmed(p.quads.number_of_faces() + p.quads.number_of_removed_faces(), 0);
  for(Mesh::Face_index f : p.quads.faces())
    for(Mesh::Halfedge_index h : halfedges_around_face(p.quads.halfedge(f), p.quads))
      if(p.quads.is_border(p.quads.opposite(h))) trimmed[std::size_t(f)] = 1;
  double length = 0;
  std::size_t count = 0;
  for(Mesh::Edge_index e : p.quads.edges())
  {
    if(p.quads.is_border(e)) continue;
    const Mesh::Halfedge_index h = p.quads.halfedge(e);
    if(trimmed[std::size_t(p.quads.face(h))] || trimmed[std::size_t(p.quads.face(p.quads.opposite(h)))]) continue;
    length += std::sqrt(CGAL::squared_distance(p.quads.point(p.quads.source(h)), p.quads.point(p.quads.target(h))));
    ++count;
  }
  const double mean_quad_edge = count ? length / double(count) : 0.0;

  Json& r = p.report["remesh"];
  r["lifting"] = log_scale.second ? "projective" : "affine";
  r["vertices"] = report.vertices;
  r["edges"] = report.edges;
  r["faces"] = report.faces;
  Json& sizes = r["faces_by_sides"];
  sizes = Json::object();
  for(const auto& kv : report.faces_by_sides) sizes[std::to_string(kv.first)] = kv.second;
  r["quad_fraction"] = report.quad_fraction();
  r["trimmed_faces"] = report.trimmed_faces;
  r["interior_faces"] = report.interior_faces;
  r["interior_non_quads"] = report.interior_non_quads;
  r["grid_vertices"] = report.grid_vertices;
  r["boundary_crossings"] = report.boundary_crossings;
  r["boundary_input_vertices"] = report.boundary_input_vertices;
  r["euler_characteristic"] = long(report.vertices) - long(report.edges) + long(report.faces);
  r["seam_edges"] = report.seam_edges;
  r["slit_segments"] = report.slit_segments;
  r["snapped_border_vertices"] = report.snapped_border_vertices;
  r["merged_vertices"] = report.merged_vertices;
  r["border_panels"] = options.border == QL::Border_panels::straight ? "straight" : "exact";
  r["dropped_border_vertices"] = report.dropped_border_vertices;
  r["collapsed_border_edges"] = report.collapsed_border_edges;
  r["removed_border_faces"] = report.removed_border_faces;
  r["max_border_chord_deviation"] = report.max_border_chord_deviation;
  r["max_uv_rounding"] = report.max_uv_rounding;
  Json cones = Json::array();
  for(const auto& c : report.cones)
  {
    Json j = Json::object();
    j["vertex"] = output_vertex_index(p.input, c.vertex); // in file order, as in cones.txt
    j["curvature_over_pi"] = c.curvature_over_pi;
    if(c.is_quad_mesh_vertex) j["quad_mesh_vertex_valence"] = c.valence_or_sides;
    else j["face_sides"] = c.valence_or_sides;
    j["at_border"] = c.at_border;
    cones.push_back(j);
  }
  r["cones"] = cones;
  Json& spacing = r["spacing"];
  spacing["mean_quad_edge_length"] = mean_quad_edge;
  spacing["in_mean_input_edge_lengths"] = p.mean_edge_length > 0 ? mean_quad_edge / p.mean_edge_length : 0.0;
  r["seconds"] = report.seconds;

  out.write("quads.obj", [&](std::ostream& os) { write_polygon_mesh_obj(os, p.quads, "quad mesh along the integer grid lines of the layout (qiso)"); });
}

} // namespace qiso

#endif // QISO_STAGE_REMESH_H
