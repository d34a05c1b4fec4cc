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

namespace qiso {

namespace internal {

/// curvature.ply: the input vertices in file order with kmax, kmin and dmax. Merged
/// duplicates repeat their vertex, a split vertex has the values of its first fan, and a
/// vertex of no face its position with zero curvatures and the zero direction (undefined).
inline void write_curvature_ply(std::ostream& os, const Input_mesh& input, const Layout& result)
{
  const auto kmax = result.kmax(), kmin = result.kmin();
  const auto dmax = result.dmax();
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
    const Mesh::Vertex_index v = input.vertex_of_file_vertex(i);
    const Point_3& p = result.mesh().point(v);
    const Kernel::Vector_3 d = get(dmax, v);
    out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << get(kmax, v) << ' ' << get(kmin, v) << ' ' << d.x() << ' '
        << d.y() << ' ' << d.z() << '\n';
  }
}

/// layout.obj: the vertices in mesh order, one `vt` per face corner, faces `f v/vt v/vt
/// v/vt` in mesh order; the texture coordinates in grid units.
inline void write_layout_obj(std::ostream& os, const Layout& result)
{
  const Mesh& mesh = result.mesh();
  const auto uv = result.uv();
  Text_writer out(os);
  out << "# qiso layout: per-corner texture coordinates in grid units (grid lines at integers)\n";
  for(auto v : mesh.vertices())
  {
    const auto& p = mesh.point(v);
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for(auto f : mesh.faces())
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
    {
      const Kernel::Point_2 q = get(uv, h);
      out << "vt " << q.x() << ' ' << q.y() << '\n';
    }
  std::size_t corner = 1;
  for(auto f : mesh.faces())
  {
    out << 'f';
    for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      out << ' ' << (std::size_t(mesh.target(h)) + 1) << '/' << corner++;
    out << '\n';
  }
}

inline void write_incircles_csv(std::ostream& os, const Layout& result)
{
  Text_writer csv(os);
  csv << "face,cx,cy,cz,nx,ny,nz,r\n";
  for(const auto& [f, c] : result.incircles())
    csv << std::size_t(f) << ',' << c.center.x() << ',' << c.center.y() << ',' << c.center.z() << ',' << c.normal.x()
        << ',' << c.normal.y() << ',' << c.normal.z() << ',' << c.radius << '\n';
}

} // namespace internal

/// Writes the files of every stage that ran.
inline void write_outputs(Output_files& out, const Layout& result, const Input_mesh& input,
                          const Input_description& description)
{
  const Layout_report& report = result.report();
  if(report.ran(QL::Pipeline_stage::curvature))
    out.write("curvature.ply", [&](std::ostream& os) { internal::write_curvature_ply(os, input, result); });
  if(report.ran(QL::Pipeline_stage::layout))
  {
    out.write("cones.txt", [&](std::ostream& os) {
      for(const auto& k : result.cones()) os << output_vertex_index(input, k.vertex) << ' ' << k.curvature_over_pi << '\n';
    });
    // layout.obj and the figures only read the results: written side by side.
    auto write_obj = [&] { out.write("layout.obj", [&](std::ostream& os) { internal::write_layout_obj(os, result); }); };
    auto write_figures = [&] { write_layout_figures(out, result, input.path, description.mean_edge_length); };
#ifdef CGAL_LINKED_WITH_TBB
    tbb::parallel_invoke(write_obj, write_figures);
#else
    write_obj();
    write_figures();
#endif
  }
  if(report.ran(QL::Pipeline_stage::remesh))
    out.write("quads.obj", [&](std::ostream& os) {
      write_polygon_mesh_obj(os, result.quad_mesh(), "quad mesh along the integer grid lines of the layout (qiso)");
    });
  if(report.ran(QL::Pipeline_stage::optimize))
  {
    out.write("s_isothermic.obj", [&](std::ostream& os) {
      write_polygon_mesh_obj(os, result.s_isothermic_mesh(), "S-isothermic mesh written by qiso");
    });
    out.write("incircles.csv", [&](std::ostream& os) { internal::write_incircles_csv(os, result); });
    write_optimize_figures(out, result, input.path);
  }
}

} // namespace qiso

#endif // QISO_OUTPUTS_H
