// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Automatic cones and the seamless integer-grid layout, step by step: the singularities of
// the maximal curvature line field become cones of curvature +-pi, with the total that the
// boundary angles ask for, the +pi ones on vertices inserted at their umbilics; the
// quasiisothermic parameterization is then corrected so that the integer grid continues
// across every cut. (Quasiisothermic_mesh_layout does all of this, and more, in one call.)
//
//   seamless_layout_with_automatic_cones [mesh.off [layout.obj]]
//
// Without arguments it runs on the bundled roof, whose curvature lines have two lemons
// and two stars.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/interpolate_principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/place_cones_at_umbilics.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace QL = CGAL::Quasiisothermic_layout;

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/roof.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  // Principal curvatures and the line angle alpha of every edge.
  auto kmax = mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
  auto kmin = mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
  auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  auto dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;
  QL::estimate_principal_curvatures(mesh, kmax, kmin, dmax, dmin);
  auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(mesh, dmax, alpha);

  // The cone curvature the boundary asks for, and the cones at the field's singularities.
  std::vector<double> theta(mesh.number_of_vertices());
  const QL::Boundary_angles_summary boundary = QL::compute_boundary_angles(mesh, alpha, CGAL::make_property_map(theta));
  const auto detected =
    QL::detect_curvature_line_cones(mesh, kmax, kmin, dmax, alpha, boundary.required_cone_curvature_over_pi);
  std::cout << "the boundary asks for cones of total curvature " << boundary.required_cone_curvature_over_pi
            << " pi; the curvature line field has " << detected.field.singularities.size() << " singularities\n";

  // Each +pi cone onto a vertex inserted at its located umbilic (the surface does not change);
  // a new vertex takes its curvature data from the corners of its triangle.
  std::vector<QL::Cone<vertex_descriptor>> cones = detected.cones;
  const auto placed = QL::place_cones_at_umbilics(mesh, cones, detected.umbilics);
  QL::interpolate_principal_curvatures(placed.inserted, kmax, kmin, dmax, dmin);
  QL::compute_curvature_line_angles(mesh, dmax, alpha); // the new edges get theirs
  for(const auto& c : cones)
    std::cout << "  cone at vertex " << std::size_t(c.vertex) << ", curvature " << c.curvature_over_pi << " pi\n";
  std::cout << placed.inserted.size() << " cones moved onto vertices inserted at their umbilics\n";

  // The parameterization with those cones, then the seamless correction.
  auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto log_scale = mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
  QL::Quasiisothermic_parameterization<Mesh>().parameterize(mesh, alpha, cones, uv, log_scale, seam);
  const double modulus_before = QL::compute_modulus(mesh, alpha, uv).mean;
  const QL::Seamless_layout_report s = QL::make_seamless(mesh, uv, seam, cones);
  const QL::Modulus_statistics modulus = QL::compute_modulus(mesh, alpha, uv);
  std::cout << "seam defect " << s.max_seam_defect_before << " -> " << s.max_seam_defect << " over " << s.seam_edges
            << " cut edges; mean modulus " << modulus_before << " -> " << modulus.mean
            << " rad; boundary edges off their alpha by at most " << modulus.boundary_max << " rad; "
            << s.flipped_triangles << " flipped triangles\n";

  if(argc > 2)
  {
    std::ofstream out(argv[2]);
    out.precision(17);
    for(vertex_descriptor v : mesh.vertices()) out << "v " << mesh.point(v) << '\n';
    std::size_t corner = 1;
    for(auto f : mesh.faces())
    {
      for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) out << "vt " << uv[h] << '\n';
      out << 'f';
      for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) out << ' ' << (mesh.target(h) + 1) << '/' << corner++;
      out << '\n';
    }
  }
  return s.max_seam_defect <= 1e-6 && s.flipped_triangles == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
