// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A surface with holes through the whole pipeline. Every boundary loop is laid out with its
// edges at their curvature line angles, and turns by a multiple of pi in the layout;
// Gauss-Bonnet with the Euler characteristic 2 - b of a disk with b - 1 holes then says what
// the cones in the interior must add up to. The cut graph joins the loops to each other and
// to the cones, so that the cut surface is a disk.
//
//   surface_with_holes [mesh.off]
//
// Without arguments it runs on the bundled roof with two skylights, whose curvature lines
// have two lemons and two stars (1992 vertices, written by the reference-surface generator:
// `qiso_reference_mesh roof-openings 2000 roof_openings.off`).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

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
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/roof_openings.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& report = layout.compute();

  // The boundary loops, each walked with the surface on its left.
  const QL::Boundary_angles_summary& boundary = report.parameterization.boundary;
  std::cout << report.topology.boundary_loops << " boundary loops, Euler characteristic "
            << report.topology.euler_characteristic << ", genus " << report.topology.genus << '\n';
  int turning = 0;
  for(std::size_t k = 0; k < boundary.loops.size(); ++k)
  {
    const QL::Boundary_loop_angles& loop = boundary.loops[k];
    std::cout << "  loop " << k << ": " << loop.vertices << " vertices, turning " << loop.boundary_curvature_over_pi
              << " pi\n";
    turning += loop.boundary_curvature_over_pi;
  }

  // The cones make up what the boundary leaves to the interior: 2 chi - turning, in pi.
  int cone_curvature = 0;
  for(const auto& c : report.cones)
  {
    const auto& p = mesh.point(c.vertex);
    std::cout << "  cone " << c.curvature_over_pi << " pi at vertex " << std::size_t(c.vertex) << " (" << p << ")\n";
    cone_curvature += c.curvature_over_pi;
  }
  std::cout << report.cones.size() << " cones of total curvature " << cone_curvature << " pi = 2 chi - turning = "
            << 2 * report.topology.euler_characteristic - turning << " pi (Gauss-Bonnet residual "
            << report.parameterization.gauss_bonnet.residual << " rad)\n";

  const double seam_defect = report.seamless ? report.seamless->max_seam_defect : 0.0;
  std::cout << "seam defect " << seam_defect << "; quad mesh: " << report.quad_extraction.faces << " faces, "
            << report.s_isothermic.quads << " quads\n";
  const QL::S_isothermic_residuals& s = report.s_isothermic.after;
  const double residual = std::max({s.planarity.max, s.incircle.max, s.touch.max});
  std::cout << "S-isothermic residuals: planarity " << s.planarity.max << ", incircle " << s.incircle.max
            << ", touch " << s.touch.max << " (" << report.s_isothermic.optimization.iterations << " iterations)\n";
  for(const std::string& w : report.warnings) std::cout << "warning: " << w << '\n';

  const bool ok = boundary.loops.size() == report.topology.boundary_loops && report.topology.genus == 0 &&
                  cone_curvature == 2 * report.topology.euler_characteristic - turning &&
                  std::abs(report.parameterization.gauss_bonnet.residual) < 1e-6 && seam_defect <= 1e-6 &&
                  residual < 1e-6;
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
