// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The pictures qiso writes into OUTDIR: layout.svg and modulus.svg of the layout stage,
// s_isothermic.svg and convergence.svg of the optimize stage. They gather plain data from
// the results of the package's pipeline and draw it with svg.h.

#ifndef QISO_FIGURES_H
#define QISO_FIGURES_H

#include "layout.h"
#include "output_files.h"
#include "svg.h"

#include <CGAL/boost/graph/iterator.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

namespace internal {

inline svg::Vec3 to_vec3(const Point_3& p) { return svg::Vec3(p.x(), p.y(), p.z()); }
inline svg::Vec2 to_vec2(const Kernel::Point_2& p) { return svg::Vec2(p.x(), p.y()); }

inline std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

inline std::string format(const char* pattern, double x)
{
  char s[64];
  std::snprintf(s, sizeof s, pattern, x);
  return s;
}

/// The default view of the input surface, shared by the modulus and the panels figures.
inline svg::View input_view(const Mesh& mesh)
{
  std::vector<std::vector<svg::Vec3>> faces;
  std::vector<svg::Vec3> points, boundary;
  for(Mesh::Face_index f : mesh.faces())
  {
    std::vector<svg::Vec3> polygon;
    for(Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) polygon.push_back(to_vec3(mesh.point(v)));
    faces.push_back(std::move(polygon));
  }
  for(Mesh::Vertex_index v : mesh.vertices())
  {
    points.push_back(to_vec3(mesh.point(v)));
    if(mesh.is_border(v, false)) boundary.push_back(points.back());
  }
  return svg::default_view(faces, points, boundary);
}

} // namespace internal

