// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A quasiisothermic parameterization with cones chosen by the user, as in the paper where
// they were picked by inspection of the curvature line field.
//
//   parameterize_with_cones [mesh.off [vertex curvature_over_pi]...]
//
// Without arguments it runs on the bundled paraboloid z = 2x^2 + y^2, whose curvature
// lines have two lemons (index +1/2) at (x, y) = (+-1/4, 0): two cones of curvature +pi,
// placed at the vertices nearest to them. The principal directions are estimated with
// CGAL's jet fitting on the two-ring of every vertex.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Vector_3 = Kernel::Vector_3;
using Mesh = CGAL::Surface_mesh<Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace QL = CGAL::Quasiisothermic_layout;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/paraboloid.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  // Maximal curvature directions: a degree-2 jet fitted to the two-ring of each vertex,
  // oriented by the vertex normal of the mesh.
  auto normals = mesh.add_property_map<vertex_descriptor, Vector_3>("v:normal").first;
  PMP::compute_vertex_normals(mesh, normals);
  auto dmax = mesh.add_property_map<vertex_descriptor, Vector_3>("v:dmax").first;
  using Monge_fit = CGAL::Monge_via_jet_fitting<Kernel>;
  for(vertex_descriptor v : mesh.vertices())
  {
    std::set<vertex_descriptor> ring{v};
    for(vertex_descriptor a : vertices_around_target(mesh.halfedge(v), mesh))
      for(vertex_descriptor b : vertices_around_target(mesh.halfedge(a), mesh)) ring.insert(b), ring.insert(a);
    std::vector<Point_3> points;
    points.push_back(mesh.point(v)); // the fit is centred at the first point
    for(vertex_descriptor w : ring)
      if(w != v) points.push_back(mesh.point(w));
    Monge_fit fit;
    Monge_fit::Monge_form form = fit(points.begin(), points.end(), 2, 2);
    form.comply_wrt_given_normal(normals[v]);
    dmax[v] = form.maximal_principal_direction();
  }
  auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(mesh, dmax, alpha);

  // The cones: from the command line, or the vertices nearest to the paraboloid's umbilics.
  std::vector<QL::Cone<vertex_descriptor>> cones;
  if(argc > 2)
  {
    for(int i = 2; i + 1 < argc; i += 2)
      cones.push_back({vertex_descriptor(Mesh::size_type(std::atoi(argv[i]))), std::atoi(argv[i + 1])});
  }
  else
    for(double x : {-0.25, 0.25})
    {
      vertex_descriptor nearest;
      double best = 1e300;
      for(vertex_descriptor v : mesh.vertices())
      {
        const double d = CGAL::square(mesh.point(v).x() - x) + CGAL::square(mesh.point(v).y());
        if(d < best) best = d, nearest = v;
      }
      cones.push_back({nearest, +1});
    }

  auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto log_scale = mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
  QL::Parameterization_options options;
  options.cells = 400; // about 400 grid cells

  QL::Quasiisothermic_parameterization<Mesh> parameterization(options);
  QL::Parameterization_report report;
  try
  {
    report = parameterization.parameterize(mesh, alpha, cones, uv, log_scale, seam);
  }
  catch(const std::exception& e)
  {
    std::cerr << "parameterization failed: " << e.what() << '\n';
    return EXIT_FAILURE;
  }
  const QL::Modulus_statistics q = QL::compute_modulus(mesh, alpha, uv);

  std::cout << "boundary: the curvature lines turn by " << report.boundary.boundary_curvature_over_pi
            << " pi, the cones must add " << report.boundary.required_cone_curvature_over_pi << " pi\n";
  for(const auto& c : cones) std::cout << "cone at vertex " << std::size_t(c.vertex) << ", curvature " << c.curvature_over_pi << " pi\n";
  std::cout << "conformal map: " << report.conformal.iterations << " Newton steps, max angle error "
            << report.conformal.max_angle_error << " rad, " << report.conformal.seconds << " s ("
            << report.conformal.solver << ")\n";
  std::cout << "layout: " << report.seam_edges << " cut edges, " << report.flipped_triangles
            << " flipped triangles, boundary alignment error " << report.max_boundary_alignment_error << " rad\n";
  std::cout << "modulus over " << q.edges << " edges (" << q.boundary_edges << " on the boundary): mean " << q.mean
            << ", max " << q.max << ", std " << q.standard_deviation << " rad\n";

  std::ofstream out("parameterize_with_cones.obj");
  out.precision(17);
  for(vertex_descriptor v : mesh.vertices()) out << "v " << mesh.point(v) << '\n';
  for(Mesh::Face_index f : mesh.faces())
    for(auto h : halfedges_around_face(mesh.halfedge(f), mesh)) out << "vt " << uv[h].x() << ' ' << uv[h].y() << '\n';
  std::size_t corner = 1;
  for(Mesh::Face_index f : mesh.faces())
  {
    out << 'f';
    for(auto h : halfedges_around_face(mesh.halfedge(f), mesh)) out << ' ' << std::size_t(mesh.target(h)) + 1 << '/' << corner++;
    out << '\n';
  }
  std::cout << "wrote parameterize_with_cones.obj\n";
  return report.flipped_triangles == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
