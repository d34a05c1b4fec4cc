// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_ADAPTIVE_JET_CURVATURE_ESTIMATOR_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_ADAPTIVE_JET_CURVATURE_ESTIMATOR_H

#include <CGAL/Quasiisothermic_layout/internal/Local_jet_fit.h>
#include <CGAL/Quasiisothermic_layout/internal/curvature_estimation.h>
#include <CGAL/Quasiisothermic_layout/internal/vertex_neighbourhoods.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>

#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/tags.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of `Adaptive_jet_curvature_estimator`. Lengths are in mean edge lengths.
struct Adaptive_jet_options
{
  /// A fixed ball radius; 0 (the default) lets every vertex choose its own.
  double radius = 0;
  /// Smallest radius a vertex may choose; the radii up to `largest_radius` grow by
  /// factors of 2^(1/4).
  double smallest_radius = 2.5;
  /// Largest radius a vertex may choose.
  double largest_radius = 10;
  /// Width of the confidence intervals, in standard deviations of the noise-induced
  /// error, within which fits over larger balls or of lower degree must agree with all
  /// the finer ones to be accepted.
  double confidence = 3;
};

namespace internal {

// One accepted fit at a vertex, with what the interval test needs. The second
// derivatives are compared as (a, b, H): the traceless part a + ib, in a tangent frame
// turned to the principal frame of a reference fit (so that b measures the deviation of
// the direction and a the anisotropy, whatever the frame the fit was made in), and the
// mean curvature H.
struct Adaptive_candidate
{
  Height_jet_fit fit;
  int radius_index = 0;
  double radius = 0;
  double direction_variance = 0; // of the traceless part, for unit noise
  Eigen::Vector3d value;         // (a, b, H)
  Eigen::Vector3d deviation;     // their standard deviations for unit noise
};

// The rotation, as (cos 2phi, sin 2phi), that turns the traceless part of `fit` onto
// the positive a axis.
inline Eigen::Vector2d principal_rotation(const Height_jet_fit& fit)
{
  const Height_derivatives& d = fit.derivatives;
  const Eigen::Vector2d t(0.5 * (d.fxx - d.fyy), d.fxy);
  const double length = t.norm();
  return length > 0 ? Eigen::Vector2d(t / length) : Eigen::Vector2d(1, 0);
}

inline Adaptive_candidate make_adaptive_candidate(const Height_jet_fit& fit, int radius_index, double radius,
                                                  const Eigen::Vector2d& rotation)
{
  Adaptive_candidate c;
  c.fit = fit;
  c.radius_index = radius_index;
  c.radius = radius;
  const Eigen::Matrix3d& C = fit.hessian_covariance; // of (fxx, fxy, fyy)
  Eigen::Matrix2d traceless_covariance;
  traceless_covariance(0, 0) = 0.25 * (C(0, 0) + C(2, 2) - 2 * C(0, 2));
  traceless_covariance(1, 1) = C(1, 1);
  traceless_covariance(0, 1) = traceless_covariance(1, 0) = 0.5 * (C(0, 1) - C(2, 1));
  const double var_h = 0.25 * (C(0, 0) + C(2, 2) + 2 * C(0, 2));
  c.direction_variance = traceless_covariance.trace();
  const Height_derivatives& d = fit.derivatives;
  Eigen::Matrix2d turn;
  turn << rotation.x(), rotation.y(), -rotation.y(), rotation.x();
  const Eigen::Vector2d t = turn * Eigen::Vector2d(0.5 * (d.fxx - d.fyy), d.fxy);
  const Eigen::Matrix2d turned_covariance = turn * traceless_covariance * turn.transpose();
  c.value = Eigen::Vector3d(t.x(), t.y(), 0.5 * (d.fxx + d.fyy));
  c.deviation = Eigen::Vector3d(std::sqrt(std::max(0.0, turned_covariance(0, 0))),
                                std::sqrt(std::max(0.0, turned_covariance(1, 1))), std::sqrt(std::max(0.0, var_h)));
  return c;
}

// Intersection of confidence intervals (Goldenshluger-Nemirovski, Katkovnik): the fits
// ordered from the most to the least noise-sensitive; the chosen one is the last whose
// interval still meets all the previous ones. Returns its position in `candidates`.
inline int intersect_confidence_intervals(const std::vector<Adaptive_candidate>& candidates, double sigma,
                                          double confidence, std::vector<int>& order)
{
  order.resize(candidates.size());
  for(std::size_t i = 0; i < candidates.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if(candidates[a].direction_variance != candidates[b].direction_variance)
      return candidates[a].direction_variance > candidates[b].direction_variance;
    return a < b;
  });
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(-inf), hi = Eigen::Vector3d::Constant(inf);
  int chosen = -1;
  for(int i : order)
  {
    const Adaptive_candidate& c = candidates[i];
    const Eigen::Vector3d half_width = (confidence * sigma) * c.deviation;
    const Eigen::Vector3d new_lo = lo.cwiseMax(c.value - half_width), new_hi = hi.cwiseMin(c.value + half_width);
    if((new_lo.array() > new_hi.array()).any()) break;
    lo = new_lo;
    hi = new_hi;
    chosen = i;
  }
  return chosen;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Principal curvatures from least-squares jets whose degree and neighbourhood adapt to
/// the data, so that the same defaults serve clean and noisy meshes.
///
/// At every vertex, height functions over the tangent plane of the mesh normal are fitted
/// by least squares to the vertices in balls of growing radius (the part of the ball
/// connected to the vertex), with degrees 4, 3 and 2. A high degree on a small ball has
/// little bias but amplifies noise; a low degree on a large ball averages noise out but
/// is biased by the shape. The noise level is estimated once for the mesh from the
/// residuals of degree-4 fits over small balls. Among the fits, ordered by how much the
/// noise moves their second derivatives, the one chosen is the last whose confidence
/// interval (`Adaptive_jet_options::confidence` standard deviations) still intersects
/// those of all the finer fits: the coarsest fit whose difference from the finer ones is
/// explained by the noise (the intersection of confidence intervals rule). A fit takes
/// part only with at least twice as many points as coefficients and a well-conditioned
/// system; the second derivatives are compared as mean curvature and traceless part, the
/// latter in the principal frame of the first fit, so that the choice does not depend on
/// the coordinate axes. On a clean mesh this keeps degree-4 fits over about 3.5 edge
/// lengths; with noise the balls grow (up to 10 edge lengths by default).
///
/// The fits solve their normal equations on fixed-size matrices, accumulated once per
/// point for all degrees; the balls stop growing once every degree has taken part and
/// two radii in a row brought no acceptable fit.
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles only)
/// \tparam ConcurrencyTag `CGAL::Sequential_tag` or `CGAL::Parallel_tag` (TBB)
/// \tparam VertexPointMap a readable vertex point map (default: the internal one)
/// \tparam GeomTraits a model of `Kernel` providing `Vector_3` (default: the point's kernel)
template <class TriangleMesh, class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class VertexPointMap = CGAL::Default, class GeomTraits = CGAL::Default>
class Adaptive_jet_curvature_estimator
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

  /// Prepares the estimation on `tm` and estimates its noise level. `tm` must outlive
  /// the estimator and not change.
  explicit Adaptive_jet_curvature_estimator(const TriangleMesh& tm, const Adaptive_jet_options& options = {})
    : Adaptive_jet_curvature_estimator(tm, options, get(CGAL::vertex_point, tm))
  {}

  /// The same with an explicit vertex point map and traits.
  Adaptive_jet_curvature_estimator(const TriangleMesh& tm, const Adaptive_jet_options& options, Vertex_point_map vpm,
                                   const Geom_traits& gt = Geom_traits())
    : tm_(tm), vim_(CGAL::get_initialized_vertex_index_map(tm)), options_(options), gt_(gt)
  {
    check_options();
    mesh_ = internal::make_indexed_triangle_mesh(tm, CGAL::parameters::vertex_point_map(vpm).vertex_index_map(vim_),
                                                internal::Vertex_order::morton);
    h_ = mesh_.mean_edge_length;
    if(options_.radius > 0) radii_.push_back(options_.radius * h_);
    else
      for(double r = options_.smallest_radius; r <= options_.largest_radius * (1 + 1e-9); r *= std::pow(2.0, 0.25))
        radii_.push_back(r * h_);
    estimate_noise();
  }

  /// The estimated standard deviation of the noise along the normal, in mesh units.
  double noise_estimate() const { return sigma_; }

  /// The principal frame at `v`.
  Frame principal_frame(vertex_descriptor v) const
  {
    Scratch s(mesh_);
    return internal::to_frame<Vector_3>(fit_vertex(mesh_.vertex_of_input[get(vim_, v)], s).frame);
  }

  /// Estimates the principal curvatures and directions at every vertex and writes them
  /// into the property maps (`double` values for the curvatures, `Vector_3` for the
  /// directions).
  template <class KmaxMap, class KminMap, class DmaxMap, class DminMap>
  Principal_curvature_report estimate_all(KmaxMap kmax, KminMap kmin, DmaxMap dmax, DminMap dmin) const
  {
    internal::Stopwatch watch;
    std::vector<Vertex_result> results(mesh_.number_of_vertices());
    internal::for_each_index<ConcurrencyTag>(
      results.size(), [&] { return Scratch(mesh_); },
      [&](std::size_t i, Scratch& s) { results[i] = fit_vertex(int(i), s); });
    std::vector<internal::Principal_frame_d> frames(results.size());
    for(std::size_t i = 0; i < results.size(); ++i) frames[mesh_.input_vertex[i]] = results[i].frame;
    internal::write_frames<Vector_3>(tm_, vim_, frames, kmax, kmin, dmax, dmin);

    Principal_curvature_report report;
    report.method = Principal_curvature_method::adaptive_jet_fitting;
    report.vertices = results.size();
    report.mean_edge_length = h_;
    report.noise_estimate = h_ > 0 ? sigma_ / h_ : 0;
    double sum = 0;
    report.min_radius = std::numeric_limits<double>::infinity();
    for(const Vertex_result& r : results)
    {
      ++report.vertices_by_degree[r.degree];
      sum += r.radius;
      report.min_radius = std::min(report.min_radius, r.radius / h_);
      report.max_radius = std::max(report.max_radius, r.radius / h_);
      if(r.enlarged) ++report.enlarged_neighbourhoods;
    }
    if(results.empty()) report.min_radius = 0;
    report.radius = results.empty() ? 0 : sum / double(results.size()) / h_;
    report.degree = int(std::max_element(report.vertices_by_degree.begin(), report.vertices_by_degree.end()) -
                        report.vertices_by_degree.begin());
    report.seconds = watch.seconds() + setup_seconds_;
    return report;
  }

