// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// S-isothermic optimisation of a quad mesh with an energy of the user's own: one vertex
// of the panel layout is pinned (say, where a column stands), and the optimiser must keep
// it exactly there while making every quad planar with an incircle and the incircles of
// neighbouring quads touching, near the input surface.
//
//   optimize_s_isothermic [reference.off]
//
// The quad mesh is a curvature-line grid of Enneper's surface, sampled from its isothermic
// chart; the reference surface is the bundled triangulation of the same surface.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point_3>;
namespace QL = CGAL::Quasiisothermic_layout;

// A model of LeastSquaresEnergy: the offset of one vertex from a target point, over a
// length scale. Coordinate k of vertex v is variable 3 v.idx() + k.
struct Pinned_vertex_energy
{
  using Category = QL::Least_squares_energy_tag;

  std::size_t vertex;
  Point_3 target;
  double inverse_length;

  std::size_t number_of_residuals() const { return 3; }

  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, QL::Jacobian_triplets* jacobian) const
  {
    for(std::size_t k = 0; k < 3; ++k)
    {
      r[Eigen::Index(k)] = inverse_length * (x[Eigen::Index(3 * vertex + k)] - target[int(k)]);
      if(jacobian) jacobian->add(k, 3 * vertex + k, inverse_length);
    }
  }
};

// Enneper's surface in isothermic (conformal curvature-line) coordinates.
Point_3 enneper(double s, double t)
{
  return Point_3(s - s * s * s / 3 + s * t * t, -t + t * t * t / 3 - s * s * t, s * s - t * t);
}

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : std::string(QISO_EXAMPLE_DATA) + "/enneper.off";
  Mesh reference;
  if(!CGAL::IO::read_polygon_mesh(path, reference) || is_empty(reference))
  {
    std::cerr << "cannot read " << path << '\n';
    return EXIT_FAILURE;
  }

  // The square lattice of step h in (s, t), keeping the cells inside the disk of radius
  // 1.15 (the bundled mesh covers radius 1.2).
  const double h = 0.11, radius = 1.15;
  const int n = int(std::ceil(radius / h));
  Mesh quads;
  std::map<std::pair<int, int>, Mesh::Vertex_index> lattice;
  auto vertex = [&](int i, int j) {
    auto it = lattice.find({i, j});
    if(it == lattice.end()) it = lattice.emplace(std::make_pair(i, j), quads.add_vertex(enneper(i * h, j * h))).first;
    return it->second;
  };
  auto inside = [&](int i, int j) { return std::hypot(i * h, j * h) <= radius; };
  for(int i = -n; i < n; ++i)
    for(int j = -n; j < n; ++j)
      if(inside(i, j) && inside(i + 1, j) && inside(i + 1, j + 1) && inside(i, j + 1))
        quads.add_face(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1));

  // Pin the lattice vertex at (s, t) = (5h, 2h) where it is.
  const Mesh::Vertex_index pinned = vertex(5, 2);
  const Point_3 column = quads.point(pinned);

  QL::S_isothermic_options options;
  options.additional_energies.add(Pinned_vertex_energy{std::size_t(pinned.idx()), column, 1.0 / h}, 1.0,
                                  QL::Term_role::constraint, "pinned vertex");
  const QL::S_isothermic_report report = QL::optimize_s_isothermic(quads, reference, options);

  const double moved = std::sqrt(CGAL::squared_distance(quads.point(pinned), column));
  std::cout << report.quads << " quads, " << report.inner_quads << " inner\n"
            << "residuals on inner quads (relative to the local edge length), before -> after:\n"
            << "  planarity " << report.before.planarity.max << " -> " << report.after.planarity.max << '\n'
            << "  incircle  " << report.before.incircle.max << " -> " << report.after.incircle.max << '\n'
            << "  touch     " << report.before.touch.max << " -> " << report.after.touch.max << '\n'
            << "largest distance to the input: " << report.max_distance_after << " of the bounding-box diagonal\n"
            << "pinned vertex moved by " << moved << '\n'
            << report.optimization.iterations << " Levenberg-Marquardt iterations (" << report.optimization.stop_reason
            << "), " << report.faces_with_incircle << " of " << report.faces << " faces have an incircle\n"
            << "energy per iteration:";
  for(double e : report.optimization.energy_history) std::cout << ' ' << e;
  std::cout << '\n';

  const bool ok = report.optimization.converged && moved <= 1e-9 * h && report.faces_with_incircle == report.faces;
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
