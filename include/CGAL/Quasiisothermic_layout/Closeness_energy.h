// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CLOSENESS_ENERGY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CLOSENESS_ENERGY_H

#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/internal/element_residuals.h>

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Kernel/global_functions.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Closeness of a polygon mesh to a reference triangle surface (the input of the
/// pipeline): per vertex, the vector from the closest point of the reference to the
/// vertex, over the mean length of the edges at the vertex in the mesh given to the
/// constructor. Border vertices that start close to the reference's border (see
/// `boundary_curve_distance`) measure instead the vector from the closest point of the
/// border polyline, so that they stay on the border curve of the input.
///
/// The closest points come from CGAL AABB trees. The Jacobian is the exact derivative of
/// the vector \f$x - c(x)\f$: \f$nn^T\f$ when the closest point \f$c\f$ lies inside a triangle of
/// normal \f$n\f$ (a point-to-plane residual: the vertex slides freely along the surface),
/// \f$I - tt^T\f$ on an edge of direction \f$t\f$, the identity at a vertex.
///
/// The variables are those of `Planarity_energy`: coordinate \f$k\f$ of vertex \f$v\f$ is
/// `x[3 * get(vertex_index_map, v) + k]`, and residuals \f$3i, 3i+1, 3i+2\f$ belong to the
/// vertex of index \f$i\f$. Copies share the trees.
///
/// \tparam GeomTraits a model of `AABBGeomTraits` (e.g. a CGAL kernel) whose `Point_3` can
///         be built from three doubles
///
/// \cgalModels `LeastSquaresEnergy`
template <class GeomTraits>
class Closeness_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;
  /// \name Types of the kernel `GeomTraits`
  /// @{
  using Point_3 = typename GeomTraits::Point_3;       ///< point
  using Vector_3 = typename GeomTraits::Vector_3;     ///< vector
  using Triangle_3 = typename GeomTraits::Triangle_3; ///< triangle of the reference surface
  using Segment_3 = typename GeomTraits::Segment_3;   ///< segment of its border curve
  /// @}

  /// \tparam PolygonMesh a model of `FaceListGraph`
  /// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
  /// \param pm the mesh whose vertices are the variables, at their initial positions
  /// \param reference the surface to stay close to
  /// \param boundary_curve_distance border vertices of `pm` at most this many local edge
  ///        lengths away from the border of `reference` follow that border; a negative
  ///        value ties none to it
  /// \param np_pm optional `vertex_point_map` and `vertex_index_map` of `pm`
  /// \param np_reference optional `vertex_point_map` of `reference`
  template <class PolygonMesh, class TriangleMesh, class NamedParameters1 = parameters::Default_named_parameters,
            class NamedParameters2 = parameters::Default_named_parameters>
  Closeness_energy(const PolygonMesh& pm, const TriangleMesh& reference, double boundary_curve_distance = 0.05,
                   const NamedParameters1& np_pm = parameters::default_values(),
                   const NamedParameters2& np_reference = parameters::default_values())
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    const auto vpm = choose_parameter(get_parameter(np_pm, internal_np::vertex_point), get_const_property_map(vertex_point, pm));
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np_pm);
    const auto rpm = choose_parameter(get_parameter(np_reference, internal_np::vertex_point),
                                      get_const_property_map(vertex_point, reference));
    auto to_point = [](const auto& p) {
      return Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    };

    auto data = std::make_shared<Trees>();
    for(auto f : faces(reference))
    {
      std::vector<Point_3> corners;
      for(auto v : vertices_around_face(halfedge(f, reference), reference)) corners.push_back(to_point(get(rpm, v)));
      if(corners.size() != 3)
        throw std::invalid_argument("Closeness_energy: the reference surface has a face with " +
                                    std::to_string(corners.size()) + " vertices; it must be triangulated");
      data->triangles.emplace_back(corners[0], corners[1], corners[2]);
    }
    if(data->triangles.empty()) throw std::invalid_argument("Closeness_energy: the reference surface has no face");
    for(auto h : halfedges(reference))
      if(is_border(h, reference))
        data->segments.emplace_back(to_point(get(rpm, source(h, reference))), to_point(get(rpm, target(h, reference))));
    data->surface.insert(data->triangles.begin(), data->triangles.end());
    data->surface.build();
    data->surface.accelerate_distance_queries();
    if(!data->segments.empty())
    {
      data->curve.insert(data->segments.begin(), data->segments.end());
      data->curve.build();
      data->curve.accelerate_distance_queries();
    }
    trees_ = data;

    const std::vector<double> length = internal::local_edge_lengths(pm, vpm, vim, "Closeness_energy");
    const std::size_t n = length.size();
    inverse_scale_.resize(n);
    for(std::size_t i = 0; i < n; ++i) inverse_scale_[i] = 1.0 / length[i];
    on_curve_.assign(n, 0);

    if(boundary_curve_distance >= 0 && !data->segments.empty())
      for(auto v : vertices(pm))
      {
        if(!is_border(v, pm)) continue;
        const std::size_t i = std::size_t(get(vim, v));
        const double d = std::sqrt(CGAL::to_double(data->curve.squared_distance(to_point(get(vpm, v)))));
        if(d * inverse_scale_[i] <= boundary_curve_distance)
        {
          on_curve_[i] = 1;
          ++vertices_on_curve_;
        }
      }
  }

  /// Three residuals per vertex.
  std::size_t number_of_residuals() const { return 3 * inverse_scale_.size(); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    const std::size_t n = inverse_scale_.size();
    std::vector<std::array<double, 9>> blocks(jacobian ? n : 0);
    internal::parallel_for_each_index(n, [&](std::size_t i) {
      const Point_3 q(x[Eigen::Index(3 * i)], x[Eigen::Index(3 * i + 1)], x[Eigen::Index(3 * i + 2)]);
      std::array<double, 9> d;
      const Point_3 c = on_curve_[i] ? closest_on_curve(q, d) : closest_on_surface(q, d);
      const double s = inverse_scale_[i];
      r[Eigen::Index(3 * i)] = s * CGAL::to_double(q.x() - c.x());
      r[Eigen::Index(3 * i + 1)] = s * CGAL::to_double(q.y() - c.y());
      r[Eigen::Index(3 * i + 2)] = s * CGAL::to_double(q.z() - c.z());
      if(jacobian)
        for(std::size_t k = 0; k < 9; ++k) blocks[i][k] = s * d[k];
    });
    if(!jacobian) return;
    jacobian->reserve(9 * n);
    for(std::size_t i = 0; i < n; ++i)
      for(std::size_t a = 0; a < 3; ++a)
        for(std::size_t b = 0; b < 3; ++b) jacobian->add(3 * i + a, 3 * i + b, blocks[i][3 * a + b]);
  }

  /// Whether the vertex of index `i` follows the border curve of the reference.
  bool follows_boundary_curve(std::size_t i) const { return on_curve_.at(i) != 0; }
  /// The number of vertices that follow the border curve of the reference.
  std::size_t number_of_vertices_on_boundary_curve() const { return vertices_on_curve_; }

  /// The distance from `p` to the reference surface.
  double distance_to_surface(const Point_3& p) const
  {
    return std::sqrt(CGAL::to_double(trees_->surface.squared_distance(p)));
  }
  /// The distance from `p` to the border of the reference surface (infinite if it has none).
  double distance_to_boundary_curve(const Point_3& p) const
  {
    if(trees_->segments.empty()) return std::numeric_limits<double>::infinity();
    return std::sqrt(CGAL::to_double(trees_->curve.squared_distance(p)));
  }