private:
  using Vertex_index_map = typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type;

  struct Scratch
  {
    explicit Scratch(const internal::Indexed_triangle_mesh& m) : gatherer(m) {}
    internal::Neighbourhood_gatherer gatherer;
    std::vector<int> ball;
    std::vector<internal::Adaptive_candidate> candidates;
    std::vector<int> order;
  };

  struct Vertex_result
  {
    internal::Principal_frame_d frame;
    int degree = 0;
    double radius = 0;
    bool enlarged = false;
  };

  void check_options() const
  {
    if(!(options_.radius >= 0) || !std::isfinite(options_.radius))
      throw std::invalid_argument("adaptive jet fitting: the radius must be a non-negative number of edge lengths");
    if(!(options_.smallest_radius > 0) || !(options_.largest_radius >= options_.smallest_radius) ||
       !std::isfinite(options_.largest_radius))
      throw std::invalid_argument("adaptive jet fitting: needs 0 < smallest_radius <= largest_radius");
    if(!(options_.confidence > 0) || !std::isfinite(options_.confidence))
      throw std::invalid_argument("adaptive jet fitting: the confidence width must be positive");
  }

  internal::Local_frame frame_at(int v) const
  {
    Eigen::Vector3d n = mesh_.vertex_normal(v);
    if(n.squaredNorm() == 0)
      throw std::invalid_argument("curvature estimation: vertex " + std::to_string(mesh_.input_vertex[v]) +
                                  " has no normal (its triangles have no area)");
    return internal::Local_frame::from_normal(mesh_.points[v], n);
  }

  // Noise level: the median over vertices of the residual standard deviation of degree-4
  // fits over balls of about 3.5 edge lengths, where the residual of a smooth surface is
  // far below any noise that matters.
  void estimate_noise()
  {
    internal::Stopwatch watch;
    const double radius = 3.5 * h_;
    std::vector<double> variances(mesh_.number_of_vertices(), -1);
    internal::for_each_index<ConcurrencyTag>(
      variances.size(), [&] { return Scratch(mesh_); },
      [&](std::size_t i, Scratch& s) {
        const int v = int(i);
        const Eigen::Vector3d n = mesh_.vertex_normal(v);
        if(n.squaredNorm() == 0) return;
        const internal::Local_frame frame = internal::Local_frame::from_normal(mesh_.points[v], n);
        s.gatherer.ball(v, radius, s.ball);
        internal::Height_jet_normal_equations eq(radius);
        for(int u : s.ball)
        {
          const Eigen::Vector3d p = frame.local(mesh_.points[u]);
          eq.add(p.x(), p.y(), p.z());
        }
        const internal::Height_jet_fit fit = internal::solve_height_jet(4, eq, radius);
        if(fit.ok && fit.points >= 2 * internal::jet_size(4)) variances[i] = fit.residual_variance();
      });
    variances.erase(std::remove(variances.begin(), variances.end(), -1.0), variances.end());
    if(!variances.empty())
    {
      std::nth_element(variances.begin(), variances.begin() + variances.size() / 2, variances.end());
      sigma_ = std::sqrt(variances[variances.size() / 2]);
    }
    // A floor far below any discretisation residual keeps the intervals of an exactly
    // fitted surface (a plane) from degenerating to points.
    sigma_ = std::max(sigma_, 1e-9 * h_);
    setup_seconds_ = watch.seconds();
  }

  Vertex_result fit_vertex(int v, Scratch& s) const
  {
    const internal::Local_frame frame = frame_at(v);
    const int seed[1] = {v};
    s.gatherer.start_ball(mesh_.points[v], seed, s.ball);
    s.candidates.clear();
    internal::Height_jet_normal_equations eq(radii_.back());
    std::size_t added = 0;
    auto add_points = [&] {
      for(; added < s.ball.size(); ++added)
      {
        const Eigen::Vector3d p = frame.local(mesh_.points[s.ball[added]]);
        eq.add(p.x(), p.y(), p.z());
      }
    };

    int chosen = -1;
    Eigen::Vector2d reference(1, 0);
    bool have_highest_degree = false;
    for(int k = 0; k < int(radii_.size()); ++k)
    {
      s.gatherer.grow_to(radii_[k], s.ball);
      add_points();
      const internal::Height_jet_factorization factorization(eq);
      for(int degree = 4; degree >= 2; --degree)
      {
        const internal::Height_jet_fit fit = factorization.fit(degree, radii_[k]);
        if(!fit.ok || fit.points < 2 * internal::jet_size(degree)) continue;
        if(s.candidates.empty()) reference = internal::principal_rotation(fit);
        if(degree == 4) have_highest_degree = true;
        s.candidates.push_back(internal::make_adaptive_candidate(fit, k, radii_[k], reference));
      }
      chosen = internal::intersect_confidence_intervals(s.candidates, sigma_, options_.confidence, s.order);
      // Bias grows with the radius: once two radii in a row brought nothing acceptable,
      // larger ones will not either. This holds only once every degree takes part: a
      // degree-4 fit that becomes possible late (a border vertex has half the points) is
      // the least biased of all and may overrule the low-degree fits chosen so far.
      if(chosen >= 0 && have_highest_degree && k >= 2 && s.candidates[chosen].radius_index + 2 <= k) break;
    }

    Vertex_result result;
    if(chosen < 0)
    {
      // Too few points in every ball (a small mesh, a sharp corner of the border): grow
      // until a fit is possible at all.
      result.enlarged = true;
      double radius = radii_.back();
      while(chosen < 0)
      {
        radius *= std::pow(2.0, 0.25);
        s.gatherer.grow_to(radius, s.ball);
        add_points();
        for(int degree = 4; degree >= 2 && chosen < 0; --degree)
        {
          const internal::Height_jet_fit fit = internal::solve_height_jet(degree, eq, radius);
          if(fit.ok && fit.points >= internal::jet_size(degree) + 1)
          {
            s.candidates.assign(1, internal::make_adaptive_candidate(fit, int(radii_.size()), radius,
                                                                     internal::principal_rotation(fit)));
            chosen = 0;
          }
        }
        if(chosen < 0 && s.gatherer.exhausted())
          throw std::invalid_argument("curvature estimation: the mesh part around vertex " +
                                      std::to_string(mesh_.input_vertex[v]) +
                                      " has only " + std::to_string(s.ball.size()) +
                                      " vertices, too few for a quadratic fit");
      }
    }
    const internal::Adaptive_candidate& c = s.candidates[chosen];
    result.frame = internal::principal_frame_of_height(frame, c.fit.derivatives);
    result.degree = c.fit.degree;
    result.radius = c.radius;
    return result;
  }

  const TriangleMesh& tm_;
  Vertex_index_map vim_;
  Adaptive_jet_options options_;
  Geom_traits gt_;
  internal::Indexed_triangle_mesh mesh_;
  double h_ = 0;
  std::vector<double> radii_;
  double sigma_ = 0;
  double setup_seconds_ = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_ADAPTIVE_JET_CURVATURE_ESTIMATOR_H
