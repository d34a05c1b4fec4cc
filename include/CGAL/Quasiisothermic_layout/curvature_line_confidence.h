// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_CONFIDENCE_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_CONFIDENCE_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/curvature_estimation.h>
#include <CGAL/Quasiisothermic_layout/internal/vertex_neighbourhoods.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of `compute_curvature_line_confidence()`. Lengths are in mean edge lengths.
struct Curvature_line_confidence_parameters
{
  /// Radius of the ball of vertices over which the estimate is compared with its own linear
  /// trend.
  double radius = 3;
  /// At or below this ratio of anisotropy to scatter the directions are not defined
  /// (confidence 0): the direction of a single estimate is then uncertain by about 15
  /// degrees or more.
  double undefined_ratio = 2;
  /// At or above this ratio they are (confidence 1); in between the confidence rises
  /// smoothly.
  double defined_ratio = 5;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `compute_curvature_line_confidence()` found.
struct Curvature_line_confidence_report
{
  std::size_t vertices = 0;           ///< the vertices measured
  std::size_t defined_vertices = 0;   ///< with confidence 1
  std::size_t undefined_vertices = 0; ///< with confidence 0
  /// The area of the faces weighted by the mean confidence of their corners, over the
  /// whole area: 1 where the curvature lines are defined everywhere, 0 on a sphere.
  double defined_area_fraction = 0;
};

namespace internal {

/// The estimated curvature at the vertices, as the line field needs it: the direction of
/// maximal curvature and half the difference of the principal curvatures, per vertex of an
/// indexed triangle mesh.
struct Vertex_curvature_samples
{
  std::vector<Eigen::Vector3d> direction;
  std::vector<double> half_difference;

  template <class VertexDescriptor, class VertexCurvatureMap, class VertexDirectionMap>
  Vertex_curvature_samples(const std::vector<VertexDescriptor>& vertex_handles, VertexCurvatureMap kmax,
                           VertexCurvatureMap kmin, VertexDirectionMap dmax)
    : direction(vertex_handles.size()), half_difference(vertex_handles.size())
  {
    for(std::size_t v = 0; v < vertex_handles.size(); ++v)
    {
      const auto& d = get(dmax, vertex_handles[v]);
      direction[v] = Eigen::Vector3d(CGAL::to_double(d.x()), CGAL::to_double(d.y()), CGAL::to_double(d.z()));
      half_difference[v] =
        0.5 * std::abs(CGAL::to_double(get(kmax, vertex_handles[v])) - CGAL::to_double(get(kmin, vertex_handles[v])));
    }
  }

  /// The traceless curvature tensor at vertex `w` as a complex number in the tangent frame
  /// (`b1`, `b2`): modulus half the anisotropy, argument twice the angle of the direction.
  std::complex<double> traceless(int w, const Eigen::Vector3d& b1, const Eigen::Vector3d& b2) const
  {
    const Eigen::Vector3d& d = direction[std::size_t(w)];
    return std::polar(half_difference[std::size_t(w)], 2 * std::atan2(d.dot(b2), d.dot(b1)));
  }
};

/// The smooth step from 0 at `lo` to 1 at `hi`, with zero slope at both ends.
inline double smooth_step(double x, double lo, double hi)
{
  if(!(x > lo)) return 0;
  if(!(x < hi)) return 1;
  const double t = (x - lo) / (hi - lo);
  return t * t * (3 - 2 * t);
}

/// The least-squares plane \f$q(x, y) = a + b x + c y\f$ of the traceless curvature tensor
/// over the ball of vertices around a vertex, in its tangent coordinates, and how well it
/// defines the directions there: \f$|a|\f$ over the root mean square residual of the
/// samples. The ratio compares the anisotropy with the error of a single estimate, not
/// with the error of the fitted mean: an estimator that fits over large balls makes the
/// errors of neighbouring vertices alike, so that on a noisy sphere a small ball sees
/// them as a trend; their size against the anisotropy tells them apart.
class Traceless_trend_fit
{
public:
  Traceless_trend_fit(const Indexed_triangle_mesh& mesh, const Vertex_curvature_samples& samples)
    : mesh_(mesh), samples_(samples), gatherer_(mesh)
  {}

