// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Estimates the principal curvatures and directions of a triangle mesh with the default
// (noise-adaptive) estimator, then the per-edge angles alpha from the maximal curvature
// line that the layout stage consumes.
//
//   estimate_curvature [mesh.off]     (default: the bundled paraboloid z = 2x^2 + y^2)

#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cstdlib>
#include <iostream>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace QL = CGAL::Quasiisothermic_layout;

int main(int argc, char** argv)
{
  const std::string filename = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/paraboloid.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(filename, mesh) || !CGAL::is_triangle_mesh(mesh))
  {
    std::cerr << "estimate_curvature: cannot read a triangle mesh from " << filename << '\n';
    return EXIT_FAILURE;
  }

  auto kmax = mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
  auto kmin = mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
  auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  auto dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;

  // The default estimator needs no parameter: it measures the noise of the mesh and
  // chooses the jet degree and neighbourhood of every vertex from it. For another one:
  // QL::Principal_curvature_options options; options.method = QL::Principal_curvature_method::normal_cycle;
  const QL::Principal_curvature_report report = QL::estimate_principal_curvatures(mesh, kmax, kmin, dmax, dmin);
  std::cout << report.vertices << " vertices in " << report.seconds << " s; noise estimate "
            << report.noise_estimate << " edge lengths; mean radius " << report.radius
            << " edge lengths; degree 4 at " << report.vertices_by_degree[4] << " vertices\n";

  // The vertex nearest to the origin: the apex of the paraboloid, where kmax = 4 along x
  // and kmin = 2 along y (the surface bends towards the upward normal).
  vertex_descriptor apex = *mesh.vertices().begin();
  for(vertex_descriptor v : mesh.vertices())
    if((mesh.point(v) - CGAL::ORIGIN).squared_length() < (mesh.point(apex) - CGAL::ORIGIN).squared_length()) apex = v;
  std::cout << "at " << mesh.point(apex) << ": kmax = " << kmax[apex] << " along (" << dmax[apex]
            << "), kmin = " << kmin[apex] << " along (" << dmin[apex] << ")\n";

  // The angle of every edge against the maximal curvature line (the paper's eq. 1).
  auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(mesh, dmax, alpha);
  const Mesh::Edge_index e = *mesh.edges().begin();
  std::cout << "edge " << e << ": alpha = " << alpha[e] << " rad\n";
  return EXIT_SUCCESS;
}
