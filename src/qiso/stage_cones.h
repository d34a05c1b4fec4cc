// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The cone and seamless steps of qiso's layout stage: the automatic cones of --cones auto
// (the singularities of the curvature line field, reconciled with the Gauss-Bonnet
// requirement of the boundary angles), and the seamless correction of the layout onto the
// integer grid. Both read the named property maps the earlier steps leave on the mesh and
// return the report section they produce.

#ifndef QISO_STAGE_CONES_H
#define QISO_STAGE_CONES_H

#include "pipeline.h"

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/place_cones_at_umbilics.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace qiso {

/// The cones of --cones auto and what their detection did (the report's "cones"/"detection").
struct Detected_cones
{
  std::vector<CGAL::Quasiisothermic_layout::Cone<Mesh::Vertex_index>> cones;
  Json report = Json::object();
};

namespace internal {

template <class Key, class Value>
Mesh::Property_map<Key, Value> required_map(const Mesh& mesh, const std::string& name, const std::string& who)
{
  const auto [map, found] = mesh.property_map<Key, Value>(name);
  if(!found) throw std::runtime_error(who + " needs '" + name + "' from an earlier stage, which did not run");
  return map;
}

/// The curvature maps of the curvature stage, which vertices inserted later must get too.
struct Curvature_maps
{
  Mesh::Property_map<Mesh::Vertex_index, double> kmax, kmin;
  Mesh::Property_map<Mesh::Vertex_index, Kernel::Vector_3> dmax;
  Mesh::Property_map<Mesh::Vertex_index, Kernel::Vector_3> dmin; // valid when have_dmin
  bool have_dmin = false;
  Mesh::Property_map<Mesh::Edge_index, double> alpha;

  /// The maps of `mesh`; throws naming `who` when one is missing.
  Curvature_maps(Mesh& mesh, const std::string& who)
    : kmax(required_map<Mesh::Vertex_index, double>(mesh, "v:kmax", who)),
      kmin(required_map<Mesh::Vertex_index, double>(mesh, "v:kmin", who)),
      dmax(required_map<Mesh::Vertex_index, Kernel::Vector_3>(mesh, "v:dmax", who)),
      alpha(required_map<Mesh::Edge_index, double>(mesh, "e:alpha", who))
  {
    std::tie(dmin, have_dmin) = mesh.property_map<Mesh::Vertex_index, Kernel::Vector_3>("v:dmin");
  }

  /// "e:alpha" of the edges numbered from `old_edges` on, from the vertex directions.
  void set_alpha_of_new_edges(const Mesh& mesh, std::size_t old_edges)
  {
    std::vector<double> all(mesh.number_of_edges(), 0.0);
    CGAL::Quasiisothermic_layout::compute_curvature_line_angles(mesh, dmax, CGAL::make_property_map(all));
    for(std::size_t e = old_edges; e < mesh.number_of_edges(); ++e) alpha[Mesh::Edge_index(Mesh::size_type(e))] = all[e];
  }
};

/// Curvature data at the vertices that place_cones_at_umbilics() inserted, interpolated
/// from the corners of their triangles ("v:kmax", "v:kmin" affinely; "v:dmax" as a line, on
/// doubled angles in the triangle's plane; "v:dmin" = dmax x n when present), and "e:alpha"
/// of the new edges (those numbered from `old_edges` on) from the vertex directions.
template <class Inserted>
void interpolate_curvature_to_inserted_vertices(Mesh& mesh, const std::vector<Inserted>& inserted, std::size_t old_edges)
{
  Curvature_maps maps(mesh, "cone placement");
  auto& kmax = maps.kmax;
  auto& kmin = maps.kmin;
  auto& dmax = maps.dmax;
  for(const Inserted& i : inserted)
  {
    const Kernel::Point_3 &a = mesh.point(i.corners[0]), &b = mesh.point(i.corners[1]), &c = mesh.point(i.corners[2]);
    Kernel::Vector_3 n = CGAL::cross_product(b - a, c - a);
    n = n / std::sqrt(n.squared_length());
    const Kernel::Vector_3 e1 = (b - a) / std::sqrt((b - a).squared_length()), e2 = CGAL::cross_product(n, e1);
    double k1 = 0, k2 = 0, re = 0, im = 0;
    for(int k = 0; k < 3; ++k)
    {
      const Mesh::Vertex_index v = i.corners[std::size_t(k)];
      const double w = i.weights[std::size_t(k)];
      k1 += w * kmax[v];
      k2 += w * kmin[v];
      const double angle = std::atan2(dmax[v] * e2, dmax[v] * e1);
      re += w * std::cos(2 * angle);
      im += w * std::sin(2 * angle);
    }
    const double angle = 0.5 * std::atan2(im, re);
    kmax[i.vertex] = k1;
    kmin[i.vertex] = k2;
    dmax[i.vertex] = std::cos(angle) * e1 + std::sin(angle) * e2;
    if(maps.have_dmin) maps.dmin[i.vertex] = CGAL::cross_product(dmax[i.vertex], n);
  }
  maps.set_alpha_of_new_edges(mesh, old_edges);
}

} // namespace internal

/// The cones for --cones auto: one per singularity of the maximal curvature line field of
/// "v:kmax", "v:kmin", "v:dmax", with the total that the boundary angles of "e:alpha" require.
/// With --cone-placement umbilic, each cone whose umbilic was located moves onto a vertex
/// inserted there (the mesh changes; the curvature maps are interpolated to the new vertex).
/// `settings` are the lengths of the detection (the layout stage coarsens them on folds).
using Cone_detection_parameters = CGAL::Quasiisothermic_layout::Curvature_line_singularity_parameters;
inline Detected_cones detect_cones_for_pipeline(Pipeline& p,
                                                const Cone_detection_parameters& settings = Cone_detection_parameters())
{
  namespace QL = CGAL::Quasiisothermic_layout;
  Mesh& mesh = p.input.mesh;
  const std::string who = "automatic cone detection";
  const auto kmax = internal::required_map<Mesh::Vertex_index, double>(mesh, "v:kmax", who);
  const auto kmin = internal::required_map<Mesh::Vertex_index, double>(mesh, "v:kmin", who);
  const auto dmax = internal::required_map<Mesh::Vertex_index, Kernel::Vector_3>(mesh, "v:dmax", who);
  const auto alpha = internal::required_map<Mesh::Edge_index, double>(mesh, "e:alpha", who);

  Stopwatch watch;
  std::vector<double> theta(mesh.number_of_vertices(), 0.0);
  const QL::Boundary_angles_summary boundary =
    QL::compute_boundary_angles(mesh, alpha, CGAL::make_property_map(theta));
  const auto found =
    QL::detect_curvature_line_cones(mesh, kmax, kmin, dmax, alpha, boundary.required_cone_curvature_over_pi, settings);

  Detected_cones d;
  d.cones = found.cones;
  Json& r = d.report;
  Json placement = Json::object();
  placement["method"] = p.options.cone_placement;
  if(p.options.cone_placement == "umbilic")
  {
    const std::size_t old_edges = mesh.number_of_edges();
    const auto placed = QL::place_cones_at_umbilics(mesh, d.cones, found.umbilics);
    internal::interpolate_curvature_to_inserted_vertices(mesh, placed.inserted, old_edges);
    std::sort(d.cones.begin(), d.cones.end(), [](const auto& x, const auto& y) { return x.vertex < y.vertex; });
    placement["located_umbilics"] = found.umbilics.size();
    placement["inserted_vertices"] = placed.inserted.size();
    placement["face_splits"] = placed.face_splits;
    placement["edge_splits"] = placed.edge_splits;
    placement["moved_to_corner"] = placed.moved_to_corner;
    placement["kept"] = placed.kept;
  }
  r["required_curvature_over_pi"] = boundary.required_cone_curvature_over_pi;
  r["total_curvature_over_pi"] = QL::total_curvature_over_pi(found.cones);
  // Gauss-Bonnet of the layout metric (paper eq. 5) with these cones: round-off.
  r["gauss_bonnet_residual"] = QL::total_curvature_over_pi(found.cones) * QL::internal::pi + boundary.boundary_curvature -
                               2 * QL::internal::pi * boundary.euler_characteristic;
  r["field_singularities"] = found.field.singularities.size();
  r["field_total_twice_index"] = found.field.total_twice_index;
  r["field_interior_twice_index"] = found.field.interior_twice_index;
  r["cancelled"] = found.cancelled;
  r["moved_inwards"] = found.moved_inwards;
  r["relocated_to_umbilic"] = found.relocated;
  r["moved_to_higher_valence"] = found.moved_to_higher_valence;
  r["removed_to_fit_boundary"] = found.removed;
  r["added_to_fit_boundary"] = found.added;
  // How well the field is defined at all: on a nearly umbilic surface (a sphere) its
  // directions, and so its singularities, follow the estimation noise.
  double anisotropy = 0, magnitude = 0;
  for(auto v : mesh.vertices())
  {
    anisotropy += std::abs(kmax[v] - kmin[v]);
    magnitude += std::abs(kmax[v]) + std::abs(kmin[v]);
  }
  const double relative_anisotropy = magnitude > 0 ? anisotropy / magnitude : 0;
  r["relative_anisotropy"] = relative_anisotropy;
  if(relative_anisotropy < 0.1)
    r["note"] = "the surface is nearly umbilic: its curvature lines are ill-defined and the cones follow the "
                "noise of the estimate; give them with --cones FILE";
  r["smoothing_length"] = settings.smoothing_length;
  r["cancellation_radius"] = settings.cancellation_radius;
  r["localisation_radius"] = settings.localisation_radius;
  r["smoothing_iterations"] = found.field.smoothing_iterations;
  r["placement"] = std::move(placement);
  r["seconds"] = watch.seconds();
  return d;
}

namespace internal {

/// Refits the log scale factors u to the corrected layout, in least squares over the
/// edges: u_i + u_j = 2 log(|uv edge| / |surface edge|). Returns the RMS residual.
inline double refit_log_scale(Mesh& mesh, const Mesh::Property_map<Mesh::Halfedge_index, Kernel::Point_2>& uv,
                              Mesh::Property_map<Mesh::Vertex_index, double>& log_scale)
{
  const int n = int(mesh.number_of_vertices());
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  std::vector<std::array<double, 3>> equations; // i, j, right side
  for(auto e : mesh.edges())
  {
    auto h = mesh.halfedge(e);
    if(mesh.is_border(h)) h = mesh.opposite(h);
    const auto &p = uv[mesh.prev(h)], &q = uv[h];
    const double flat = std::hypot(q.x() - p.x(), q.y() - p.y());
    const double surface = std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    if(!(flat > 0) || !(surface > 0)) continue;
    const int i = int(mesh.source(h)), j = int(mesh.target(h));
    const double rhs = 2 * std::log(flat / surface);
    equations.push_back({double(i), double(j), rhs});
    for(int a : {i, j})
    {
      b[a] += rhs;
      for(int c : {i, j}) triplets.emplace_back(a, c, 1.0);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  // A sums [1 1; 1 1] over the edges (the signless Laplacian of the edge graph): positive
  // definite, as a triangle mesh is not bipartite, and well conditioned, as every vertex
  // lies on triangles (odd cycles) of its own. Conjugate gradients from the conformal
  // factors, which the correction changes little, converge in a few dozen steps; a direct
  // solve is the fallback.
  Eigen::VectorXd u(n);
  for(auto v : mesh.vertices()) u[int(v)] = log_scale[v];
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-13);
  cg.setMaxIterations(std::max(200, n / 100));
  cg.compute(A);
  if(cg.info() == Eigen::Success) u = cg.solveWithGuess(b, u);
  if(cg.info() != Eigen::Success || !u.allFinite())
  {
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if(ldlt.info() != Eigen::Success) throw std::runtime_error("the log scale of the seamless layout cannot be fitted");
    u = ldlt.solve(b);
  }
  double sum = 0;
  for(const auto& [i, j, rhs] : equations)
  {
    const double r = u[int(i)] + u[int(j)] - rhs;
    sum += r * r;
  }
  for(auto v : mesh.vertices()) log_scale[v] = u[int(v)];
  return equations.empty() ? 0 : std::sqrt(sum / double(equations.size()));
}

} // namespace internal

/// The seamless correction of the layout "h:uv" with the cut graph "e:seam" and the cones
/// p.cones, in place; "v:log_scale" is refitted to it when present. Returns the report's
/// "seamless" section. Throws (with a one-line reason) when the layout and the cut graph do
/// not fit together.
inline Json make_layout_seamless(Pipeline& p)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  Mesh& mesh = p.input.mesh;
  const std::string who = "the seamless correction";
  auto uv = internal::required_map<Mesh::Halfedge_index, Kernel::Point_2>(mesh, "h:uv", who);
  const auto seam = internal::required_map<Mesh::Edge_index, bool>(mesh, "e:seam", who);

  Stopwatch watch;
  const QL::Seamless_layout_report s = QL::make_seamless(mesh, uv, seam, p.cones);
  Json r = Json::object();
  r["cut_edges"] = s.seam_edges;
  r["transitions"] = s.transitions;
  r["cones_on_half_integer_points"] = s.cones;
  r["rounded_translations"] = s.rounded_translations;
  r["max_seam_defect_before"] = s.max_seam_defect_before;
  r["max_seam_defect"] = s.max_seam_defect;
  r["max_rotation_defect_before"] = s.max_rotation_defect_before;
  r["max_cone_offset"] = s.max_cone_offset;
  r["boundary_directions_exact"] = s.boundary_directions_exact;
  r["max_boundary_direction_change"] = s.max_boundary_direction_change;
  r["max_displacement"] = s.max_displacement;
  r["mean_conformal_distortion"] = s.mean_conformal_distortion;
  r["max_conformal_distortion"] = s.max_conformal_distortion;
  r["max_rotation"] = s.max_rotation;
  r["min_scale"] = s.min_scale;
  r["max_scale"] = s.max_scale;
  r["flipped_triangles_before"] = s.flipped_triangles_before;
  r["flipped_triangles"] = s.flipped_triangles;
  r["unfolding_rounds"] = s.unfolding_rounds;
  const auto [log_scale, have_log_scale] = mesh.property_map<Mesh::Vertex_index, double>("v:log_scale");
  if(have_log_scale && s.seam_edges > 0)
  {
    auto u = log_scale;
    r["log_scale_refit_rms"] = internal::refit_log_scale(mesh, uv, u);
  }
  r["seconds"] = watch.seconds();
  return r;
}

} // namespace qiso

#endif // QISO_STAGE_CONES_H
