// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A surface with handles through the whole pipeline. On a surface of genus g the cut graph
// also cuts the 2g handle loops, and the metric must turn along each of them as the
// curvature lines do, up to a multiple of pi, or the grid could not continue across that
// cut. The conformal metric with the cones turns as it will; the constrained solve changes
// the metric until every loop's holonomy residual is down to the solver's tolerance.
//
//   surface_with_handles [mesh.off]
//
// Without arguments it runs on the bundled closed torus of revolution (radii 3 and 1, 1500
// vertices, irregular, written by the reference-surface generator:
// `qiso_reference_mesh closed-torus 1500 closed_torus.off`): an isothermic surface without
// umbilics, so no cone, a closed quad mesh of quads only and an S-isothermic mesh close to it.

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
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/closed_torus.off";
  Mesh mesh;
  if(!CGAL::IO::read_polygon_mesh(path, mesh) || is_empty(mesh))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& report = layout.compute();
  const QL::Handle_holonomy_report& handles = report.parameterization.handles;
  std::cout << "genus " << handles.genus << ", " << report.cones.size() << " cones, " << handles.loops
            << " handle loops cut along " << handles.cut_edges << " edges\n";
  double worst = 0;
  for(std::size_t l = 0; l < handles.loops; ++l)
  {
    std::cout << "  loop " << l << " (" << handles.loop_faces[l] << " faces): holonomy residual "
              << handles.residual_before[l] << " rad in the conformal metric, " << handles.residual_after[l]
              << " rad after the constrained solve\n";
    worst = std::max(worst, std::abs(handles.residual_after[l]));
  }
  std::cout << handles.iterations << " Newton steps of the constrained solve\n";

  // The quad mesh: closed across the cone and the handle cuts, V - E + F = 2 - 2 g.
  const Mesh& quads = layout.quad_mesh();
  const double seam_defect = report.seamless ? report.seamless->max_seam_defect : 0.0;
  std::cout << "seam defect " << seam_defect << "; quad mesh: " << num_faces(quads) << " faces, "
            << report.s_isothermic.quads << " quads, " << (CGAL::is_closed(quads) ? "closed" : "with a border")
            << ", Euler characteristic " << report.quad_mesh_euler_characteristic << '\n';
  const QL::S_isothermic_residuals& s = report.s_isothermic.after;
  const double residual = std::max({s.planarity.max, s.incircle.max, s.touch.max});
  std::cout << "S-isothermic residual " << residual << ", vertices moved up to "
            << 100 * report.s_isothermic.max_displacement << "% of the bounding-box diagonal\n";
  for(const std::string& w : report.warnings) std::cout << "warning: " << w << '\n';

  const bool ok = handles.genus >= 1 && worst <= 1e-9 && seam_defect <= 1e-6 && CGAL::is_closed(quads) &&
                  report.quad_mesh_euler_characteristic == 2 - 2 * handles.genus;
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
