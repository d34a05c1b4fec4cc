// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_NORMAL_CYCLE_CURVATURE_ESTIMATOR_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_NORMAL_CYCLE_CURVATURE_ESTIMATOR_H

#include <CGAL/Quasiisothermic_layout/internal/Local_jet_fit.h>
#include <CGAL/Quasiisothermic_layout/internal/ball_intersection.h>
#include <CGAL/Quasiisothermic_layout/internal/curvature_estimation.h>
#include <CGAL/Quasiisothermic_layout/internal/vertex_neighbourhoods.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>

#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/tags.h>

#include <Eigen/Core>

#include <boost/graph/graph_traits.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of `Normal_cycle_curvature_estimator`.
struct Normal_cycle_options
{
  /// Radius of the averaging ball in mean edge lengths; 0 (the default) means 4, the
  /// best compromise measured on the package's reference surfaces between the
  /// discretisation error of small balls and the smoothing of large ones.
  double radius = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The curvature tensor of the normal cycle (Cohen-Steiner and Morvan, "Restricted
/// Delaunay triangulations and normal cycle", 2003), averaged over a ball: the estimator
/// the paper uses for its curvature lines.
///
/// Over a ball B of radius r around a point, the tensor is
/// \f$T = \frac{1}{|B \cap S|} \sum_e \beta(e)\, |e \cap B|\, \bar e \bar e^T\f$, summed
/// over the edges e of the mesh, with \f$\beta(e)\f$ the signed dihedral angle (positive
/// where the surface bends towards its normal), \f$|e \cap B|\f$ the length of the edge
/// inside the ball, \f$\bar e\f$ the unit edge vector and \f$|B \cap S|\f$ the area of the
/// surface inside the ball. Both measures are exact (segment and triangle against the
/// ball). Near the border the ball is the part that lies on the surface: border edges
/// carry no dihedral angle and the area counts only the triangles there are. The surface
/// in the ball is the part connected to the centre through vertices inside the ball.
///
/// An edge bends the surface across itself, so T has the eigenvalue \f$k_{max}\f$ along
/// \f$d_{min}\f$ and \f$k_{min}\f$ along \f$d_{max}\f$; both are read in the tangent plane
/// of the area-weighted normal of the triangles in the ball. The tensor is evaluated at
/// vertices and at edge midpoints (the paper's choice for its per-edge angles).
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` (triangles only)
/// \tparam ConcurrencyTag `CGAL::Sequential_tag` or `CGAL::Parallel_tag` (TBB)
/// \tparam VertexPointMap a readable vertex point map (default: the internal one)
/// \tparam GeomTraits a model of `Kernel` providing `Vector_3` (default: the point's kernel)
template <class TriangleMesh, class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class VertexPointMap = CGAL::Default, class GeomTraits = CGAL::Default>
class Normal_cycle_curvature_estimator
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
  /// The edge type of the mesh.
  using edge_descriptor = typename boost::graph_traits<TriangleMesh>::edge_descriptor;
  /// The estimate at one vertex.
  using Frame = Principal_curvature_frame<Vector_3>;
  /// @}

  /// Prepares the estimation on `tm`, which must outlive the estimator and not change.
  explicit Normal_cycle_curvature_estimator(const TriangleMesh& tm, const Normal_cycle_options& options = {})
    : Normal_cycle_curvature_estimator(tm, options, get(CGAL::vertex_point, tm))
  {}

  /// The same with an explicit vertex point map and traits.
  Normal_cycle_curvature_estimator(const TriangleMesh& tm, const Normal_cycle_options& options, Vertex_point_map vpm,
                                   const Geom_traits& gt = Geom_traits())
    : tm_(tm), vim_(CGAL::get_initialized_vertex_index_map(tm)), gt_(gt)
  {
    if(!(options.radius >= 0) || !std::isfinite(options.radius))
      throw std::invalid_argument("normal cycle: the radius must be a non-negative number of edge lengths");
    mesh_ = internal::make_indexed_triangle_mesh(tm, CGAL::parameters::vertex_point_map(vpm).vertex_index_map(vim_),
                                                internal::Vertex_order::morton);
    radius_in_edge_lengths_ = options.radius > 0 ? options.radius : 4.0;
    radius_ = radius_in_edge_lengths_ * mesh_.mean_edge_length;
    dihedral_angles_.resize(mesh_.number_of_edges());
    for(std::size_t e = 0; e < dihedral_angles_.size(); ++e) dihedral_angles_[e] = dihedral_angle(int(e));
  }

  /// The radius of the averaging ball, in mesh units.
  double radius() const { return radius_; }

  /// The principal frame at vertex `v`.
  Frame principal_frame(vertex_descriptor v) const
  {
    Scratch s(mesh_);
    const int i = mesh_.vertex_of_input[get(vim_, v)];
    const int seed[1] = {i};
    return internal::to_frame<Vector_3>(tensor_frame(mesh_.points[i], seed, s));
  }

  /// The principal frame at the midpoint of edge `e`.
  Frame principal_frame(edge_descriptor e) const
  {
    Scratch s(mesh_);
    const int a = mesh_.vertex_of_input[get(vim_, source(halfedge(e, tm_), tm_))];
    const int b = mesh_.vertex_of_input[get(vim_, target(halfedge(e, tm_), tm_))];
    const int seeds[2] = {a, b};
    return internal::to_frame<Vector_3>(tensor_frame(0.5 * (mesh_.points[a] + mesh_.points[b]), seeds, s));
  }

  /// Estimates the principal curvatures and directions at every vertex and writes them
  /// into the property maps.
  template <class KmaxMap, class KminMap, class DmaxMap, class DminMap>
  Principal_curvature_report estimate_all(KmaxMap kmax, KminMap kmin, DmaxMap dmax, DminMap dmin) const
  {
    internal::Stopwatch watch;
    std::vector<internal::Principal_frame_d> frames(mesh_.number_of_vertices());
    internal::for_each_index<ConcurrencyTag>(
      frames.size(), [&] { return Scratch(mesh_); },
      [&](std::size_t i, Scratch& s) {
        const int seed[1] = {int(i)};
        frames[mesh_.input_vertex[i]] = tensor_frame(mesh_.points[i], seed, s);
      });
    internal::write_frames<Vector_3>(tm_, vim_, frames, kmax, kmin, dmax, dmin);
    Principal_curvature_report report;
    report.method = Principal_curvature_method::normal_cycle;
    report.vertices = frames.size();
    report.mean_edge_length = mesh_.mean_edge_length;
    report.radius = report.min_radius = report.max_radius = radius_in_edge_lengths_;
    report.seconds = watch.seconds();
    return report;
  }

  /// Estimates the direction of maximal curvature at the midpoint of every edge and
  /// writes it into `edge_dmax` (a writable property map from edges to `Vector_3`).
  template <class EdgeDirectionMap>
  void estimate_all_edges(EdgeDirectionMap edge_dmax) const
  {
    std::vector<Eigen::Vector3d> directions(mesh_.number_of_edges());
    internal::for_each_index<ConcurrencyTag>(
      directions.size(), [&] { return Scratch(mesh_); },
      [&](std::size_t e, Scratch& s) {
        const auto& ends = mesh_.edge_vertices[e];
        const int seeds[2] = {ends[0], ends[1]};
        directions[e] = tensor_frame(0.5 * (mesh_.points[ends[0]] + mesh_.points[ends[1]]), seeds, s).dmax;
      });
    internal::for_each_edge_with_id(tm_, CGAL::parameters::default_values(), [&](edge_descriptor e, std::size_t i) {
      put(edge_dmax, e, internal::to_vector<Vector_3>(directions[i]));
    });
  }

private:
  using Vertex_index_map = typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type;

  struct Scratch
  {
    explicit Scratch(const internal::Indexed_triangle_mesh& m) : gatherer(m) {}
    internal::Neighbourhood_gatherer gatherer;
    std::vector<int> vertices, faces, edges;
  };

  // The signed dihedral angle at edge e: positive where the surface bends towards its
  // normal (the face orientation), zero on the border.
  double dihedral_angle(int e) const
  {
    if(mesh_.is_border_edge(e)) return 0;
    const Eigen::Vector3d n0 = mesh_.face_area_normal(mesh_.edge_sides[std::size_t(e)][0] / 3).normalized();
    const Eigen::Vector3d n1 = mesh_.face_area_normal(mesh_.edge_sides[std::size_t(e)][1] / 3).normalized();
    const auto& ends = mesh_.edge_vertices[std::size_t(e)];
    const Eigen::Vector3d along = (mesh_.points[std::size_t(ends[1])] - mesh_.points[std::size_t(ends[0])]).normalized();
    return std::atan2(-n0.cross(n1).dot(along), n0.dot(n1));
  }

  template <class SeedRange>
  internal::Principal_frame_d tensor_frame(const Eigen::Vector3d& centre, const SeedRange& seeds, Scratch& s) const
  {
    s.gatherer.start_ball(centre, seeds, s.vertices);
    s.gatherer.grow_to(radius_, s.vertices);
    s.gatherer.incident_faces(s.vertices, s.faces);
    s.gatherer.edges_of(s.faces, s.edges);

    double area = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for(int f : s.faces)
    {
      const auto& c = mesh_.corner_vertex[std::size_t(f)];
      const double a = internal::triangle_area_in_ball(mesh_.points[std::size_t(c[0])], mesh_.points[std::size_t(c[1])],
                                                       mesh_.points[std::size_t(c[2])], centre, radius_);
      if(a == 0) continue;
      area += a;
      normal += a * mesh_.face_area_normal(f).normalized();
    }
    if(!(area > 0) || normal.squaredNorm() == 0)
      throw std::invalid_argument("normal cycle: no surface inside the ball around vertex " +
                                  std::to_string(mesh_.input_vertex[*std::begin(seeds)]));
    normal.normalize();

    Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
    for(int e : s.edges)
    {
      const double beta = dihedral_angles_[e];
      if(beta == 0) continue;
      const Eigen::Vector3d& a = mesh_.points[mesh_.edge_vertices[e][0]];
      const Eigen::Vector3d& b = mesh_.points[mesh_.edge_vertices[e][1]];
      const double length = internal::segment_length_in_ball(a, b, centre, radius_);
      if(length == 0) continue;
      const Eigen::Vector3d direction = (b - a).normalized();
      tensor += (beta * length) * direction * direction.transpose();
    }
    tensor /= area;

    // The tangent part, and its eigenvectors: kmax along dmin, kmin along dmax.
    const internal::Local_frame frame = internal::Local_frame::from_normal(centre, normal);
    const double t11 = frame.e1.dot(tensor * frame.e1), t12 = frame.e1.dot(tensor * frame.e2),
                 t22 = frame.e2.dot(tensor * frame.e2);
    const double mean = 0.5 * (t11 + t22), half_difference = 0.5 * (t11 - t22);
    const double spread = std::hypot(half_difference, t12);
    const double phi = 0.5 * std::atan2(t12, half_difference); // eigenvector of the larger eigenvalue
    internal::Principal_frame_d f;
    f.kmax = mean + spread;
    f.kmin = mean - spread;
    f.normal = normal;
    f.dmin = std::cos(phi) * frame.e1 + std::sin(phi) * frame.e2;
    f.dmax = f.normal.cross(f.dmin); // then dmax x normal = dmin
    return f;
  }

  const TriangleMesh& tm_;
  Vertex_index_map vim_;
  Geom_traits gt_;
  internal::Indexed_triangle_mesh mesh_;
  std::vector<double> dihedral_angles_;
  double radius_in_edge_lengths_ = 4;
  double radius_ = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_NORMAL_CYCLE_CURVATURE_ESTIMATOR_H
