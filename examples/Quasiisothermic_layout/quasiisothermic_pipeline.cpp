// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole method in one call: from a triangulated disk to a quad mesh along its principal
// curvature lines and to an S-isothermic mesh (planar quads whose incircles touch), exactly
// as `qiso` computes them.
//
//   quasiisothermic_pipeline [mesh.off [s_isothermic.off]]
//
// Without arguments it runs on the bundled paraboloid z = 2x^2 + y^2, whose curvature lines
// have two lemons (two cones of curvature +pi), with a grid of about 400 cells.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CGAL/Quasiisothermic_layout.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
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

  QL::Quasiisothermic_layout_options options;
  options.grid.cells = 400;
  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& report = layout.compute(options);

  std::cout << report.cones.size() << " cones:";
  for(const auto& c : report.cones) std::cout << " vertex " << std::size_t(c.vertex) << " (" << c.curvature_over_pi << " pi)";
  std::cout << "\nconformal map: " << report.parameterization.conformal.iterations << " Newton steps, angle error "
            << report.parameterization.conformal.max_angle_error << "; seam defect "
            << (report.seamless ? report.seamless->max_seam_defect : 0.0) << "; modulus Q mean " << report.modulus.mean
            << " rad, max " << report.modulus.max << " rad\n";
  std::cout << "quad mesh: " << report.quad_extraction.faces << " faces, "
            << 100 * report.quad_extraction.quad_fraction() << "% quads\n";
  const QL::S_isothermic_report& s = report.s_isothermic;
  const double residual = std::max({s.after.planarity.max, s.after.incircle.max, s.after.touch.max});
  std::cout << "S-isothermic: " << s.optimization.iterations << " iterations (" << s.optimization.stop_reason
            << "), largest residual " << std::max({s.before.planarity.max, s.before.incircle.max, s.before.touch.max})
            << " -> " << residual << ", " << layout.incircles().size() << " incircles\n";
  for(const std::string& w : report.warnings) std::cout << "warning: " << w << '\n';

  if(argc > 2 && !CGAL::IO::write_polygon_mesh(argv[2], layout.s_isothermic_mesh(), CGAL::parameters::stream_precision(17)))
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
