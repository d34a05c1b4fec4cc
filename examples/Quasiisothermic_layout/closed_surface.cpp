// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A closed surface through the whole pipeline. With no boundary, Gauss-Bonnet asks the
// cones alone for the curvature 2 pi chi = 4 pi of a sphere: on a triaxial ellipsoid they
// are its four umbilics, lemons of index 1/2, each a cone of curvature +pi. The cut graph
// joins the cones, and the quad mesh is closed again across the cuts.
//
//   closed_surface [mesh.off]
//
// Without arguments it runs on the bundled ellipsoid with semi-axes 1.5, 1.2, 0.8, whose
// umbilics lie at (+-1.064, 0, +-0.564) (2402 vertices, written by the reference-surface
// generator: `qiso_reference_mesh closed-ellipsoid 2500 closed_ellipsoid.off`).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>

#include <CGAL/Quasiisothermic_layout.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

int run(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/closed_ellipsoid.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }
  if(!CGAL::is_closed(mesh))
  {
    std::cerr << path << " has a boundary; surface_with_holes takes it\n";
    return EXIT_FAILURE;
  }

  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& report = layout.compute();
  const long long chi = report.topology.euler_characteristic;
  std::cout << "closed surface, Euler characteristic " << chi << ", genus " << report.topology.genus << '\n';

  // Gauss-Bonnet: with no boundary turning, the cones carry all of 2 pi chi.
  int cone_curvature = 0;
  for(const auto& c : report.cones)
  {
    std::cout << "  cone " << c.curvature_over_pi << " pi at (" << mesh.point(c.vertex) << ")\n";
    cone_curvature += c.curvature_over_pi;
  }
  std::cout << report.cones.size() << " cones of total curvature " << cone_curvature << " pi, 2 chi = " << 2 * chi
            << " pi (Gauss-Bonnet residual " << report.parameterization.gauss_bonnet.residual << " rad)\n";

  // The quad mesh: closed (no border edge) and a sphere again, V - E + F = 2.
  const Mesh& quads = layout.quad_mesh();
  const long long quad_chi = (long long)(num_vertices(quads)) - (long long)(num_edges(quads)) + (long long)(num_faces(quads));
  const bool quads_closed = CGAL::is_closed(quads);
  const double seam_defect = report.seamless ? report.seamless->max_seam_defect : 0.0;
  std::cout << "seam defect " << seam_defect << "; quad mesh: " << num_faces(quads) << " faces, "
            << report.s_isothermic.quads << " quads, " << (quads_closed ? "closed" : "with a border")
            << ", Euler characteristic " << quad_chi << '\n';

  const QL::S_isothermic_residuals& s = report.s_isothermic.after;
  const double residual = std::max({s.planarity.max, s.incircle.max, s.touch.max});
  std::cout << "S-isothermic residuals: planarity " << s.planarity.max << ", incircle " << s.incircle.max
            << ", touch " << s.touch.max << " (" << report.s_isothermic.optimization.iterations << " iterations), "
            << layout.incircles().size() << " incircles\n";
  for(const std::string& w : report.warnings) std::cout << "warning: " << w << '\n';

  const bool ok = chi == 2 && report.topology.genus == 0 && cone_curvature == 4 &&
                  std::abs(report.parameterization.gauss_bonnet.residual) < 1e-6 && seam_defect <= 1e-6 &&
                  quads_closed && quad_chi == 2 && residual < 1e-6;
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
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