namespace internal {

/// The parameter domain of one layout as layout.svg draws it, with the areas its subtitle
/// tells: in grid units and on the surface.
struct Layout_drawing
{
  svg::Layout_figure figure;
  double uv_area = 0, surface_area = 0;
  std::size_t flipped = 0;
};

inline Layout_drawing draw_layout(const Layout& result)
{
  const Mesh& mesh = result.mesh();
  const auto uv_map = result.uv();
  const auto seam_map = result.seams();
  auto uv = [&](Mesh::Halfedge_index h) { return get(uv_map, h); };
  auto is_cut = [&](Mesh::Edge_index e) { return mesh.is_border(e) || get(seam_map, e); };
  std::vector<char> handle_cut(mesh.number_of_edges() + mesh.number_of_removed_edges(), 0);
  for(std::size_t e : result.report().parameterization.handles.cut_edge_indices)
    if(e < handle_cut.size()) handle_cut[e] = 1;
  Layout_drawing drawing;
  svg::Layout_figure& layout = drawing.figure;
  for(Mesh::Face_index f : mesh.faces())
  {
    const Mesh::Halfedge_index h0 = mesh.halfedge(f), h1 = mesh.next(h0), h2 = mesh.next(h1);
    const std::array<svg::Vec2, 3> t{to_vec2(uv(h0)), to_vec2(uv(h1)), to_vec2(uv(h2))};
    const double a = 0.5 * ((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
    drawing.uv_area += std::abs(a);
    drawing.surface_area += std::sqrt(CGAL::squared_area(mesh.point(mesh.target(h0)), mesh.point(mesh.target(h1)),
                                                         mesh.point(mesh.target(h2))));
    layout.triangles.push_back(t);
    layout.flipped.push_back(!(a > 0));
    drawing.flipped += a > 0 ? 0 : 1;
  }
  for(Mesh::Edge_index e : mesh.edges())
  {
    if(!is_cut(e)) continue;
    for(Mesh::Halfedge_index h : {mesh.halfedge(e), mesh.opposite(mesh.halfedge(e))})
    {
      if(mesh.is_border(h)) continue;
      const std::array<svg::Vec2, 2> segment{to_vec2(uv(mesh.prev(h))), to_vec2(uv(h))};
      (mesh.is_border(e) ? layout.boundary : handle_cut[std::size_t(e)] ? layout.handle_seams : layout.seams).push_back(segment);
    }
  }
  // The loops around the cut disk: from a cut halfedge, the next one turns around its target.
  std::vector<char> visited(mesh.number_of_halfedges() + mesh.number_of_removed_halfedges(), 0);
  for(Mesh::Halfedge_index h0 : mesh.halfedges())
  {
    if(mesh.is_border(h0) || !is_cut(mesh.edge(h0)) || visited[std::size_t(h0)]) continue;
    std::vector<svg::Vec2> loop;
    Mesh::Halfedge_index h = h0;
    while(!visited[std::size_t(h)])
    {
      visited[std::size_t(h)] = 1;
      loop.push_back(to_vec2(uv(h)));
      Mesh::Halfedge_index g = mesh.next(h);
      std::size_t guard = 0;
      while(!is_cut(mesh.edge(g)) && guard++ < mesh.number_of_halfedges()) g = mesh.next(mesh.opposite(g));
      h = g;
    }
    layout.domain.push_back(std::move(loop));
  }
  for(const auto& cone : result.cones())
  {
    std::vector<svg::Vec2> copies;
    for(Mesh::Halfedge_index h : halfedges_around_target(mesh.halfedge(cone.vertex), mesh))
    {
      if(mesh.is_border(h)) continue;
      const svg::Vec2 q = to_vec2(uv(h));
      bool known = false;
      for(const svg::Vec2& c : copies) known = known || (c - q).norm() < 1e-6 * std::max(1.0, q.norm());
      if(!known) copies.push_back(q);
    }
    for(const svg::Vec2& q : copies) layout.cones.emplace_back(q, cone.curvature_over_pi);
  }
  return drawing;
}

/// The bounding box of a drawing's triangles.
inline std::pair<svg::Vec2, svg::Vec2> bounds(const svg::Layout_figure& figure)
{
  svg::Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for(const auto& t : figure.triangles)
    for(const svg::Vec2& p : t) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return {lo, hi};
}

/// Adds `part`, moved by `shift`, to `figure`.
inline void add_moved(svg::Layout_figure& figure, const svg::Layout_figure& part, const svg::Vec2& shift)
{
  for(auto t : part.triangles)
  {
    for(svg::Vec2& p : t) p += shift;
    figure.triangles.push_back(t);
  }
  figure.flipped.insert(figure.flipped.end(), part.flipped.begin(), part.flipped.end());
  for(auto loop : part.domain)
  {
    for(svg::Vec2& p : loop) p += shift;
    figure.domain.push_back(std::move(loop));
  }
  for(auto [from, to] : {std::make_pair(&part.boundary, &figure.boundary), std::make_pair(&part.seams, &figure.seams),
                         std::make_pair(&part.handle_seams, &figure.handle_seams)})
    for(auto s : *from)
    {
      for(svg::Vec2& p : s) p += shift;
      to->push_back(s);
    }
  for(const auto& [q, k] : part.cones) figure.cones.emplace_back(q + shift, k);
}

/// The components' domains in rows of about the square root of their number, moved by whole
/// grid units so that the grid lines stay at the integers, two units apart.
inline Layout_drawing draw_layouts(const Component_layouts& layouts)
{
  const std::size_t n = layouts.number_of_components();
  if(n == 1) return draw_layout(layouts.layout(0));
  const std::size_t per_row = std::size_t(std::ceil(std::sqrt(double(n))));
  Layout_drawing all;
  double u = 0, v = 0, row_height = 0;
  for(std::size_t c = 0; c < n; ++c)
  {
    if(c > 0 && c % per_row == 0)
    {
      u = 0;
      v -= row_height + 2;
      row_height = 0;
    }
    const Layout_drawing part = draw_layout(layouts.layout(c));
    const auto [lo, hi] = bounds(part.figure);
    const svg::Vec2 shift(std::ceil(u) - std::floor(lo.x()), std::floor(v) - std::ceil(hi.y()));
    add_moved(all.figure, part.figure, shift);
    u = hi.x() + shift.x() + 2;
    row_height = std::max(row_height, hi.y() - lo.y());
    all.uv_area += part.uv_area;
    all.surface_area += part.surface_area;
    all.flipped += part.flipped;
  }
  return all;
}

/// The modulus figure of one layout, without its view and titles.
inline void add_modulus_drawing(svg::Modulus_figure& modulus, const Layout& result)
{
  const Mesh& mesh = result.mesh();
  const auto modulus_map = result.modulus();
  std::vector<long> face_position(mesh.number_of_faces() + mesh.number_of_removed_faces(), -1);
  for(Mesh::Face_index f : mesh.faces())
  {
    face_position[std::size_t(f)] = long(modulus.faces.size());
    std::vector<svg::Vec3> polygon;
    for(Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) polygon.push_back(to_vec3(mesh.point(v)));
    modulus.faces.push_back(std::move(polygon));
  }
  for(Mesh::Edge_index e : mesh.edges())
  {
    modulus.modulus.push_back(get(modulus_map, e));
    modulus.edges.push_back({to_vec3(mesh.point(mesh.vertex(e, 0))), to_vec3(mesh.point(mesh.vertex(e, 1)))});
    modulus.boundary_edge.push_back(mesh.is_border(e));
    std::array<long, 2> sides{-1, -1};
    for(int k = 0; k < 2; ++k)
    {
      const Mesh::Halfedge_index h = mesh.halfedge(e, unsigned(k));
      if(!mesh.is_border(h)) sides[std::size_t(k)] = face_position[std::size_t(mesh.face(h))];
    }
    modulus.edge_faces.push_back(sides);
  }
  std::vector<char> on_loop(mesh.number_of_halfedges() + mesh.number_of_removed_halfedges(), 0);
  for(Mesh::Halfedge_index h0 : mesh.halfedges())
  {
    if(!mesh.is_border(h0) || on_loop[std::size_t(h0)]) continue;
    std::vector<svg::Vec3> loop;
    for(Mesh::Halfedge_index h : halfedges_around_face(h0, mesh))
    {
      on_loop[std::size_t(h)] = 1;
      loop.push_back(to_vec3(mesh.point(mesh.target(h))));
    }
    modulus.boundary_loops.push_back(std::move(loop));
  }
}

inline std::string components_note(const Component_layouts& layouts)
{
  const std::size_t n = layouts.number_of_components();
  return n == 1 ? std::string() : " (" + std::to_string(n) + " components)";
}

} // namespace internal

/// Writes layout.svg (the parameter domain with the integer grid, the faint triangles, the
/// boundary, the cuts and the cones; the components' domains side by side) and modulus.svg
/// (the histogram of the modulus Q and Q per edge on the mesh) of the layout stage's
/// results; `input_mesh` gives the view, `mean_edge_length` is the input's.
inline void write_layout_figures(Output_files& out, const Component_layouts& layouts, const Mesh& input_mesh,
                                 const std::string& input_path, double mean_edge_length)
{
  const std::string name = internal::file_name(input_path) + internal::components_note(layouts);
  std::size_t triangles = 0, cones = 0;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
  {
    triangles += layouts.component_mesh(c).number_of_faces();
    cones += layouts.layout(c).cones().size();
  }

  internal::Layout_drawing drawing = internal::draw_layouts(layouts);
  svg::Layout_figure& layout = drawing.figure;
  const double spacing = drawing.uv_area > 0 ? std::sqrt(drawing.surface_area / drawing.uv_area) : 0;
  layout.title = "Parameter domain of " + name;
  layout.subtitle = std::to_string(triangles) + " triangles, " + std::to_string(cones) +
                    (cones == 1 ? " cone, " : " cones, ") + internal::format("%.0f", drawing.uv_area) +
                    " grid cells of side " + internal::format("%.4g", spacing) + " (" +
                    internal::format("%.3g", mean_edge_length > 0 ? spacing / mean_edge_length : 0) +
                    " mean edge lengths)" +
                    (drawing.flipped ? ", " + std::to_string(drawing.flipped) + " flipped triangles" : "");
  out.write("layout.svg", [&](std::ostream& os) { svg::write_layout_svg(os, layout); });

  svg::Modulus_figure modulus;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c) internal::add_modulus_drawing(modulus, layouts.layout(c));
  const QL::Modulus_statistics stats = combined_modulus(layouts);
  modulus.view = internal::input_view(input_mesh);
  modulus.mean = stats.mean;
  modulus.max = stats.max;
  modulus.stddev = stats.standard_deviation;
  modulus.title = "Quasiisothermic modulus Q of " + name;
  modulus.subtitle = "angle between each edge's image and the image of the curvature lines (paper eq. 2): mean " +
                     internal::format("%.4f", stats.mean) + " rad, max " + internal::format("%.3f", stats.max) +
                     " rad, \u03c3 " + internal::format("%.4f", stats.standard_deviation) + " rad";
  out.write("modulus.svg", [&](std::ostream& os) { svg::write_modulus_svg(os, modulus); });
}

/// Writes s_isothermic.svg (the optimised panels, shaded, with their incircles) and
/// convergence.svg (the energies per iteration; of each component when there are several)
/// of the optimize stage's results.
inline void write_optimize_figures(Output_files& out, const Component_layouts& layouts, const Mesh& input_mesh,
                                   const std::string& input_path)
{
  const Mesh& m = layouts.s_isothermic_mesh();
  const auto& incircles = layouts.incircles();
  const std::string name = internal::file_name(input_path) + internal::components_note(layouts);
  const std::size_t n = layouts.number_of_components();

  svg::Panels_figure panels;
  std::vector<std::size_t> position(m.number_of_faces() + m.number_of_removed_faces(), 0);
  for(Mesh::Face_index f : m.faces())
  {
    position[std::size_t(f)] = panels.faces.size();
    std::vector<svg::Vec3> polygon;
    for(Mesh::Vertex_index v : vertices_around_face(m.halfedge(f), m)) polygon.push_back(internal::to_vec3(m.point(v)));
    panels.faces.push_back(std::move(polygon));
  }
  for(const auto& [f, c] : incircles)
    panels.circles.push_back({position[std::size_t(f)], internal::to_vec3(c.center),
                              svg::Vec3(c.normal.x(), c.normal.y(), c.normal.z()), c.radius});
  panels.view = internal::input_view(input_mesh);
  panels.title = "S-isothermic mesh of " + name;
  auto worst = [](const QL::S_isothermic_residuals& r) {
    return std::max({r.planarity.max, r.incircle.max, r.touch.max});
  };
  std::size_t faces = 0, quads = 0;
  double before = 0, after = 0, distance = 0;
  for(std::size_t c = 0; c < n; ++c)
  {
    const QL::S_isothermic_report& report = layouts.report(c).s_isothermic;
    faces += report.faces;
    quads += report.quads;
    before = std::max(before, worst(report.before));
    after = std::max(after, worst(report.after));
    distance = std::max(distance, report.max_distance_after);
  }
  panels.subtitle = std::to_string(faces) + " panels (" + std::to_string(quads) + " quads), " +
                    std::to_string(incircles.size()) + " with an incircle; largest residual on inner quads " +
                    internal::format("%.1e", before) + " \u2192 " + internal::format("%.1e", after) +
                    "; distance to the input " + internal::format("%.1e", distance) + " of the diagonal";
  out.write("s_isothermic.svg", [&](std::ostream& os) { svg::write_panels_svg(os, panels); });

  svg::Convergence_figure convergence;
  if(n == 1)
  {
    const auto& o = layouts.report(0).s_isothermic.optimization;
    convergence.series.push_back({"E_S = planarity + incircle + touch", o.constraint_energy_history, true, false, ""});
    convergence.series.push_back({"E, with the fading soft terms", o.energy_history, false, true, ""});
    for(std::size_t t = 0; t < o.term_energy_history.size(); ++t)
      convergence.series.push_back({t < o.term_names.size() ? o.term_names[t] : "term " + std::to_string(t),
                                    o.term_energy_history[t], false, false, t == 0 ? "each term, unweighted:" : ""});
    convergence.title = "S-isothermic optimisation of " + name + ": energy per iteration";
    convergence.subtitle = o.method + ", " + std::to_string(o.iterations) + " iterations, " + o.stop_reason + ", " +
                           internal::format("%.2f", o.seconds) + " s";
  }
  else
  {
    std::size_t iterations = 0;
    double seconds = 0;
    for(std::size_t c = 0; c < n; ++c)
    {
      const auto& o = layouts.report(c).s_isothermic.optimization;
      convergence.series.push_back({"component " + std::to_string(c + 1), o.constraint_energy_history, c == 0, false,
                                    c == 0 ? "E_S = planarity + incircle + touch of" : ""});
      iterations += o.iterations;
      seconds += o.seconds;
    }
    convergence.title = "S-isothermic optimisation of " + name + ": energy per iteration";
    convergence.subtitle = layouts.report(0).s_isothermic.optimization.method + ", " + std::to_string(iterations) +
                           " iterations over the components, " + internal::format("%.2f", seconds) + " s";
  }
  out.write("convergence.svg", [&](std::ostream& os) { svg::write_convergence_svg(os, convergence); });
}

} // namespace qiso

#endif // QISO_FIGURES_H
