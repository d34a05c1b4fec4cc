// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The optimize stage of qiso: the quad mesh of the remesh stage becomes S-isothermic
// (planar quads, incircles, touching incircles) close to the input surface. Writes
// s_isothermic.obj, incircles.csv and the report section "s_isothermic".

#ifndef QISO_STAGE_OPTIMIZE_H
#define QISO_STAGE_OPTIMIZE_H

#include "figures.h"
#include "pipeline.h"
#include "text_output.h"

#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

namespace qiso {

namespace internal {

inline Json residual_statistics_json(const CGAL::Quasiisothermic_layout::Residual_statistics& s)
{
  Json j = Json::object();
  j["max"] = s.max;
  j["rms"] = s.rms;
  j["count"] = s.count;
  return j;
}

/// Residuals on inner quads (quads with no border edge), relative to the local mean edge
/// length, as the issue of the S-isothermic conditions measures them.
inline Json s_isothermic_residuals_json(const CGAL::Quasiisothermic_layout::S_isothermic_residuals& r)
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

} // namespace internal

/// Runs the S-isothermic optimisation on p.quads with p.input.mesh as the reference
/// surface; the result goes to p.s_isothermic.
inline void run_optimize_stage(Pipeline& p, Output_files& out)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  if(p.quads.number_of_faces() == 0)
    throw std::runtime_error("the optimize stage needs the quad mesh of the remesh stage, and there is none");
  p.s_isothermic = p.quads;
  p.s_isothermic.collect_garbage();

  QL::S_isothermic_options options;
  options.incircle_faces = p.options.incircles == "all" ? QL::Incircle_faces::all : QL::Incircle_faces::inner;
  const QL::S_isothermic_report report = QL::optimize_s_isothermic(p.s_isothermic, p.input.mesh, options);
  const auto incircles = QL::compute_incircles(p.s_isothermic, options.incircle_tolerance);

  out.write("s_isothermic.obj",
            [&](std::ostream& os) { write_polygon_mesh_obj(os, p.s_isothermic, "S-isothermic mesh written by qiso"); });
  out.write("incircles.csv", [&](std::ostream& os) {
    Text_writer csv(os);
    csv << "face,cx,cy,cz,nx,ny,nz,r\n";
    for(const auto& [f, c] : incircles)
      csv << std::size_t(f) << ',' << c.center.x() << ',' << c.center.y() << ',' << c.center.z() << ',' << c.normal.x()
          << ',' << c.normal.y() << ',' << c.normal.z() << ',' << c.radius << '\n';
  });

  Json& j = p.report["s_isothermic"];
  j["vertices"] = report.vertices;
  j["faces"] = report.faces;
  j["quads"] = report.quads;
  j["inner_quads"] = report.inner_quads;
  j["vertices_on_boundary_curve"] = report.vertices_on_boundary_curve;
  j["method"] = report.optimization.method;
  j["iterations"] = report.optimization.iterations;
  j["factorizations"] = report.optimization.factorizations;
  j["evaluations"] = report.optimization.evaluations;
  j["converged"] = report.optimization.converged;
  j["stop_reason"] = report.optimization.stop_reason;
  j["residuals_before"] = internal::s_isothermic_residuals_json(report.before);
  j["residuals_after"] = internal::s_isothermic_residuals_json(report.after);
  j["distances_relative_to"] = "bounding-box diagonal of the input";
  j["max_distance_to_input_before"] = report.max_distance_before;
  j["max_distance_to_input"] = report.max_distance_after;
  j["max_displacement"] = report.max_displacement;
  j["incircles"] = incircles.size();
  j["faces_without_incircle"] = report.faces - incircles.size();
  j["energy_history"] = report.optimization.energy_history;
  j["s_isothermic_energy_history"] = report.optimization.constraint_energy_history;
  j["max_residual_history"] = report.optimization.max_constraint_residual_history;
  j["seconds"] = report.seconds;
  write_optimize_figures(p, out, report, incircles);

  // A quad mesh far from a curvature-line net cannot become S-isothermic near the input
  // (on CGAL's scanned meshes, for instance): say so, since the files alone do not show it.
  const double worst = std::max({report.after.planarity.max, report.after.incircle.max, report.after.touch.max});
  if(!report.optimization.converged && (worst > 1e-4 || report.max_distance_after > 0.05))
  {
    char text[320];
    std::snprintf(text, sizeof text,
                  "the S-isothermic optimisation stopped (%s) with inner-quad residuals up to %.1e, the mesh up to "
                  "%.2g bounding-box diagonals off the input: it found no S-isothermic mesh near the surface",
                  report.optimization.stop_reason.c_str(), worst, report.max_distance_after);
    p.warnings.push_back(text);
  }
}

} // namespace qiso

#endif // QISO_STAGE_OPTIMIZE_H
