// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H

#include <CGAL/Quasiisothermic_layout/curvature_line_confidence.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/line_field_connection.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Parameters of the singularity detection; lengths are in mean edge lengths of the mesh.
struct Curvature_line_singularity_parameters
{
  /// Length of the smoothing of the curvature line field before its singularities are
  /// taken (0: none). The traceless part of the shape operator, a complex number per face
  /// whose argument is twice the angle of the maximal curvature line and whose modulus is
  /// \f$(k_{max}-k_{min})/2\f$, is replaced by the minimiser of
  /// \f$\sum_e w_e |z_g - r_e z_f|^2 + \ell^{-2}\sum_f A_f \big(c_f |z_f - q_f/\bar q|^2 +
  /// \epsilon (1 - c_f) |z_f - s_f|^2\big)\f$: the Dirichlet energy of the discrete
  /// Levi-Civita connection (Kn&ouml;ppel, Crane, Pinkall, Schr&ouml;der 2013, "Globally optimal
  /// direction fields") plus fidelity to the estimate \f$q\f$ (over its mean modulus
  /// \f$\bar q\f$) where its directions are defined, by the confidence \f$c_f\f$ of the
  /// face's corners (`compute_curvature_line_confidence()`). Where they are not, the field
  /// continues the defined one smoothly, and far from any defined part it follows, with the
  /// small weight \f$\epsilon\f$ (`undefined_field_weight`), a smooth line field of the mesh
  /// \f$s\f$ (its longest axis projected onto the faces and smoothed): on a sphere cap, a
  /// field without singularity. The modulus of \f$q\f$
  /// weights the fidelity too, so near umbilics the field is interpolated from around them.
  double smoothing_length = 2.0;
  /// How the confidence in the estimated directions is measured.
  Curvature_line_confidence_parameters confidence;
  /// The weight \f$\epsilon\f$ of the smooth field \f$s\f$ where the directions are not
  /// defined, relative to the fidelity where they are: small, so that the field there
  /// continues the defined one over many edge lengths (about \f$\ell/\sqrt{\epsilon}\f$).
  double undefined_field_weight = 1e-3;
  /// Singularities of opposite signs closer than this (along edges) cancel; a cluster of
  /// singularities closer than this to each other keeps only its net index.
  double cancellation_radius = 3.0;
  /// Each cone of a lone singularity then moves to the interior vertex nearest to the umbilic
  /// as located by a least-squares fit of the traceless curvature tensor (the input, not
  /// smoothed; the zero of a linear fit refined on a quadratic one) over the vertices this
  /// close to it (0: no relocation). A cone away from the
  /// umbilic leaves an error in the layout that decays only like 1/r around it.
  double localisation_radius = 3.0;
  /// A cone of curvature \f$-\pi\f$ has the angle \f$3\pi\f$: on a vertex of few triangles
  /// they open to nearly \f$\pi\f$ each in the layout and fold. Such a cone moves to the
  /// nearest interior vertex of at least this many triangles.
  std::size_t min_negative_cone_valence = 5;
  /// Cones of the same sign closer than this (along edges) are moved apart, the one with the
  /// stronger field (farther from an umbilic) to the nearest free interior vertex this far
  /// from the others of its sign. A seamless layout puts two cones of one sign at least
  /// \f$1/\sqrt2\f$ grid units apart; closer, the correction must tear them apart and folds
  /// the triangles between them. About a grid spacing (the pipeline sets it so).
  double min_cone_separation = 2.0;
  /// Relative residual of the conjugate gradient solve of the smoothing.
  double solver_tolerance = 1e-10;
  /// The largest number of conjugate gradient iterations of the smoothing.
  std::size_t max_solver_iterations = 5000;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A vertex where the curvature line field turns: `twice_index` is \f$\pm1\f$ for index
/// \f$\pm1/2\f$ (lemon or monstar, star).
template <class VertexDescriptor>
struct Curvature_line_singularity
{
  VertexDescriptor vertex;  ///< the vertex
  int twice_index = 0;      ///< twice its index: +1 lemon or monstar, -1 star
  bool on_boundary = false; ///< whether the vertex is on the boundary
  /// The modulus of the smoothed traceless curvature tensor around the vertex, relative to
  /// its mean over the mesh: small near an umbilic.
  double relative_anisotropy = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The singularities of a curvature line field, with the Gauss-Bonnet bookkeeping.
template <class VertexDescriptor>
struct Curvature_line_field_singularities
{
  std::vector<Curvature_line_singularity<VertexDescriptor>> singularities; ///< all vertices of nonzero index
  /// Sum of twice the indices over all vertices, boundary included. By the discrete
  /// Poincare-Hopf relation it equals the cone curvature, over \f$\pi\f$, that Gauss-Bonnet
  /// asks of a layout whose boundary edges meet the \f$v\f$ axis at their `alpha`.
  int total_twice_index = 0;
  int interior_twice_index = 0; ///< the same over interior vertices
  /// Largest distance of a computed index to its integer (round-off, about 1e-12).
  double index_rounding = 0;
  std::size_t smoothing_iterations = 0; ///< conjugate gradient iterations of the smoothing
  double smoothing_residual = 0;        ///< the relative residual it reached
};

namespace internal {

/// The traceless part of the shape operator per face, as a complex number in the face's
/// frame: argument twice the angle of dmax, modulus (kmax - kmin)/2, averaged over the
/// three corners.
inline std::vector<std::complex<double>> face_traceless_curvature(const Face_connection& c,
                                                                  const Vertex_curvature_samples& samples)
{
  std::vector<std::complex<double>> q(c.mesh.number_of_faces());
  for(std::size_t f = 0; f < q.size(); ++f)
  {
    std::complex<double> sum = 0;
    for(int v : c.mesh.corner_vertex[f])
    {
      const Eigen::Vector3d& n = c.face_normal[f];
      const Eigen::Vector3d& direction = samples.direction[std::size_t(v)];
      const Eigen::Vector3d d = direction - direction.dot(n) * n;
      if(!(d.squaredNorm() > 0)) continue;
      sum += std::polar(samples.half_difference[std::size_t(v)], 2 * c.frame_angle(int(f), d));
    }
    q[f] = sum / 3.0;
  }
  return q;
}

/// Calls `body(i, sums)` for every i in [0, n) and returns the sums it accumulated. The
/// indices go in fixed chunks, in parallel with TBB when it is available; each chunk has its
/// own sums, added in chunk order, so the result does not depend on the threads.
template <class Body>
std::array<double, 2> chunked_sums(std::size_t n, const Body& body)
{
  constexpr std::size_t chunk = 8192;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<std::array<double, 2>> partial(chunks, std::array<double, 2>{0.0, 0.0});
  auto run = [&](std::size_t k) {
    for(std::size_t i = k * chunk, end = std::min(n, i + chunk); i < end; ++i) body(i, partial[k]);
  };
#ifdef CGAL_LINKED_WITH_TBB
  if(chunks > 1)
    tbb::parallel_for(std::size_t(0), chunks, run);
  else
#endif
    for(std::size_t k = 0; k < chunks; ++k) run(k);
  std::array<double, 2> total{0.0, 0.0};
  for(const auto& s : partial)
  {
    total[0] += s[0];
    total[1] += s[1];
  }
  return total;
}

/// Minimises the connection Dirichlet energy plus the fidelity
/// \f$\ell^{-2}\sum_f A_f w_f |z_f - t_f|^2\f$ to the targets `target` with the weights `weight`
/// (see Curvature_line_singularity_parameters::smoothing_length): the Hermitian system
/// \f$(D - W) z = b\f$ with one row per face and at most three neighbours per row, solved by
/// conjugate gradients from `start` with the diagonal as preconditioner. The rows are kept
/// as fixed-size arrays rather than a sparse matrix: no assembly, and a product that reads
/// each face once. Stops when \f$\|b - Az\| \le\f$ `tolerance` \f$\|b\|\f$.
inline std::vector<std::complex<double>> smooth_line_field(const Face_connection& c, const std::vector<double>& weight,
                                                           const std::vector<std::complex<double>>& target,
                                                           const std::vector<std::complex<double>>& start,
                                                           double length, double tolerance, std::size_t max_iterations,
                                                           std::size_t& iterations, double& residual)
{
  using Complex = std::complex<double>;
  iterations = 0;
  residual = 0;
  if(!(length > 0)) return target;
  const Indexed_triangle_mesh& mesh = c.mesh;
  const std::size_t nf = mesh.number_of_faces();
  const double fidelity = 1.0 / (length * length);
  // Row f: diagonal[f] z_f + sum_k coefficient[3f + k] z_neighbour[3f + k], the neighbour
  // across side k.
  std::vector<double> diagonal(nf, 0.0);
  std::vector<int> neighbour(3 * nf, -1);
  std::vector<Complex> coefficient(3 * nf, Complex(0, 0));
  for(std::size_t f = 0; f < nf; ++f) diagonal[f] = fidelity * c.face_area[f] * weight[f];
  for(std::size_t e = 0; e < mesh.number_of_edges(); ++e)
  {
    if(mesh.is_border_edge(int(e)) || !(c.edge_dual_length[e] > 0)) continue;
    const int in_f = mesh.edge_sides[e][0], in_g = mesh.edge_sides[e][1], f = in_f / 3, g = in_g / 3;
    const double w = c.edge_length[e] / c.edge_dual_length[e];
    diagonal[std::size_t(f)] += w;
    diagonal[std::size_t(g)] += w;
    // w |z_g - r z_f|^2 with r = exp(2 i transport): entry (g, f) = -w r, (f, g) = -w conj(r).
    const Complex r = std::polar(1.0, 2 * c.edge_transport[e]);
    neighbour[std::size_t(in_g)] = f;
    coefficient[std::size_t(in_g)] = -w * r;
    neighbour[std::size_t(in_f)] = g;
    coefficient[std::size_t(in_f)] = -w * std::conj(r);
  }
  auto row_product = [&](const std::vector<Complex>& x, std::size_t f) {
    Complex sum = diagonal[f] * x[f];
    for(std::size_t k = 3 * f; k < 3 * f + 3; ++k)
      if(neighbour[k] >= 0) sum += coefficient[k] * x[std::size_t(neighbour[k])];
    return sum;
  };
  auto precondition = [&](std::size_t f, const Complex& x) { return diagonal[f] > 0 ? x / diagonal[f] : x; };
  auto re_dot = [](const Complex& x, const Complex& y) { return x.real() * y.real() + x.imag() * y.imag(); };

  // The iteration in three fused passes over the faces; s = D^-1 r is never stored.
  std::vector<Complex> z = start, r(nf), p(nf), Ap(nf);
  std::array<double, 2> sums = chunked_sums(nf, [&](std::size_t f, std::array<double, 2>& sum) {
    const Complex b = fidelity * c.face_area[f] * weight[f] * target[f];
    r[f] = b - row_product(z, f);
    sum[0] += std::norm(b);
    sum[1] += std::norm(r[f]);
  });
  const double b_norm2 = sums[0];
  const double threshold = tolerance * tolerance * b_norm2;
  double r_norm2 = sums[1];
  if(r_norm2 > threshold && b_norm2 > 0)
  {
    double rs = chunked_sums(nf, [&](std::size_t f, std::array<double, 2>& sum) {
      p[f] = precondition(f, r[f]);
      sum[0] += re_dot(r[f], p[f]);
    })[0];
    while(iterations < max_iterations)
    {
      const double pAp = chunked_sums(nf, [&](std::size_t f, std::array<double, 2>& sum) {
        Ap[f] = row_product(p, f);
        sum[0] += re_dot(p[f], Ap[f]);
      })[0];
      if(!(pAp > 0)) break; // only at a zero search direction, or on non-finite input
      const double alpha = rs / pAp;
      sums = chunked_sums(nf, [&](std::size_t f, std::array<double, 2>& sum) {
        z[f] += alpha * p[f];
        r[f] -= alpha * Ap[f];
        sum[0] += std::norm(r[f]);
        sum[1] += re_dot(r[f], precondition(f, r[f]));
      });
      ++iterations;
      r_norm2 = sums[0];
      if(!(r_norm2 > threshold)) break;
      const double beta = sums[1] / rs;
      rs = sums[1];
      chunked_sums(nf, [&](std::size_t f, std::array<double, 2>&) { p[f] = precondition(f, r[f]) + beta * p[f]; });
    }
  }
  residual = b_norm2 > 0 ? std::sqrt(r_norm2 / b_norm2) : 0;
  if(!(residual < 1e3 * tolerance))
    throw std::runtime_error("the smoothing of the curvature line field did not converge (relative residual " +
                             std::to_string(residual) + " after " + std::to_string(iterations) + " iterations)");
  return z;
}

/// A smooth line field of the mesh, of unit modulus per face (zero where it vanishes), on
/// the way to the smoothest one (the eigenvector of the smallest eigenvalue of the
/// connection Laplacian): the mesh's axis of largest extent projected onto every face, which
/// on a dome or a cap is smooth and has no singularity, then four steps of inverse iteration
/// with a shift of one over the square of a tenth of the mesh's size, at most five edge
/// lengths, which smooth out what the projection leaves of the mesh's creases.
inline std::vector<std::complex<double>> axis_line_field(const Face_connection& c, double tolerance,
                                                              std::size_t max_iterations)
{
  using Complex = std::complex<double>;
  const Indexed_triangle_mesh& mesh = c.mesh;
  const std::size_t nf = mesh.number_of_faces();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for(const Eigen::Vector3d& p : mesh.points) centroid += p;
  centroid /= double(std::max<std::size_t>(1, mesh.points.size()));
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for(const Eigen::Vector3d& p : mesh.points) covariance += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(covariance);
  const Eigen::Vector3d axis = axes.eigenvectors().col(2);
  std::vector<Complex> z(nf);
  double area = 0;
  for(std::size_t f = 0; f < nf; ++f)
  {
    const Eigen::Vector3d& n = c.face_normal[f];
    const Eigen::Vector3d d = axis - axis.dot(n) * n;
    z[f] = d.squaredNorm() > 0 ? std::polar(d.squaredNorm(), 2 * c.frame_angle(int(f), d)) : Complex(0, 0);
    area += c.face_area[f];
  }
  const double length = std::clamp(0.1 * std::sqrt(area), 2 * mesh.mean_edge_length, 5 * mesh.mean_edge_length);
  const std::vector<double> weight(nf, 1.0);
  for(int step = 0; step < 4; ++step)
  {
    std::size_t iterations = 0;
    double residual = 0;
    z = smooth_line_field(c, weight, z, z, length, tolerance, max_iterations, iterations, residual);
    double norm = 0;
    for(std::size_t f = 0; f < nf; ++f) norm += c.face_area[f] * std::norm(z[f]);
    if(!(norm > 0)) break;
    const double scale = std::sqrt(area / norm);
    for(Complex& x : z) x *= scale;
  }
  for(Complex& x : z) x = std::abs(x) > 0 ? x / std::abs(x) : Complex(0, 0);
  return z;
}

/// The curvature line field per face (see Curvature_line_singularity_parameters): the
/// estimate `samples` where the vertex `confidence` says its directions are defined,
/// continued where they are not.
inline std::vector<std::complex<double>> continued_line_field(const Face_connection& c,
                                                              const Vertex_curvature_samples& samples,
                                                              const std::vector<double>& confidence,
                                                              const Curvature_line_singularity_parameters& settings,
                                                              std::size_t& iterations, double& residual)
{
  using Complex = std::complex<double>;
  const Indexed_triangle_mesh& mesh = c.mesh;
  const std::size_t nf = mesh.number_of_faces();
  const std::vector<Complex> q = face_traceless_curvature(c, samples);
  iterations = 0;
  residual = 0;
  if(!(settings.smoothing_length > 0)) return q;
  std::vector<double> face_confidence(nf, 0.0);
  double defined_area = 0, undefined_area = 0, defined_modulus = 0;
  for(std::size_t f = 0; f < nf; ++f)
  {
    for(int v : mesh.corner_vertex[f]) face_confidence[f] += confidence[std::size_t(v)] / 3;
    defined_area += face_confidence[f] * c.face_area[f];
    undefined_area += (1 - face_confidence[f]) * c.face_area[f];
    defined_modulus += face_confidence[f] * c.face_area[f] * std::abs(q[f]);
  }
  const double mean_modulus = defined_area > 0 && defined_modulus > 0 ? defined_modulus / defined_area : 1.0;
  const double epsilon = settings.undefined_field_weight;
  // The smooth field s matters only where large parts are undefined; around an umbilic
  // the continuation alone fills the gap.
  std::vector<Complex> smooth;
  if(epsilon > 0 && undefined_area > 0.01 * (defined_area + undefined_area))
    smooth = axis_line_field(c, settings.solver_tolerance, settings.max_solver_iterations);
  // Nothing defined to continue: the field is the smooth one.
  if(!smooth.empty() && defined_area < 0.01 * (defined_area + undefined_area)) return smooth;
  std::vector<double> weight(nf);
  std::vector<Complex> target(nf);
  for(std::size_t f = 0; f < nf; ++f)
  {
    const double defined = face_confidence[f], undefined = smooth.empty() ? 0.0 : epsilon * (1 - defined);
    weight[f] = defined + undefined;
    const Complex sum = defined * q[f] / mean_modulus + (smooth.empty() ? Complex(0, 0) : undefined * smooth[f]);
    target[f] = weight[f] > 0 ? sum / weight[f] : Complex(0, 0);
  }
  return smooth_line_field(c, weight, target, target, settings.smoothing_length * mesh.mean_edge_length,
                           settings.solver_tolerance, settings.max_solver_iterations, iterations, residual);
}

/// The values of an edge property map, by the edge ids of an indexed triangle mesh.
template <class EdgeDescriptor, class EdgeValueMap>
std::vector<double> edge_values(const std::vector<EdgeDescriptor>& edge_handles, EdgeValueMap values)
{
  std::vector<double> out(edge_handles.size());
  for(std::size_t e = 0; e < out.size(); ++e) out[e] = CGAL::to_double(get(values, edge_handles[e]));
  return out;
}

/// The singularities of the smoothed field and the anisotropy around them.
struct Singularity_analysis
{
  std::vector<int> twice_index;          // per vertex
  std::vector<double> vertex_anisotropy; // mean |z| of the faces around each vertex
  double mean_anisotropy = 0;
  double index_rounding = 0;
  std::size_t iterations = 0;
  double residual = 0;
};

/// Smooths the field of `samples` as `settings` say and takes its indices, the line angles
/// `edge_alpha` closing the loops at the border.
inline Singularity_analysis analyse_singularities(const Face_connection& c, const Vertex_curvature_samples& samples,
                                                  const std::vector<double>& edge_alpha,
                                                  const Curvature_line_singularity_parameters& settings)
{
  const Indexed_triangle_mesh& mesh = c.mesh;
  Singularity_analysis a;
  const std::vector<std::complex<double>> z = continued_line_field(
    c, samples, curvature_line_confidence(mesh, samples, settings.confidence), settings, a.iterations, a.residual);
  std::vector<double> psi(z.size());
  for(std::size_t f = 0; f < z.size(); ++f) psi[f] = std::arg(z[f]);
  a.twice_index = vertex_twice_indices(c, psi, edge_alpha, &a.index_rounding);

  a.vertex_anisotropy.assign(mesh.number_of_vertices(), 0.0);
  double total_area = 0;
  for(std::size_t f = 0; f < z.size(); ++f)
  {
    a.mean_anisotropy += c.face_area[f] * std::abs(z[f]);
    total_area += c.face_area[f];
  }
  a.mean_anisotropy = total_area > 0 ? a.mean_anisotropy / total_area : 0;
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    double sum = 0;
    int faces = 0;
    for(int j = mesh.star_offsets[v]; j < mesh.star_offsets[v + 1]; ++j)
      if(mesh.star_corners[std::size_t(j)] >= 0)
      {
        sum += std::abs(z[std::size_t(mesh.star_corners[std::size_t(j)] / 3)]);
        ++faces;
      }
    a.vertex_anisotropy[v] = faces > 0 ? sum / faces : 0;
  }
  return a;
}

template <class VertexDescriptor>
Curvature_line_field_singularities<VertexDescriptor> to_singularities(const Indexed_triangle_mesh& mesh,
                                                                      const std::vector<VertexDescriptor>& vertex_handles,
                                                                      const Singularity_analysis& a)
{
  Curvature_line_field_singularities<VertexDescriptor> s;
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    const int t = a.twice_index[v];
    s.total_twice_index += t;
    if(!mesh.on_border[v]) s.interior_twice_index += t;
    if(t == 0) continue;
    const double relative = a.mean_anisotropy > 0 ? a.vertex_anisotropy[v] / a.mean_anisotropy : 0;
    s.singularities.push_back({vertex_handles[v], t, bool(mesh.on_border[v]), relative});
  }
  s.index_rounding = a.index_rounding;
  s.smoothing_iterations = a.iterations;
  s.smoothing_residual = a.residual;
  return s;
}

/// The doubled angle, in the tangent frame (`b1`, `b2`) of vertex v, of the mean of the
/// field `z` over the faces of v, on doubled angles weighted by area and modulus.
inline std::complex<double> vertex_line_field(const Face_connection& c, const std::vector<std::complex<double>>& z,
                                              std::size_t v, const Eigen::Vector3d& b1, const Eigen::Vector3d& b2)
{
  const Indexed_triangle_mesh& mesh = c.mesh;
  std::complex<double> sum = 0;
  for(int j = mesh.star_offsets[v]; j < mesh.star_offsets[v + 1]; ++j)
  {
    if(mesh.star_corners[std::size_t(j)] < 0) continue;
    const std::size_t f = std::size_t(mesh.star_corners[std::size_t(j)] / 3);
    const double a = 0.5 * std::arg(z[f]);
    const Eigen::Vector3d d = std::cos(a) * c.face_e1[f] + std::sin(a) * c.face_e2[f];
    sum += c.face_area[f] * std::abs(z[f]) * std::polar(1.0, 2 * std::atan2(d.dot(b2), d.dot(b1)));
  }
  return sum;
}

/// The unit direction of doubled angle `doubled` in the frame (`b1`, `b2`).
inline Eigen::Vector3d frame_direction(const std::complex<double>& doubled, const Eigen::Vector3d& b1,
                                       const Eigen::Vector3d& b2)
{
  const double a = 0.5 * std::arg(doubled);
  return std::cos(a) * b1 + std::sin(a) * b2;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `smooth_curvature_line_field()` and `continue_curvature_line_field()` did.
struct Curvature_line_smoothing_report
{
  std::size_t iterations = 0; ///< conjugate gradient iterations
  double residual = 0;        ///< relative residual reached
  Curvature_line_confidence_report confidence; ///< how well the estimated directions are defined
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Smooths the maximal curvature line field as the singularity detection does (see
/// `Curvature_line_singularity_parameters::smoothing_length`) and writes it back per vertex:
/// the unit direction in the vertex's tangent plane (normal: the area-weighted normal of its
/// faces) of the mean, on doubled angles weighted by area and anisotropy, of the smoothed
/// field of its faces. Edge angles computed from it (`compute_curvature_line_angles()`) are
/// far less noisy near umbilics.
///
/// \tparam VertexOutputDirectionMap a writable property map from vertices to a 3D vector
///         type constructible from three `double`
/// \param tm the mesh
/// \param kmax, kmin principal curvatures
/// \param dmax unit directions of maximal curvature
/// \param smoothed_dmax receives the smoothed directions
/// \param settings the smoothing and the confidence, as for the singularity detection
/// \param np optional `vertex_point_map`
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class VertexOutputDirectionMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_smoothing_report
smooth_curvature_line_field(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                            VertexDirectionMap dmax, VertexOutputDirectionMap smoothed_dmax,
                            const Curvature_line_singularity_parameters& settings = {},
                            const NamedParameters& np = parameters::default_values())
{
  using Vector = typename boost::property_traits<VertexOutputDirectionMap>::value_type;
  const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm, np);
  const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, np);
  const internal::Face_connection c(mesh);
  internal::check_confidence_parameters(settings.confidence);
  const internal::Vertex_curvature_samples samples(handles.vertex_handles, kmax, kmin, dmax);
  const std::vector<double> confidence = internal::curvature_line_confidence(mesh, samples, settings.confidence);
  Curvature_line_smoothing_report report;
  report.confidence = internal::confidence_report(mesh, confidence);
  const std::vector<std::complex<double>> z =
    internal::continued_line_field(c, samples, confidence, settings, report.iterations, report.residual);
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    const Eigen::Vector3d n = mesh.vertex_normal(int(v));
    if(!(n.squaredNorm() > 0)) continue;
    const Eigen::Vector3d b1 = n.unitOrthogonal(), b2 = n.cross(b1);
    const Eigen::Vector3d d = internal::frame_direction(internal::vertex_line_field(c, z, v, b1, b2), b1, b2);
    put(smoothed_dmax, handles.vertex_handles[v], Vector(d.x(), d.y(), d.z()));
  }
  return report;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The curvature line field that the layout follows, per vertex: the estimated direction
/// `dmax` where it is defined (confidence 1, `compute_curvature_line_confidence()`), the
/// direction of the field of the singularity detection where it is not (confidence 0: a
/// sphere, a plane, the neighbourhood of an umbilic), and in between their mean on doubled
/// angles, weighted by the confidence. Where nothing is defined the field is a
/// smooth line field of the mesh (its longest axis projected and smoothed), which on a disk
/// like a spherical cap has no singularity; where a defined part surrounds an undefined one, it continues the defined
/// field smoothly (see `Curvature_line_singularity_parameters::smoothing_length`). Edge
/// angles computed from it (`compute_curvature_line_angles()`) give boundary angles that
/// follow the field, not the noise of the estimate; the cones of
/// `detect_curvature_line_cones()` with the same `settings` are the singularities of the
/// same field.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): after the curvature estimate, and
/// again with the coarser settings of a repeated cone detection; its edge angles are the
/// \f$\alpha\f$ of the layout and of the modulus.
///
/// \tparam VertexOutputDirectionMap a writable property map from vertices to a 3D vector
///         type constructible from three `double`
/// \tparam VertexConfidenceMap a writable property map from vertices to `double`
/// \param tm the mesh
/// \param kmax, kmin principal curvatures
/// \param dmax unit directions of maximal curvature
/// \param line_dmax receives the directions of the field
/// \param confidence receives the confidence of every vertex
/// \param settings the field's smoothing and confidence, as for the cone detection
/// \param np optional `vertex_point_map`
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class VertexOutputDirectionMap,
          class VertexConfidenceMap, class NamedParameters = parameters::Default_named_parameters>
Curvature_line_smoothing_report
continue_curvature_line_field(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                              VertexDirectionMap dmax, VertexOutputDirectionMap line_dmax,
                              VertexConfidenceMap confidence,
                              const Curvature_line_singularity_parameters& settings = {},
                              const NamedParameters& np = parameters::default_values())
{
  using Vector = typename boost::property_traits<VertexOutputDirectionMap>::value_type;
  internal::check_confidence_parameters(settings.confidence);
  const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm, np);
  const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, np);
  const internal::Face_connection c(mesh);
  const internal::Vertex_curvature_samples samples(handles.vertex_handles, kmax, kmin, dmax);
  const std::vector<double> vertex_confidence = internal::curvature_line_confidence(mesh, samples, settings.confidence);
  Curvature_line_smoothing_report report;
  report.confidence = internal::confidence_report(mesh, vertex_confidence);
  std::vector<std::complex<double>> z;
  if(report.confidence.defined_vertices < mesh.number_of_vertices())
    z = internal::continued_line_field(c, samples, vertex_confidence, settings, report.iterations, report.residual);
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
  {
    const auto handle = handles.vertex_handles[v];
    put(confidence, handle, vertex_confidence[v]);
    const Eigen::Vector3d n = mesh.vertex_normal(int(v));
    const Eigen::Vector3d& estimate = samples.direction[v];
    if(vertex_confidence[v] >= 1 || !(n.squaredNorm() > 0))
    {
      put(line_dmax, handle, Vector(estimate.x(), estimate.y(), estimate.z()));
      continue;
    }
    const Eigen::Vector3d b1 = n.unitOrthogonal(), b2 = n.cross(b1);
    const std::complex<double> field = internal::vertex_line_field(c, z, v, b1, b2);
    const std::complex<double> estimated = std::polar(1.0, 2 * std::atan2(estimate.dot(b2), estimate.dot(b1)));
    const double w = vertex_confidence[v];
    const std::complex<double> mean =
      w * estimated + (1 - w) * (std::abs(field) > 0 ? field / std::abs(field) : std::complex<double>(0, 0));
    const Eigen::Vector3d d = internal::frame_direction(std::abs(mean) > 0 ? mean : estimated, b1, b2);
    put(line_dmax, handle, Vector(d.x(), d.y(), d.z()));
  }
  return report;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Finds the singularities of the maximal curvature line field: the vertices around which
/// the field, a direction modulo \f$\pi\f$, turns by \f$\pm\pi\f$ relative to the parallel
/// transport of the mesh.
///
/// The field is taken per face (the estimated directions `dmax` at the corners averaged as
/// a traceless curvature tensor, then smoothed as `settings.smoothing_length` says); the
/// transport across an edge is exact (the two faces unfolded about it), so the holonomy
/// around an interior vertex is its angle defect and the singularities are at vertices. At
/// boundary vertices the loop is closed through the boundary edges, with the field at the
/// edge's line angle `alpha` and the interior angle of `compute_boundary_angles()`: the
/// indices of all vertices then add up exactly to the cone curvature that Gauss-Bonnet asks
/// of the layout (discrete Poincare-Hopf), whatever the field.
///
/// \tparam TriangleMesh a model of `FaceListGraph`, `EdgeListGraph` and `HalfedgeListGraph`
///         (triangles, oriented, a manifold with boundary)
/// \tparam VertexCurvatureMap a readable property map from vertices to a number type
/// \tparam VertexDirectionMap a readable property map from vertices to a 3D vector type
/// \tparam EdgeAngleMap a readable property map from edges to `double` (paper eq. 1)
/// \tparam NamedParameters optional `vertex_point_map`
///
/// \param tm the mesh
/// \param kmax, kmin principal curvatures (only \f$|k_{max}-k_{min}|\f$ is used)
/// \param dmax unit directions of maximal curvature (their sign is irrelevant)
/// \param alpha line angle of every edge; only the boundary edges are read
/// \param settings the smoothing of the field
/// \param np optional `vertex_point_map`
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class EdgeAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_field_singularities<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
compute_curvature_line_singularities(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                                     VertexDirectionMap dmax, EdgeAngleMap alpha,
                                     const Curvature_line_singularity_parameters& settings = {},
                                     const NamedParameters& np = parameters::default_values())
{
  const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm, np);
  const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, np);
  const internal::Singularity_analysis a =
    internal::analyse_singularities(internal::Face_connection(mesh),
                                    internal::Vertex_curvature_samples(handles.vertex_handles, kmax, kmin, dmax),
                                    internal::edge_values(handles.edge_handles, alpha), settings);
  return internal::to_singularities(mesh, handles.vertex_handles, a);
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H
