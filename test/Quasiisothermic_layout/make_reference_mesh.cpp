// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Writes one of the analytic reference surfaces as an OFF file, for trying qiso and for
// the benchmark and the bundled example meshes:
//
//   qiso_reference_mesh NAME VERTICES OUT.off [--noise F] [--seed S] [--axes A,B,C] [--radii R,r]
//
// NAME is one of the reference surfaces, a surface with holes (catenoid-band, enneper-holes,
// roof-openings) or a closed surface: closed-ellipsoid, the triaxial ellipsoid with semi-axes
// --axes (default 1.5,1.2,0.8); closed-torus, the torus of revolution with radii --radii
// (default 3,1); genus-two, the genus-2 surface of Reference_surfaces::Genus_two_surface.

#include "reference_surfaces.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

int main(int argc, char** argv)
{
  if(argc < 4)
  {
    std::cerr << "usage: qiso_reference_mesh NAME VERTICES OUT.off [--noise F] [--seed S] [--axes A,B,C] "
                 "[--radii R,r]\nnames:";
    for(const auto& n : Reference_surfaces::all_surface_names()) std::cerr << ' ' << n;
    std::cerr << " catenoid-band enneper-holes roof-openings closed-ellipsoid closed-torus genus-two\n";
    return 2;
  }
  double noise = 0;
  unsigned seed = 1;
  double axes[3] = {1.5, 1.2, 0.8}; // the closed ellipsoid's semi-axes
  double radii[2] = {3, 1};         // the closed torus's radii
  for(int i = 4; i + 1 < argc; i += 2)
  {
    std::string a = argv[i];
    if(a == "--noise") noise = std::atof(argv[i + 1]);
    else if(a == "--seed") seed = unsigned(std::atoi(argv[i + 1]));
    else if(a == "--axes")
    {
      if(std::sscanf(argv[i + 1], "%lf,%lf,%lf", &axes[0], &axes[1], &axes[2]) != 3)
      {
        std::cerr << "--axes needs A,B,C\n";
        return 2;
      }
    }
    else if(a == "--radii")
    {
      if(std::sscanf(argv[i + 1], "%lf,%lf", &radii[0], &radii[1]) != 2)
      {
        std::cerr << "--radii needs R,r\n";
        return 2;
      }
    }
    else
    {
      std::cerr << "unknown option " << a << '\n';
      return 2;
    }
  }
  try
  {
    const std::string name = argv[1];
    const int vertices = std::atoi(argv[2]);
    const bool closed = name == "closed-ellipsoid" || name == "closed-torus" || name == "genus-two";
    auto mesh = name == "closed-ellipsoid" ? Reference_surfaces::make_closed_ellipsoid_mesh(axes[0], axes[1], axes[2], vertices, seed)
                : name == "closed-torus"   ? Reference_surfaces::make_closed_torus_mesh(radii[0], radii[1], vertices, seed)
                : name == "genus-two"      ? Reference_surfaces::make_genus_two_mesh(vertices, seed)
                                           : Reference_surfaces::make_reference_mesh(name, vertices, noise, seed);
    if(closed && noise > 0) Reference_surfaces::add_normal_noise(mesh, noise, seed + 1000);
    Reference_surfaces::write_off(mesh, argv[3]);
    std::cout << argv[3] << ": " << mesh.points.size() << " vertices, " << mesh.triangles.size() << " triangles, "
              << mesh.umbilics.size() << " umbilics\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "qiso_reference_mesh: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
