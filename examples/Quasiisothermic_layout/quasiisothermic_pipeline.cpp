// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole pipeline as library calls, what `qiso` does without its checks, report and
// figures: principal curvatures (boundary slivers split) -> edge angles -> boundary angles
// and automatic cones -> quasiisothermic parameterization -> seamless integer-grid layout ->
// quad mesh -> S-isothermic optimisation -> incircles.
//
//   quasiisothermic_pipeline [mesh.off [s_isothermic.off]]
//
// Without arguments it runs on the bundled paraboloid z = 2x^2 + y^2, whose curvature lines
// have two lemons (two cones of curvature +pi), with a grid of about 400 cells.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>
#include <CGAL/Quasiisothermic_layout/split_boundary_slivers.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
namespace QL = CGAL::Quasiisothermic_layout;

int run(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/paraboloid.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  // 1. Principal curvatures and directions per vertex. A boundary triangle flatter than 150
  //    degrees across its boundary edge cannot keep the boundary angles the layout
  //    prescribes: such edges are split at their midpoints (CAD tessellations have them; the
  //    bundled meshes do not), with the curvatures of the new vertex the means of its edge's
  //    ends (a sliver says little of the surface). Then the angle alpha of every edge from
  //    the maximal curvature line (the paper's eq. 1).
  auto kmax = mesh.add_property_map<vertex_descriptor, double>("v:kmax").first;
  auto kmin = mesh.add_property_map<vertex_descriptor, double>("v:kmin").first;
  auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax").first;
  auto dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;
  QL::estimate_principal_curvatures(mesh, kmax, kmin, dmax, dmin);
  auto mean_line = [](const Kernel::Vector_3& x, const Kernel::Vector_3& y) { // directions as lines
    const Kernel::Vector_3 sum = x + (x * y < 0 ? -y : y);
    return sum / std::sqrt(sum.squared_length());
  };
  const auto splits = QL::split_boundary_slivers(mesh);
  for(const auto& [v, a, b] : splits)
  {
    kmax[v] = 0.5 * (kmax[a] + kmax[b]);
    kmin[v] = 0.5 * (kmin[a] + kmin[b]);
    dmax[v] = mean_line(dmax[a], dmax[b]);
    dmin[v] = mean_line(dmin[a], dmin[b]);
  }
  if(!splits.empty()) std::cout << splits.size() << " boundary edges split\n";
  auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(mesh, dmax, alpha);

  // 2. The boundary angles fix the total cone curvature (Gauss-Bonnet); the cones sit at
  //    the singularities of the curvature line field.
  auto theta = mesh.add_property_map<vertex_descriptor, double>("v:theta").first;
  const QL::Boundary_angles_summary boundary = QL::compute_boundary_angles(mesh, alpha, theta);
  const auto found =
    QL::detect_curvature_line_cones(mesh, kmax, kmin, dmax, alpha, boundary.required_cone_curvature_over_pi);
  std::cout << found.cones.size() << " cones:";
  for(const auto& c : found.cones) std::cout << " vertex " << std::size_t(c.vertex) << " (" << c.curvature_over_pi << " pi)";
  std::cout << '\n';

  // 3. The discrete conformal map with those cones, cut and laid out so that the quad grid
  //    lines are the integer lines, then corrected so that the grid continues across the cuts.
  auto uv = mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto log_scale = mesh.add_property_map<vertex_descriptor, double>("v:log_scale").first;
  auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
  QL::Parameterization_options options;
  options.cells = 400;
  const QL::Parameterization_report layout =
    QL::Quasiisothermic_parameterization<Mesh>(options).parameterize(mesh, alpha, found.cones, uv, log_scale, seam);
  const QL::Seamless_layout_report seamless = QL::make_seamless(mesh, uv, seam, found.cones);
  const QL::Modulus_statistics modulus = QL::compute_modulus(mesh, alpha, uv);
  std::cout << "conformal map: " << layout.conformal.iterations << " Newton steps, angle error "
            << layout.conformal.max_angle_error << "; seam defect " << seamless.max_seam_defect
            << "; modulus Q mean " << modulus.mean << " rad, max " << modulus.max << " rad\n";

  // 4. The quad mesh along the integer grid lines, lifted onto the surface.
  Mesh quads;
  const auto extraction = QL::extract_quad_mesh(mesh, uv, log_scale, quads);
  std::cout << "quad mesh: " << extraction.faces << " faces, " << 100 * extraction.quad_fraction() << "% quads\n";

  // 5. S-isothermic optimisation: planar quads with touching incircles, close to the input.
  //    The border faces are cells trimmed by the boundary: they are only made planar.
  QL::S_isothermic_options s_isothermic;
  s_isothermic.incircle_faces = QL::Incircle_faces::inner;
  const QL::S_isothermic_report report = QL::optimize_s_isothermic(quads, mesh, s_isothermic);
  const auto incircles = QL::compute_incircles(quads);
  const double residual = std::max({report.after.planarity.max, report.after.incircle.max, report.after.touch.max});
  std::cout << "S-isothermic: " << report.optimization.iterations << " iterations ("
            << report.optimization.stop_reason << "), largest residual "
            << std::max({report.before.planarity.max, report.before.incircle.max, report.before.touch.max}) << " -> "
            << residual << ", " << incircles.size() << " incircles\n";

  if(argc > 2 && !CGAL::IO::write_polygon_mesh(argv[2], quads, CGAL::parameters::stream_precision(17)))
  {
    std::cerr << "cannot write " << argv[2] << '\n';
    return EXIT_FAILURE;
  }
  return residual < 1e-6 ? EXIT_SUCCESS : EXIT_FAILURE;
}

int main(int argc, char** argv)
{
  try
  {
    return run(argc, argv);
  }
  catch(const std::exception& e) // a mesh the method cannot take: the reason
  {
    std::cerr << "error: " << e.what() << '\n';
    return EXIT_FAILURE;
  }
}
