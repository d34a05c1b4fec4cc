// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The benchmark: every stage of the pipeline on the reference surfaces at several sizes,
// next to the yardsticks a user would otherwise run (CGAL's parameterizers, one sparse
// Cholesky factorization of the same Laplacian), on the same machine in the same run.
//
//   qiso_benchmark [--triangles N,N,...] [--section NAME]... [--work DIR] [--qiso PATH]
//
// Sections: curvature, conformal, cones, remesh, s_isothermic, scale (whole processes on the
// roof against CGAL's parameterizers), closed (the layout stage on a closed ellipsoid against
// the roof disk, with its memory exponent), handles (the holonomy-constrained solve against
// the unconstrained one on a closed torus). Without --section, all of them.
//
// --qiso runs another qiso binary in the whole-process rows (e.g. a copy, so that a
// rebuild during a long run does not change the program measured).

#include "benchmark_support.h"

// Sections, each registering itself.
#include "bench_curvature.h"
#include "bench_conformal.h"
#include "bench_cones.h"
#include "bench_remesh.h"
#include "bench_s_isothermic.h"
#include "bench_scale.h"
#include "bench_closed.h"
#include "bench_handles.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv)
{
  using namespace qiso_benchmark;
  Config config;
#ifdef QISO_EXECUTABLE
  config.qiso_executable = QISO_EXECUTABLE;
#endif
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if(i + 1 >= argc)
      {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if(a == "--triangles")
    {
      config.triangle_counts.clear();
      std::stringstream ss(value());
      std::string item;
      while(std::getline(ss, item, ',')) config.triangle_counts.push_back(std::atoi(item.c_str()));
    }
    else if(a == "--section") config.sections.push_back(value());
    else if(a == "--work") config.work_directory = value();
    else if(a == "--qiso") config.qiso_executable = value();
    else if(a == "--repetitions") config.repetitions = std::max(1, std::atoi(value().c_str()));
    else
    {
      std::cerr << "usage: qiso_benchmark [--triangles N,N,...] [--section NAME]... [--work DIR] [--qiso PATH]\n"
                   "sections:";
      for(const auto& s : sections()) std::cerr << ' ' << s.first;
      std::cerr << '\n';
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  std::filesystem::create_directories(config.work_directory);
  Table table;
  for(const auto& s : sections())
  {
    if(!config.sections.empty() &&
       std::find(config.sections.begin(), config.sections.end(), s.first) == config.sections.end())
      continue;
    std::cerr << "benchmark: " << s.first << '\n';
    s.second(config, table);
  }
  table.print(std::cout);
  return 0;
}
