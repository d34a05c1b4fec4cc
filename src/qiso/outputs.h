// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The files qiso writes from the results of the package's pipeline, each only when its
// stage ran: curvature.ply; cones.txt, layout.obj, layout.svg and modulus.svg; quads.obj;
// s_isothermic.obj, incircles.csv, s_isothermic.svg and convergence.svg.

#ifndef QISO_OUTPUTS_H
#define QISO_OUTPUTS_H

#include "figures.h"
#include "layout.h"
#include "output_files.h"
#include "report_json.h"
#include "text_output.h"

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_invoke.h>
#endif

#include <ostream>
#include <string>
#include <vector>

namespace qiso {

namespace internal {

/// curvature.ply: the input vertices in file order with kmax, kmin and dmax. Merged
/// duplicates repeat their vertex, a split vertex has the values of its first fan, and a
/// vertex of no face its position with zero curvatures and the zero direction (undefined).
inline void write_curvature_ply(std::ostream& os, const Input_mesh& input, const Component_layouts& layouts)
{
  Text_writer out(os);
  out << "ply\nformat ascii 1.0\ncomment qiso principal curvatures; dmax: unit direction of maximal curvature\n"
      << (input.unreferenced_points.empty() ? ""
                                            : "comment a vertex of no face: kmax = kmin = 0, dmax = 0 0 0 (undefined)\n")
      << "element vertex " << input.file_vertices << '\n';
  for(const char* name : {"x", "y", "z", "kmax", "kmin", "dmax_x", "dmax_y", "dmax_z"})
    out << "property double " << name << '\n';
  out << "end_header\n";
  for(std::size_t i = 0; i < input.file_vertices; ++i)
  {
    if(!input.has_mesh_vertex(i))
    {
      const Point_3& p = input.unreferenced_point(i);
      out << p.x() << ' ' << p.y() << ' ' << p.z() << " 0 0 0 0 0\n";
      continue;
    }
    const auto [c, v] = layouts.component_vertex(input.vertex_of_file_vertex(i));
    const Layout& result = layouts.layout(c);
    const Point_3& p = result.mesh().point(v);
    const Kernel::Vector_3 d = get(result.dmax(), v);
    out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << get(result.kmax(), v) << ' ' << get(result.kmin(), v) << ' '
        << d.x() << ' ' << d.y() << ' ' << d.z() << '\n';
  }
}

/// layout.obj: the vertices of the repaired input in its order, then those the layouts
/// inserted; one `vt` per face corner; the faces of the input in its order (a split face
/// keeps one part there), then those the layouts added; the texture coordinates in grid
/// units.
inline void write_layout_obj(std::ostream& os, const Input_mesh& input, const Component_layouts& layouts,
                             const Vertex_numbering& numbering)
{
  using Component_vertex = Component_layouts::Component_vertex;
  using Component_face = Component_layouts::Component_face;
  std::vector<Component_vertex> vertices;
  std::vector<Component_face> faces;
  const std::size_t input_vertices = input.file_vertex_of_mesh_vertex.size();
  std::size_t input_faces = 0;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c) input_faces += layouts.number_of_faces(c);
  for(std::size_t i = 0; i < input_vertices; ++i)
    vertices.push_back(layouts.component_vertex(Mesh::Vertex_index(Mesh::size_type(i))));
  for(std::size_t i = 0; i < input_faces; ++i) faces.push_back(layouts.component_face(Mesh::Face_index(Mesh::size_type(i))));
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
  {
    const Mesh& mesh = layouts.component_mesh(c);
    for(Mesh::Vertex_index v : mesh.vertices())
      if(layouts.input_vertex(c, v) == Mesh::null_vertex()) vertices.emplace_back(c, v);
    for(Mesh::Face_index f : mesh.faces())
      if(layouts.input_face(c, f) == Mesh::null_face()) faces.emplace_back(c, f);
  }

  Text_writer out(os);
  out << "# qiso layout: per-corner texture coordinates in grid units (grid lines at integers)\n";
  for(const auto& [c, v] : vertices)
  {
    const Point_3& p = layouts.component_mesh(c).point(v);
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for(const auto& [c, f] : faces)
  {
    const Mesh& mesh = layouts.component_mesh(c);
    const auto uv = layouts.layout(c).uv();
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
    {
      const Kernel::Point_2 q = get(uv, h);
      out << "vt " << q.x() << ' ' << q.y() << '\n';
    }
  }
  std::size_t corner = 1;
  for(const auto& [c, f] : faces)
  {
    const Mesh& mesh = layouts.component_mesh(c);
    out << 'f';
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      out << ' ' << (numbering.mesh_position(c, mesh.target(h)) + 1) << '/' << corner++;
    out << '\n';
  }
}

inline void write_cones_txt(std::ostream& os, const Component_layouts& layouts, const Vertex_numbering& numbering)
{
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
    for(const auto& k : layouts.layout(c).cones())
      os << numbering.output_index(c, k.vertex) << ' ' << k.curvature_over_pi << '\n';
}

inline void write_incircles_csv(std::ostream& os, const Component_layouts& layouts)
{
  Text_writer csv(os);
  csv << "face,cx,cy,cz,nx,ny,nz,r\n";
  for(const auto& [f, c] : layouts.incircles())
    csv << std::size_t(f) << ',' << c.center.x() << ',' << c.center.y() << ',' << c.center.z() << ',' << c.normal.x()
        << ',' << c.normal.y() << ',' << c.normal.z() << ',' << c.radius << '\n';
}

} // namespace internal

/// Writes the files of every stage that ran (every component runs the same stages).
inline void write_outputs(Output_files& out, const Component_layouts& layouts, const Input_mesh& input,
                          const Vertex_numbering& numbering, const Input_description& description)
{
  const Layout_report& report = layouts.report(0);
  if(report.ran(QL::Pipeline_stage::curvature))
    out.write("curvature.ply", [&](std::ostream& os) { internal::write_curvature_ply(os, input, layouts); });
  if(report.ran(QL::Pipeline_stage::layout))
  {
    out.write("cones.txt", [&](std::ostream& os) { internal::write_cones_txt(os, layouts, numbering); });
    // layout.obj and the figures only read the results: written side by side.
    auto write_obj = [&] {
      out.write("layout.obj", [&](std::ostream& os) { internal::write_layout_obj(os, input, layouts, numbering); });
    };
    auto write_figures = [&] { write_layout_figures(out, layouts, input.mesh, input.path, description.mean_edge_length); };
#ifdef CGAL_LINKED_WITH_TBB
    tbb::parallel_invoke(write_obj, write_figures);
#else
    write_obj();
    write_figures();
#endif
  }
  if(report.ran(QL::Pipeline_stage::remesh))
    out.write("quads.obj", [&](std::ostream& os) {
      write_polygon_mesh_obj(os, layouts.quad_mesh(), "quad mesh along the integer grid lines of the layout (qiso)");
    });
  if(report.ran(QL::Pipeline_stage::optimize))
  {
    out.write("s_isothermic.obj", [&](std::ostream& os) {
      write_polygon_mesh_obj(os, layouts.s_isothermic_mesh(), "S-isothermic mesh written by qiso");
    });
    out.write("incircles.csv", [&](std::ostream& os) { internal::write_incircles_csv(os, layouts); });
    write_optimize_figures(out, layouts, input.mesh, input.path);
  }
}

} // namespace qiso

#endif // QISO_OUTPUTS_H
