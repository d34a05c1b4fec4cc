// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_JET_FITTING_CURVATURE_ESTIMATOR_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_JET_FITTING_CURVATURE_ESTIMATOR_H

#include <CGAL/Quasiisothermic_layout/internal/Local_jet_fit.h>
#include <CGAL/Quasiisothermic_layout/internal/curvature_estimation.h>
#include <CGAL/Quasiisothermic_layout/internal/vertex_neighbourhoods.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>

#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/tags.h>

#include <boost/graph/graph_traits.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of `Jet_fitting_curvature_estimator`.
struct Jet_fitting_options
{
  /// Degree of the fitted jet, 2 to 4.
  int degree = 4;
  /// The neighbourhood of a vertex: its k-ring...
  int rings = 3;
  /// ...or, when positive, the connected part of the ball of this radius (in mean edge
  /// lengths) around it.
  double radius = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Principal curvatures from `CGAL::Monge_via_jet_fitting` over mesh neighbourhoods.
///
/// CGAL's fitting takes a point range; this class gathers it for every vertex (its k-ring
/// or the connected part of a Euclidean ball, the vertex first, as the fit is centred
/// there), fits a jet of the chosen degree in the PCA frame of the points, and orients the
/// resulting Monge form by the mesh normal (area-weighted face normals), so that
/// curvatures are positive where the surface bends towards the face orientation. A
/// neighbourhood with fewer than twice as many points as the jet has coefficients (border
/// vertices of low valence, a small mesh) is enlarged ring by ring, or by factors of
/// 2^(1/4) in radius, until it has them: a fit that nearly interpolates its points
/// extrapolates wildly at a border vertex (measured: a degree-4 fit over the 3-ring of a
/// valence-3 border vertex of a convex paraboloid found kmin = -5 for 0.24).
///
/// With degree 4 over 3-rings the estimate is accurate on clean meshes; it has no defence
/// against noise (`Adaptive_jet_curvature_estimator` has).
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles only)
/// \tparam ConcurrencyTag `CGAL::Sequential_tag` or `CGAL::Parallel_tag` (TBB)
/// \tparam VertexPointMap a readable vertex point map (default: the internal one)
/// \tparam GeomTraits a model of `Kernel` providing `Vector_3` (default: the point's kernel)
template <class TriangleMesh, class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class VertexPointMap = CGAL::Default, class GeomTraits = CGAL::Default>
class Jet_fitting_curvature_estimator
{
public:
  /// \name Types
  /// @{

  /// The vertex point map: `VertexPointMap`, or the internal one of `TriangleMesh`.
  using Vertex_point_map = typename CGAL::Default::Get<
    VertexPointMap, typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::type;
  /// The point type of the vertex point map.
  using Point_3 = typename boost::property_traits<Vertex_point_map>::value_type;
  /// The kernel: `GeomTraits`, or the kernel of `Point_3`.
  using Geom_traits = typename CGAL::Default::Get<GeomTraits, typename CGAL::Kernel_traits<Point_3>::Kernel>::type;
  /// The vector type of the directions.
  using Vector_3 = typename Geom_traits::Vector_3;
  /// The vertex type of the mesh.
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  /// The estimate at one vertex.
  using Frame = Principal_curvature_frame<Vector_3>;
  /// @}

  /// Prepares the estimation on `tm`, which must outlive the estimator and not change.
  explicit Jet_fitting_curvature_estimator(const TriangleMesh& tm, const Jet_fitting_options& options = {})
    : Jet_fitting_curvature_estimator(tm, options, get(CGAL::vertex_point, tm))
  {}

  /// The same with an explicit vertex point map and traits.
  Jet_fitting_curvature_estimator(const TriangleMesh& tm, const Jet_fitting_options& options, Vertex_point_map vpm,
                                  const Geom_traits& gt = Geom_traits())
    : tm_(tm), vim_(CGAL::get_initialized_vertex_index_map(tm)), options_(options), gt_(gt)
  {
    if(options_.degree < 2 || options_.degree > 4)
      throw std::invalid_argument("jet fitting: the degree must be 2, 3 or 4, got " + std::to_string(options_.degree));
    if(options_.radius == 0 && options_.rings < 1)
      throw std::invalid_argument("jet fitting: needs at least 1 ring, got " + std::to_string(options_.rings));
    if(!(options_.radius >= 0) || !std::isfinite(options_.radius))
      throw std::invalid_argument("jet fitting: the radius must be a non-negative number of edge lengths");
    mesh_ = internal::make_indexed_triangle_mesh(tm, CGAL::parameters::vertex_point_map(vpm).vertex_index_map(vim_),
                                                internal::Vertex_order::morton);
  }

  /// The principal frame at `v`.
  Frame principal_frame(vertex_descriptor v) const
  {
    Scratch s(mesh_);
    return internal::to_frame<Vector_3>(fit_vertex(mesh_.vertex_of_input[get(vim_, v)], s).frame);
  }

  /// The vertices of the neighbourhood that the fit at `v` uses, `v` first.
  std::vector<vertex_descriptor> neighbourhood(vertex_descriptor v) const
  {
    Scratch s(mesh_);
    gather(mesh_.vertex_of_input[get(vim_, v)], s);
    std::vector<vertex_descriptor> by_index(num_vertices(tm_)), result;
    for(vertex_descriptor u : vertices(tm_)) by_index[get(vim_, u)] = u;
    for(int i : s.points) result.push_back(by_index[mesh_.input_vertex[i]]);
    return result;
  }

