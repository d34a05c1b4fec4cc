// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The benchmark's whole-process yardstick: what a user of CGAL alone runs to flatten a
// disk, as CGAL's Surface_mesh_parameterization examples do. It reads the mesh, maps it
// with Discrete_conformal_map_parameterizer_3 and its default border (the longest border
// fixed on a circle by arc length, Eigen's SparseLU), or with LSCM_parameterizer_3 and two
// fixed vertices (--lscm), and writes the parameter domain as an OFF file (u v 0 per
// vertex, the input's faces).
//
//   qiso_cgal_parameterization [--lscm] INPUT OUTPUT.off

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace SMP = CGAL::Surface_mesh_parameterization;

template <class UVMap>
bool write_parameter_domain(const Mesh& mesh, UVMap uv, const std::string& path)
{
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << mesh.number_of_vertices() << ' ' << mesh.number_of_faces() << " 0\n";
  // Surface_mesh read from a file has no removed elements: indices are 0..n-1.
  for(vertex_descriptor v : mesh.vertices()) out << uv[v].x() << ' ' << uv[v].y() << " 0\n";
  for(Mesh::Face_index f : mesh.faces())
  {
    out << mesh.degree(f);
    for(vertex_descriptor v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) out << ' ' << std::size_t(v);
    out << '\n';
  }
  return bool(out);
}

} // namespace

int main(int argc, char** argv)
{
  bool lscm = false;
  std::string input, output;
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if(a == "--lscm") lscm = true;
    else if(input.empty()) input = a;
    else if(output.empty()) output = a;
    else input.clear(), i = argc; // too many arguments
  }
  if(input.empty() || output.empty())
  {
    std::cerr << "usage: qiso_cgal_parameterization [--lscm] INPUT OUTPUT.off\n";
    return 2;
  }

  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(input, mesh) || mesh.is_empty())
  {
    std::cerr << "qiso_cgal_parameterization: cannot read a polygon mesh from '" << input << "'\n";
    return 1;
  }
  const Mesh::Halfedge_index border = CGAL::Polygon_mesh_processing::longest_border(mesh).first;
  if(border == Mesh::null_halfedge())
  {
    std::cerr << "qiso_cgal_parameterization: '" << input << "' has no border\n";
    return 1;
  }
  auto uv = mesh.add_property_map<vertex_descriptor, Kernel::Point_2>("v:uv").first;

  SMP::Error_code status;
  if(lscm)
  {
    SMP::LSCM_parameterizer_3<Mesh, SMP::Two_vertices_parameterizer_3<Mesh>> parameterizer;
    status = SMP::parameterize(mesh, parameterizer, border, uv);
  }
  else
  {
    SMP::Discrete_conformal_map_parameterizer_3<Mesh> parameterizer; // circular border, SparseLU
    status = SMP::parameterize(mesh, parameterizer, border, uv);
  }
  if(status != SMP::OK)
  {
    std::cerr << "qiso_cgal_parameterization: " << SMP::get_error_message(status) << '\n';
    return 1;
  }
  if(!write_parameter_domain(mesh, uv, output))
  {
    std::cerr << "qiso_cgal_parameterization: cannot write '" << output << "'\n";
    return 1;
  }
  return 0;
}
