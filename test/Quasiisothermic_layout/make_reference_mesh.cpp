// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Writes one of the analytic reference surfaces as an OFF file, for trying qiso and for
// the benchmark:  qiso_reference_mesh NAME VERTICES OUT.off [--noise F] [--seed S]

#include "reference_surfaces.h"

#include <cstdlib>
#include <iostream>

int main(int argc, char** argv)
{
  if(argc < 4)
  {
    std::cerr << "usage: qiso_reference_mesh NAME VERTICES OUT.off [--noise F] [--seed S]\nnames:";
    for(const auto& n : Reference_surfaces::all_surface_names()) std::cerr << ' ' << n;
    std::cerr << '\n';
    return 2;
  }
  double noise = 0;
  unsigned seed = 1;
  for(int i = 4; i + 1 < argc; i += 2)
  {
    std::string a = argv[i];
    if(a == "--noise") noise = std::atof(argv[i + 1]);
    else if(a == "--seed") seed = unsigned(std::atoi(argv[i + 1]));
    else
    {
      std::cerr << "unknown option " << a << '\n';
      return 2;
    }
  }
  try
  {
    auto mesh = Reference_surfaces::make_reference_mesh(argv[1], std::atoi(argv[2]), noise, seed);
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