  /// Estimates the principal curvatures and directions at every vertex and writes them
  /// into the property maps.
  template <class KmaxMap, class KminMap, class DmaxMap, class DminMap>
  Principal_curvature_report estimate_all(KmaxMap kmax, KminMap kmin, DmaxMap dmax, DminMap dmin) const
  {
    internal::Stopwatch watch;
    std::vector<Vertex_result> results(mesh_.number_of_vertices());
    internal::for_each_index<ConcurrencyTag>(
      results.size(), [&] { return Scratch(mesh_); },
      [&](std::size_t i, Scratch& s) { results[i] = fit_vertex(int(i), s); });
    std::vector<internal::Principal_frame_d> frames(results.size());
    Principal_curvature_report report;
    for(std::size_t i = 0; i < results.size(); ++i)
    {
      frames[mesh_.input_vertex[i]] = results[i].frame;
      if(results[i].enlarged) ++report.enlarged_neighbourhoods;
    }
    internal::write_frames<Vector_3>(tm_, vim_, frames, kmax, kmin, dmax, dmin);
    report.method = Principal_curvature_method::jet_fitting;
    report.vertices = results.size();
    report.mean_edge_length = mesh_.mean_edge_length;
    report.degree = options_.degree;
    report.vertices_by_degree[options_.degree] = results.size();
    if(options_.radius > 0) report.radius = report.min_radius = report.max_radius = options_.radius;
    else report.rings = options_.rings;
    report.seconds = watch.seconds();
    return report;
  }

private:
  using Vertex_index_map = typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type;
  using Local_kernel = CGAL::Simple_cartesian<double>;
  using Monge_fitting = CGAL::Monge_via_jet_fitting<Local_kernel>;

  struct Scratch
  {
    explicit Scratch(const internal::Indexed_triangle_mesh& m) : gatherer(m) {}
    internal::Neighbourhood_gatherer gatherer;
    std::vector<int> points;
    std::vector<Local_kernel::Point_3> coordinates;
  };

  struct Vertex_result
  {
    internal::Principal_frame_d frame;
    bool enlarged = false;
  };

  // The neighbourhood of v with at least twice as many points as the jet has
  // coefficients (or all it can reach, if that is still enough for a fit); returns whether
  // it had to be enlarged.
  bool gather(int v, Scratch& s) const
  {
    const std::size_t coefficients = std::size_t(internal::jet_size(options_.degree));
    const std::size_t needed = 2 * coefficients;
    bool enlarged = false;
    if(options_.radius > 0)
    {
      double radius = options_.radius * mesh_.mean_edge_length;
      const int seed[1] = {v};
      s.gatherer.start_ball(mesh_.points[v], seed, s.points);
      s.gatherer.grow_to(radius, s.points);
      while(s.points.size() < needed && !s.gatherer.exhausted())
      {
        enlarged = true;
        radius *= std::pow(2.0, 0.25);
        s.gatherer.grow_to(radius, s.points);
      }
    }
    else
    {
      int rings = options_.rings;
      s.gatherer.k_ring(v, rings, s.points);
      std::size_t previous = s.points.size();
      while(s.points.size() < needed)
      {
        enlarged = true;
        s.gatherer.k_ring(v, ++rings, s.points);
        if(s.points.size() == previous) break;
        previous = s.points.size();
      }
    }
    if(s.points.size() <= coefficients)
      throw std::invalid_argument("jet fitting: the mesh part around vertex " + std::to_string(mesh_.input_vertex[v]) +
                                  " has only " + std::to_string(s.points.size()) + " vertices, a degree-" +
                                  std::to_string(options_.degree) + " jet needs more than " +
                                  std::to_string(coefficients));
    return enlarged;
  }

  Vertex_result fit_vertex(int v, Scratch& s) const
  {
    Vertex_result result;
    result.enlarged = gather(v, s);
    s.coordinates.clear();
    for(int u : s.points)
    {
      const Eigen::Vector3d& p = mesh_.points[u];
      s.coordinates.emplace_back(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3d n = mesh_.vertex_normal(v);
    if(n.squaredNorm() == 0)
      throw std::invalid_argument("jet fitting: vertex " + std::to_string(mesh_.input_vertex[v]) +
                                  " has no normal (its triangles have no area)");
    Monge_fitting fitting;
    typename Monge_fitting::Monge_form form =
      fitting(s.coordinates.begin(), s.coordinates.end(), std::size_t(options_.degree), 2);
    form.comply_wrt_given_normal(Local_kernel::Vector_3(n.x(), n.y(), n.z()));
    auto to_eigen = [](const Local_kernel::Vector_3& w) { return Eigen::Vector3d(w.x(), w.y(), w.z()); };
    result.frame.kmax = form.principal_curvatures(0);
    result.frame.kmin = form.principal_curvatures(1);
    result.frame.normal = to_eigen(form.normal_direction()).normalized();
    result.frame.dmax = to_eigen(form.maximal_principal_direction()).normalized();
    result.frame.dmin = result.frame.dmax.cross(result.frame.normal);
    return result;
  }

  const TriangleMesh& tm_;
  Vertex_index_map vim_;
  Jet_fitting_options options_;
  Geom_traits gt_;
  internal::Indexed_triangle_mesh mesh_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_JET_FITTING_CURVATURE_ESTIMATOR_H