  /// The ratio at `v` over the ball of `radius`; 0 where there is nothing to fit (no
  /// normal, a degenerate ball, an anisotropy below `negligible`).
  double definition_ratio(int v, double radius, double negligible)
  {
    const Eigen::Vector3d n = mesh_.vertex_normal(v);
    if(!(n.squaredNorm() > 0)) return 0;
    b1_ = n.unitOrthogonal();
    b2_ = n.cross(b1_);
    origin_ = mesh_.points[std::size_t(v)];
    gatherer_.ball(v, radius, ball_);
    // Too few neighbours for a trend: the estimate alone decides.
    if(ball_.size() < 6) return samples_.half_difference[std::size_t(v)] > negligible ? infinity() : 0;
    if(!fit_plane()) return 0;
    const double value = std::abs(value_);
    if(!(value > negligible)) return 0;
    double sum_of_squares = 0;
    for(const std::complex<double>& r : residual_) sum_of_squares += std::norm(r);
    const double scatter = std::sqrt(sum_of_squares / double(ball_.size() - 3));
    return scatter > 1e-12 * value ? value / scatter : infinity();
  }

private:
  static double infinity() { return std::numeric_limits<double>::infinity(); }

  Eigen::Vector3d design_row(int w) const
  {
    const Eigen::Vector3d p = (mesh_.points[std::size_t(w)] - origin_) / mesh_.mean_edge_length;
    return Eigen::Vector3d(1, p.dot(b1_), p.dot(b2_));
  }

  // The plane by its normal equations (coordinates in edge lengths, for conditioning), and
  // the residuals of the ball's vertices.
  bool fit_plane()
  {
    Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
    Eigen::Vector3d real_side = Eigen::Vector3d::Zero(), imaginary_side = Eigen::Vector3d::Zero();
    for(int w : ball_)
    {
      const Eigen::Vector3d row = design_row(w);
      const std::complex<double> t = samples_.traceless(w, b1_, b2_);
      normal_matrix += row * row.transpose();
      real_side += t.real() * row;
      imaginary_side += t.imag() * row;
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal_matrix);
    if(ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-9 * ldlt.vectorD().maxCoeff())) return false;
    const Eigen::Vector3d re = ldlt.solve(real_side), im = ldlt.solve(imaginary_side);
    value_ = std::complex<double>(re[0], im[0]);
    residual_.resize(ball_.size());
    for(std::size_t k = 0; k < ball_.size(); ++k)
    {
      const Eigen::Vector3d row = design_row(ball_[k]);
      residual_[k] = samples_.traceless(ball_[k], b1_, b2_) - std::complex<double>(row.dot(re), row.dot(im));
    }
    return true;
  }