private:
  using Triangle_primitive = CGAL::AABB_triangle_primitive<GeomTraits, typename std::vector<Triangle_3>::const_iterator>;
  using Segment_primitive = CGAL::AABB_segment_primitive<GeomTraits, typename std::vector<Segment_3>::const_iterator>;
  using Surface_tree = CGAL::AABB_tree<CGAL::AABB_traits<GeomTraits, Triangle_primitive>>;
  using Curve_tree = CGAL::AABB_tree<CGAL::AABB_traits<GeomTraits, Segment_primitive>>;

  // The trees refer to the vectors by iterator: both live at fixed addresses.
  struct Trees
  {
    std::vector<Triangle_3> triangles;
    std::vector<Segment_3> segments;
    Surface_tree surface;
    Curve_tree curve;
  };

  // d = I - t t^T (t a unit vector, or zero for the identity).
  static void set_identity_minus(std::array<double, 9>& d, const std::array<double, 3>& t)
  {
    for(std::size_t a = 0; a < 3; ++a)
      for(std::size_t b = 0; b < 3; ++b) d[3 * a + b] = (a == b ? 1.0 : 0.0) - t[a] * t[b];
  }
  // d = n n^T.
  static void set_projector(std::array<double, 9>& d, const std::array<double, 3>& n)
  {
    for(std::size_t a = 0; a < 3; ++a)
      for(std::size_t b = 0; b < 3; ++b) d[3 * a + b] = n[a] * n[b];
  }

  static std::array<double, 3> unit(const Vector_3& v)
  {
    const double l = std::sqrt(CGAL::to_double(v.squared_length()));
    if(!(l > 0)) return {0, 0, 0};
    return {CGAL::to_double(v.x()) / l, CGAL::to_double(v.y()) / l, CGAL::to_double(v.z()) / l};
  }

  // The closest point of the surface to q, and in d the derivative of q - c(q).
  Point_3 closest_on_surface(const Point_3& q, std::array<double, 9>& d) const
  {
    const auto hit = trees_->surface.closest_point_and_primitive(q);
    const Triangle_3& t = *hit.second;
    const Point_3& c = hit.first;
    const Vector_3 v0 = t[1] - t[0], v1 = t[2] - t[0], v2 = c - t[0];
    const double d00 = CGAL::to_double(v0 * v0), d01 = CGAL::to_double(v0 * v1), d11 = CGAL::to_double(v1 * v1);
    const double d20 = CGAL::to_double(v2 * v0), d21 = CGAL::to_double(v2 * v1);
    const double denominator = d00 * d11 - d01 * d01;
    if(!(denominator > 0))
    {
      set_identity_minus(d, {0, 0, 0});
      return c;
    }
    const double beta = (d11 * d20 - d01 * d21) / denominator, gamma = (d00 * d21 - d01 * d20) / denominator;
    const double barycentric[3] = {1 - beta - gamma, beta, gamma};
    const double eps = 1e-9;
    int zeros = 0, zero = -1;
    for(int k = 0; k < 3; ++k)
      if(barycentric[k] < eps)
      {
        ++zeros;
        zero = k;
      }
    if(zeros == 0)
      set_projector(d, unit(CGAL::cross_product(v0, v1)));
    else if(zeros == 1)
      set_identity_minus(d, unit(t[(zero + 2) % 3] - t[(zero + 1) % 3]));
    else
      set_identity_minus(d, {0, 0, 0});
    return c;
  }

  Point_3 closest_on_curve(const Point_3& q, std::array<double, 9>& d) const
  {
    const auto hit = trees_->curve.closest_point_and_primitive(q);
    const Segment_3& s = *hit.second;
    const Vector_3 direction = s.target() - s.source();
    const double length2 = CGAL::to_double(direction.squared_length());
    const double u = length2 > 0 ? CGAL::to_double((hit.first - s.source()) * direction) / length2 : 0;
    if(u > 1e-9 && u < 1 - 1e-9)
      set_identity_minus(d, unit(direction));
    else
      set_identity_minus(d, {0, 0, 0});
    return hit.first;
  }

  std::shared_ptr<const Trees> trees_;
  std::vector<double> inverse_scale_;
  std::vector<char> on_curve_;
  std::size_t vertices_on_curve_ = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CLOSENESS_ENERGY_H
