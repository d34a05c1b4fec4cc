// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The quad mesh of a roof: principal curvature directions, cones at the singularities of
// the curvature line field, the quasiisothermic layout made seamless, and the quad mesh
// along its integer grid lines, with straight-edged panels at the border, sewn across the
// cuts.
//
//   remesh [mesh.off [cells]]     (default: the bundled roof, about 1000 cells)
//
// It writes remesh.off, the quad mesh on the input surface.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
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
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/roof.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || !CGAL::is_triangle_mesh(mesh))
  {
    std::cerr << "remesh: cannot read a triangle mesh from " << path << '\n';
    return EXIT_FAILURE;
  }
  try
  {
    // Curvature lines, as angles alpha of the edges against the maximal curvature line.
    auto kmax = mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
    auto kmin = mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
    auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
    auto dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;
    QL::estimate_principal_curvatures(mesh, kmax, kmin, dmax, dmin);
    auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
    QL::compute_curvature_line_angles(mesh, dmax, alpha);

    // The cones: the curvature line field's singularities, as many as the boundary needs.
    auto theta = mesh.add_property_map<vertex_descriptor, double>("v:theta").first;
    const QL::Boundary_angles_summary boundary = QL::compute_boundary_angles(mesh, alpha, theta);
    const auto cones =
      QL::detect_curvature_line_cones(mesh, kmax, kmin, dmax, alpha, boundary.required_cone_curvature_over_pi).cones;

    // The layout in grid units, then made seamless: integer translations across the cuts,
    // the cones on half-integer points.
    auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
    auto log_scale = mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
    auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
    QL::Parameterization_options options;
    options.cells = argc > 2 ? std::size_t(std::atol(argv[2])) : 1000;
    QL::Quasiisothermic_parameterization<Mesh> parameterization(options);
    parameterization.parameterize(mesh, alpha, cones, uv, log_scale, seam);
    if(!cones.empty()) QL::make_seamless(mesh, uv, seam, cones);

    // The quad mesh along the integer grid lines, lifted to the input triangles with the
    // projective interpolation.
    Mesh quads;
    const auto report = QL::extract_quad_mesh(mesh, uv, log_scale, quads);

    std::cout << path << ": " << mesh.number_of_faces() << " triangles, " << cones.size() << " cones\n";
    std::cout << "quad mesh: " << report.vertices << " vertices, " << report.edges << " edges, " << report.faces
              << " faces (" << 100 * report.quad_fraction() << "% quads, " << report.trimmed_faces
              << " trimmed at the border) in " << report.seconds << " s\n";
    std::cout << "straight border panels: " << report.dropped_border_vertices << " input border vertices dropped (at most "
              << report.max_border_chord_deviation << " grid spacings from the panel edges), "
              << report.collapsed_border_edges << " short border edges collapsed\n";
    std::cout << "faces by number of sides:";
    for(const auto& kv : report.faces_by_sides) std::cout << ' ' << kv.first << ':' << kv.second;
    std::cout << '\n';
    for(const auto& c : report.cones)
      std::cout << "cone at vertex " << std::size_t(c.vertex) << " (" << c.curvature_over_pi << " pi): "
                << (c.is_quad_mesh_vertex ? "a vertex of valence " : "inside a face of ") << c.valence_or_sides
                << (c.is_quad_mesh_vertex ? "\n" : " sides\n");
    if(!CGAL::IO::write_polygon_mesh("remesh.off", quads, CGAL::parameters::stream_precision(17)))
    {
      std::cerr << "remesh: cannot write remesh.off\n";
      return EXIT_FAILURE;
    }
    std::cout << "wrote remesh.off\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "remesh: " << e.what() << '\n';
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