  const Indexed_triangle_mesh& mesh_;
  const Vertex_curvature_samples& samples_;
  Neighbourhood_gatherer gatherer_;
  std::vector<int> ball_;
  std::vector<std::complex<double>> residual_;
  Eigen::Vector3d origin_, b1_, b2_;
  std::complex<double> value_;
};

/// The confidence of every vertex (see `compute_curvature_line_confidence()`).
inline std::vector<double> curvature_line_confidence(const Indexed_triangle_mesh& mesh,
                                                     const Vertex_curvature_samples& samples,
                                                     const Curvature_line_confidence_parameters& settings)
{
  const std::size_t nv = mesh.number_of_vertices();
  const double h = mesh.mean_edge_length;
  // Below this anisotropy (a radius of curvature difference of 1e9 edge lengths) the
  // surface is flat or umbilic to round-off.
  const double negligible = h > 0 ? 1e-9 / h : 0;
  std::vector<double> ratio(nv, 0.0);
  for_each_index<CGAL::Parallel_if_available_tag>(
    nv, [&] { return Traceless_trend_fit(mesh, samples); },
    [&](std::size_t v, Traceless_trend_fit& trend) { ratio[v] = trend.definition_ratio(int(v), settings.radius * h, negligible); });
  // The confidence of a vertex is the least of its ring's: a single vertex whose noise
  // happens to look like a trend does not define the field around it.
  std::vector<double> confidence(nv, 0.0);
  for(std::size_t v = 0; v < nv; ++v)
  {
    double least = ratio[v];
    for(int j = mesh.star_offsets[v]; j < mesh.star_offsets[v + 1]; ++j)
      least = std::min(least, ratio[std::size_t(mesh.star_vertices[std::size_t(j)])]);
    confidence[v] = smooth_step(least, settings.undefined_ratio, settings.defined_ratio);
  }
  return confidence;
}

/// The report of a confidence.
inline Curvature_line_confidence_report confidence_report(const Indexed_triangle_mesh& mesh,
                                                          const std::vector<double>& confidence)
{
  Curvature_line_confidence_report r;
  r.vertices = confidence.size();
  for(double c : confidence)
  {
    if(c >= 1) ++r.defined_vertices;
    if(c <= 0) ++r.undefined_vertices;
  }
  double defined = 0, total = 0;
  for(std::size_t f = 0; f < mesh.number_of_faces(); ++f)
  {
    const double area = 0.5 * mesh.face_area_normal(int(f)).norm();
    double c = 0;
    for(int v : mesh.corner_vertex[f]) c += confidence[std::size_t(v)] / 3;
    defined += c * area;
    total += area;
  }
  r.defined_area_fraction = total > 0 ? defined / total : 0;
  return r;
}

inline void check_confidence_parameters(const Curvature_line_confidence_parameters& settings)
{
  if(!(settings.radius > 0) || !std::isfinite(settings.radius) || !(settings.undefined_ratio >= 0) ||
     !(settings.defined_ratio > settings.undefined_ratio) || !std::isfinite(settings.defined_ratio))
    throw std::invalid_argument("the curvature line confidence needs a positive radius and 0 <= undefined_ratio < "
                                "defined_ratio");
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// How well the principal directions are defined at every vertex: 1 where the estimate's
/// anisotropy stands well above its own scatter, 0 where it does not (a sphere, a plane,
/// the neighbourhood of an umbilic), smooth in between.
///
/// On a sphere every direction is principal: an estimator still returns a direction at
/// every vertex, but one that changes at random from vertex to vertex, and its anisotropy
/// \f$|k_{max}-k_{min}|\f$ is as large as its error. So the traceless curvature tensor
/// \f$q = \frac{k_{max}-k_{min}}{2} e^{2i\theta}\f$ of the vertices within
/// `settings.radius` is fitted by a plane in the tangent coordinates of the vertex, and the
/// ratio of the fitted value to the root mean square residual measures how well the
/// directions are defined: on a smooth anisotropic surface the tensor varies slowly and
/// the ratio is in the tens or hundreds; on an umbilic surface, clean or noisy, the fit
/// explains nothing and the ratio is below 1. A vertex takes the least ratio of its ring,
/// which is mapped to a confidence by `settings.undefined_ratio` and
/// `settings.defined_ratio`. The measure needs nothing from the estimator but its output;
/// exact curvatures given for a sphere or a plane (no anisotropy) have confidence 0.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): the curvature line field is continued
/// from the vertices of confidence 1 into the others (`continue_curvature_line_field()`);
/// the boundary angles, the cones and the modulus follow from that field.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph` (triangles)
/// \tparam VertexCurvatureMap a readable property map from vertices to a number type
/// \tparam VertexDirectionMap a readable property map from vertices to a 3D vector type
/// \tparam VertexConfidenceMap a writable property map from vertices to `double`
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \param tm the mesh
/// \param kmax, kmin principal curvatures
/// \param dmax directions of maximal curvature
/// \param confidence receives the confidence of every vertex, in [0, 1]
/// \param settings the neighbourhood and the ratios
/// \param np optional `vertex_point_map`
/// \throws std::invalid_argument for invalid `settings`
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class VertexConfidenceMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_confidence_report
compute_curvature_line_confidence(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                                  VertexDirectionMap dmax, VertexConfidenceMap confidence,
                                  const Curvature_line_confidence_parameters& settings = {},
                                  const NamedParameters& np = parameters::default_values())
{
  internal::check_confidence_parameters(settings);
  const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm, np);
  const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, np);
  const std::vector<double> c = internal::curvature_line_confidence(
    mesh, internal::Vertex_curvature_samples(handles.vertex_handles, kmax, kmin, dmax), settings);
  for(std::size_t v = 0; v < c.size(); ++v) put(confidence, handles.vertex_handles[v], c[v]);
  return internal::confidence_report(mesh, c);
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_CONFIDENCE_H
