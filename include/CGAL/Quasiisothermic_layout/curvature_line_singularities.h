// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>
#include <CGAL/Quasiisothermic_layout/internal/line_field_connection.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Dense>

#include <boost/graph/graph_traits.hpp>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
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
  /// \f$\sum_e w_e |z_g - r_e z_f|^2 + \ell^{-2}\sum_f A_f |z_f - q_f|^2\f$: the Dirichlet
  /// energy of the discrete Levi-Civita connection (Kn&ouml;ppel, Crane, Pinkall,
  /// Schr&ouml;der 2013, "Globally optimal direction fields") plus fidelity to the estimate
  /// \f$q\f$. The fidelity is weighted by \f$|k_{max}-k_{min}|\f$ through the modulus of
  /// \f$q\f$, so near umbilics, where the estimated directions are noise, the field is
  /// interpolated from around them.
  double smoothing_length = 2.0;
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

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where the umbilic of a cone was located: the zero of the linear least-squares fit of the
/// traceless curvature tensor around the cone's vertex (step 3 of
/// `detect_curvature_line_cones()`), a point in the vertex's tangent plane, in the
/// coordinates of the vertex point map. `place_cones_at_umbilics()` moves the cone there.
template <class VertexDescriptor>
struct Located_umbilic
{
  VertexDescriptor cone_vertex; ///< the vertex that carries the cone
  std::array<double, 3> point;  ///< the located umbilic
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The cones for a curvature-aligned layout, and how they were found.
template <class VertexDescriptor>
struct Curvature_line_cones
{
  std::vector<Cone<VertexDescriptor>> cones; ///< sorted by vertex index
  /// The umbilics located for the cones of lone singularities, in the order of `cones`.
  std::vector<Located_umbilic<VertexDescriptor>> umbilics;
  Curvature_line_field_singularities<VertexDescriptor> field; ///< before cancellation
  int required_curvature_over_pi = 0;   ///< the total asked for by the caller
  int cancelled = 0;        ///< singularities removed in clusters of zero net index
  int moved_inwards = 0;    ///< boundary singularities placed at an interior vertex
  int relocated = 0;        ///< cones moved to the vertex nearest the located umbilic
  /// \f$-\pi\f$ cones moved off a vertex of fewer than `Curvature_line_singularity_parameters::min_negative_cone_valence` triangles
  int moved_to_higher_valence = 0;
  /// Cones removed to reconcile the total with the required one (see detect_curvature_line_cones()).
  int removed = 0;
  int added = 0; ///< cones added for the same reason
};

namespace internal {

/// The traceless part of the shape operator per face, as a complex number in the face's
/// frame: argument twice the angle of dmax, modulus (kmax - kmin)/2, averaged over the
/// three corners.
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap>
std::vector<std::complex<double>> face_traceless_curvature(const Face_connection<TriangleMesh>& c,
                                                           VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                                                           VertexDirectionMap dmax)
{
  std::vector<Eigen::Vector3d> direction(c.vertex_handles.size());
  std::vector<double> half_difference(c.vertex_handles.size());
  for(std::size_t v = 0; v < c.vertex_handles.size(); ++v)
  {
    const auto& d = get(dmax, c.vertex_handles[v]);
    direction[v] = Eigen::Vector3d(CGAL::to_double(d.x()), CGAL::to_double(d.y()), CGAL::to_double(d.z()));
    half_difference[v] = 0.5 * std::abs(CGAL::to_double(get(kmax, c.vertex_handles[v])) - CGAL::to_double(get(kmin, c.vertex_handles[v])));
  }
  std::vector<std::complex<double>> q(c.face_handles.size());
  for(std::size_t f = 0; f < c.face_handles.size(); ++f)
  {
    std::complex<double> sum = 0;
    for(int v : c.face_vertex[f])
    {
      const Eigen::Vector3d& n = c.face_normal[f];
      const Eigen::Vector3d d = direction[v] - direction[v].dot(n) * n;
      if(!(d.squaredNorm() > 0)) continue;
      sum += std::polar(half_difference[v], 2 * c.frame_angle(int(f), d));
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

/// Minimises the connection Dirichlet energy plus area-weighted fidelity to q (see
/// Curvature_line_singularity_parameters::smoothing_length): the Hermitian system
/// \f$(D - W) z = b\f$ with one row per face and at most three neighbours per row, solved by
/// conjugate gradients with the diagonal as preconditioner. The rows are kept as fixed-size
/// arrays rather than a sparse matrix: no assembly, and a product that reads each face once.
/// Stops when \f$\|b - Az\| \le\f$ `tolerance` \f$\|b\|\f$.
template <class TriangleMesh>
std::vector<std::complex<double>> smooth_line_field(const Face_connection<TriangleMesh>& c,
                                                    const std::vector<std::complex<double>>& q, double length,
                                                    double tolerance, std::size_t max_iterations,
                                                    std::size_t& iterations, double& residual)
{
  using Complex = std::complex<double>;
  iterations = 0;
  residual = 0;
  if(!(length > 0)) return q;
  const std::size_t nf = c.face_handles.size();
  const double fidelity = 1.0 / (length * length);
  // Row f: diagonal[f] z_f + sum_k coefficient[3f + k] z_neighbour[3f + k].
  std::vector<double> diagonal(nf, 0.0);
  std::vector<int> neighbour(3 * nf, -1);
  std::vector<Complex> coefficient(3 * nf, Complex(0, 0));
  std::vector<unsigned char> slots(nf, 0);
  for(std::size_t f = 0; f < nf; ++f) diagonal[f] = fidelity * c.face_area[f];
  for(std::size_t e = 0; e < c.edge_handles.size(); ++e)
  {
    const int f = c.edge_face[e][0], g = c.edge_face[e][1];
    if(f < 0 || g < 0 || !(c.edge_dual_length[e] > 0)) continue;
    if(slots[std::size_t(f)] == 3 || slots[std::size_t(g)] == 3)
      throw std::invalid_argument("smooth_line_field: a face with more than three neighbours");
    const double w = c.edge_length[e] / c.edge_dual_length[e];
    diagonal[std::size_t(f)] += w;
    diagonal[std::size_t(g)] += w;
    // w |z_g - r z_f|^2 with r = exp(2 i transport): entry (g, f) = -w r, (f, g) = -w conj(r).
    const Complex r = std::polar(1.0, 2 * c.edge_transport[e]);
    const std::size_t in_g = 3 * std::size_t(g) + slots[std::size_t(g)]++;
    const std::size_t in_f = 3 * std::size_t(f) + slots[std::size_t(f)]++;
    neighbour[in_g] = f;
    coefficient[in_g] = -w * r;
    neighbour[in_f] = g;
    coefficient[in_f] = -w * std::conj(r);
  }
  slots = std::vector<unsigned char>();
  auto row_product = [&](const std::vector<Complex>& x, std::size_t f) {
    Complex sum = diagonal[f] * x[f];
    for(std::size_t k = 3 * f; k < 3 * f + 3; ++k)
      if(neighbour[k] >= 0) sum += coefficient[k] * x[std::size_t(neighbour[k])];
    return sum;
  };
  auto precondition = [&](std::size_t f, const Complex& x) { return diagonal[f] > 0 ? x / diagonal[f] : x; };
  auto re_dot = [](const Complex& x, const Complex& y) { return x.real() * y.real() + x.imag() * y.imag(); };

  // The iteration in three fused passes over the faces; s = D^-1 r is never stored.
  std::vector<Complex> z = q, r(nf), p(nf), Ap(nf);
  std::array<double, 2> sums = chunked_sums(nf, [&](std::size_t f, std::array<double, 2>& sum) {
    r[f] = fidelity * c.face_area[f] * q[f] - row_product(z, f);
    sum[0] += std::norm(fidelity * c.face_area[f] * q[f]);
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

/// Everything the detection computes, on the array view of the mesh.
template <class TriangleMesh>
struct Singularity_analysis
{
  std::vector<int> twice_index;          // per vertex
  std::vector<double> vertex_anisotropy; // mean |z| of the faces around each vertex
  double mean_anisotropy = 0;
  double index_rounding = 0;
  std::size_t iterations = 0;
  double residual = 0;
};

template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class EdgeAngleMap>
Singularity_analysis<TriangleMesh> analyse_singularities(const Face_connection<TriangleMesh>& c,
                                                         VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                                                         VertexDirectionMap dmax, EdgeAngleMap alpha,
                                                         const Curvature_line_singularity_parameters& settings)
{
  Singularity_analysis<TriangleMesh> a;
  const std::vector<std::complex<double>> q = face_traceless_curvature(c, kmax, kmin, dmax);
  const std::vector<std::complex<double>> z =
    smooth_line_field(c, q, settings.smoothing_length * c.mean_edge_length, settings.solver_tolerance,
                      settings.max_solver_iterations, a.iterations, a.residual);
  std::vector<double> psi(z.size());
  for(std::size_t f = 0; f < z.size(); ++f) psi[f] = std::arg(z[f]);
  std::vector<double> edge_alpha(c.edge_handles.size(), 0.0);
  for(std::size_t e = 0; e < c.edge_handles.size(); ++e) edge_alpha[e] = CGAL::to_double(get(alpha, c.edge_handles[e]));
  a.twice_index = vertex_twice_indices(c, psi, edge_alpha, &a.index_rounding);

  a.vertex_anisotropy.assign(c.vertex_handles.size(), 0.0);
  double total_area = 0;
  for(std::size_t f = 0; f < z.size(); ++f)
  {
    a.mean_anisotropy += c.face_area[f] * std::abs(z[f]);
    total_area += c.face_area[f];
  }
  a.mean_anisotropy = total_area > 0 ? a.mean_anisotropy / total_area : 0;
  for(std::size_t v = 0; v < c.vertex_handles.size(); ++v)
  {
    const int begin = c.star_offset[v], end = c.star_offset[v + 1];
    double sum = 0;
    for(int k = begin; k < end; ++k) sum += std::abs(z[c.star_face[k]]);
    a.vertex_anisotropy[v] = end > begin ? sum / (end - begin) : 0;
  }
  return a;
}

template <class TriangleMesh>
Curvature_line_field_singularities<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
to_singularities(const Face_connection<TriangleMesh>& c, const Singularity_analysis<TriangleMesh>& a)
{
  Curvature_line_field_singularities<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> s;
  for(std::size_t v = 0; v < c.vertex_handles.size(); ++v)
  {
    const int t = a.twice_index[v];
    s.total_twice_index += t;
    if(!c.on_boundary[v]) s.interior_twice_index += t;
    if(t == 0) continue;
    const double relative = a.mean_anisotropy > 0 ? a.vertex_anisotropy[v] / a.mean_anisotropy : 0;
    s.singularities.push_back({c.vertex_handles[v], t, bool(c.on_boundary[v]), relative});
  }
  s.index_rounding = a.index_rounding;
  s.smoothing_iterations = a.iterations;
  s.smoothing_residual = a.residual;
  return s;
}

struct Umbilic_location
{
  int vertex;              // the interior vertex nearest to the umbilic
  bool located = false;    // whether the fit had a zero of the index asked for
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

/// The zero of the least-squares fit of the traceless curvature tensors of the vertices
/// within `radius` of v, in the tangent plane of v (linear, refined on a quadratic fit), and
/// the interior vertex not `taken` nearest to it; v itself, not located, when the linear fit
/// has no zero of index `sign` within the radius.
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap>
Umbilic_location locate_umbilic(const Face_connection<TriangleMesh>& c, Edge_path_distances<TriangleMesh>& paths, int v,
                                int sign, double radius, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                                VertexDirectionMap dmax, const std::vector<char>& taken)
{
  Umbilic_location result{v};
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for(int k = c.star_offset[v]; k < c.star_offset[v + 1]; ++k)
    n += c.face_area[c.star_face[k]] * c.face_normal[c.star_face[k]];
  if(!(n.squaredNorm() > 0)) return result;
  n.normalize();
  const Eigen::Vector3d b1 = n.unitOrthogonal(), b2 = n.cross(b1);
  const std::vector<int> near = paths.run({v}, radius);
  // Samples q_w at tangent coordinates (x_w, y_w).
  std::vector<Eigen::Vector2d> at;
  std::vector<std::complex<double>> q;
  for(int w : near)
  {
    const Eigen::Vector3d p = c.point[w] - c.point[v];
    const auto& d = get(dmax, c.vertex_handles[w]);
    const Eigen::Vector3d direction(CGAL::to_double(d.x()), CGAL::to_double(d.y()), CGAL::to_double(d.z()));
    const double half_difference =
      0.5 * std::abs(CGAL::to_double(get(kmax, c.vertex_handles[w])) - CGAL::to_double(get(kmin, c.vertex_handles[w])));
    at.push_back(Eigen::Vector2d(p.dot(b1), p.dot(b2)));
    q.push_back(std::polar(half_difference, 2 * std::atan2(direction.dot(b2), direction.dot(b1))));
  }
  // Least-squares fits of the real and imaginary parts over polynomials of the given degree
  // (monomials 1, x, y, x^2, xy, y^2), lengths scaled by the radius for conditioning.
  auto fit = [&](int degree, Eigen::VectorXd& cr, Eigen::VectorXd& ci) {
    const int terms = degree == 1 ? 3 : 6;
    if(int(at.size()) < 2 * terms) return false;
    Eigen::MatrixXd A(at.size(), terms);
    Eigen::VectorXd re(at.size()), im(at.size());
    for(std::size_t k = 0; k < at.size(); ++k)
    {
      const double x = at[k].x() / radius, y = at[k].y() / radius;
      A(Eigen::Index(k), 0) = 1;
      A(Eigen::Index(k), 1) = x;
      A(Eigen::Index(k), 2) = y;
      if(degree == 2)
      {
        A(Eigen::Index(k), 3) = x * x;
        A(Eigen::Index(k), 4) = x * y;
        A(Eigen::Index(k), 5) = y * y;
      }
      re[Eigen::Index(k)] = q[k].real();
      im[Eigen::Index(k)] = q[k].imag();
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if(qr.rank() < terms) return false;
    cr = qr.solve(re);
    ci = qr.solve(im);
    return true;
  };
  // The fitted field and its Jacobian at (x, y), in scaled coordinates.
  auto evaluate = [](const Eigen::VectorXd& cr, const Eigen::VectorXd& ci, const Eigen::Vector2d& z,
                     Eigen::Vector2d& value, Eigen::Matrix2d& J) {
    const double x = z.x(), y = z.y();
    value = Eigen::Vector2d(cr[0] + cr[1] * x + cr[2] * y, ci[0] + ci[1] * x + ci[2] * y);
    J << cr[1], cr[2], ci[1], ci[2];
    if(cr.size() == 6)
    {
      value += Eigen::Vector2d(cr[3] * x * x + cr[4] * x * y + cr[5] * y * y, ci[3] * x * x + ci[4] * x * y + ci[5] * y * y);
      J += (Eigen::Matrix2d() << 2 * cr[3] * x + cr[4] * y, cr[4] * x + 2 * cr[5] * y, 2 * ci[3] * x + ci[4] * y,
            ci[4] * x + 2 * ci[5] * y)
             .finished();
    }
  };
  // The zero of the linear fit, then refined by Newton's method on the quadratic fit, whose
  // zero is accurate to higher order; the linear one is kept should Newton not settle.
  Eigen::VectorXd cr, ci;
  if(!fit(1, cr, ci)) return result;
  Eigen::Vector2d value, zero = Eigen::Vector2d::Zero();
  Eigen::Matrix2d J;
  evaluate(cr, ci, zero, value, J);
  if(!(J.determinant() * sign > 0)) return result; // no zero of that index
  zero = -J.inverse() * value;
  Eigen::VectorXd quadratic_re, quadratic_im;
  if(zero.norm() <= 1 && fit(2, quadratic_re, quadratic_im))
  {
    Eigen::Vector2d z = zero;
    bool settled = false;
    for(int step = 0; step < 20 && !settled; ++step)
    {
      evaluate(quadratic_re, quadratic_im, z, value, J);
      if(!(J.determinant() * sign > 0)) break;
      const Eigen::Vector2d dz = -J.inverse() * value;
      z += dz;
      settled = dz.norm() < 1e-12;
    }
    if(settled && z.norm() <= 1) zero = z;
  }
  zero *= radius;
  if(!(zero.norm() <= radius)) return result;
  result.located = true;
  result.point = c.point[v] + zero.x() * b1 + zero.y() * b2;
  double best_distance = (c.point[v] - result.point).norm();
  for(int w : near)
  {
    if(c.on_boundary[w] || taken[w]) continue;
    const double d = (c.point[w] - result.point).norm();
    if(d < best_distance)
    {
      best_distance = d;
      result.vertex = w;
    }
  }
  return result;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `smooth_curvature_line_field()` did.
struct Curvature_line_smoothing_report
{
  std::size_t iterations = 0; ///< conjugate gradient iterations
  double residual = 0;        ///< relative residual reached
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Smooths the maximal curvature line field as the singularity detection does (see
/// `Curvature_line_singularity_parameters::smoothing_length`) and writes it back per vertex:
/// the unit direction in the vertex's tangent plane (normal: the area-weighted normal of its
/// faces) of the mean, on doubled angles weighted by area and anisotropy, of the smoothed
/// field of its faces. Edge angles computed from it (`compute_curvature_line_angles()`) are
/// far less noisy near umbilics, and so are the boundary angles of the layout.
///
/// \tparam VertexOutputDirectionMap a writable property map from vertices to a 3D vector
///         type constructible from three `double`
/// \param tm the mesh
/// \param kmax, kmin principal curvatures (only \f$|k_{max}-k_{min}|\f$ is used)
/// \param dmax unit directions of maximal curvature
/// \param smoothed_dmax receives the smoothed directions
/// \param smoothing_length in mean edge lengths
/// \param np optional `vertex_point_map`
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class VertexOutputDirectionMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_smoothing_report
smooth_curvature_line_field(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                            VertexDirectionMap dmax, VertexOutputDirectionMap smoothed_dmax,
                            double smoothing_length = Curvature_line_singularity_parameters().smoothing_length,
                            const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Vector = typename boost::property_traits<VertexOutputDirectionMap>::value_type;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const internal::Face_connection<TriangleMesh> c(tm, vpm);
  const Curvature_line_singularity_parameters defaults;
  Curvature_line_smoothing_report report;
  const std::vector<std::complex<double>> z = internal::smooth_line_field(
    c, internal::face_traceless_curvature(c, kmax, kmin, dmax), smoothing_length * c.mean_edge_length,
    defaults.solver_tolerance, defaults.max_solver_iterations, report.iterations, report.residual);
  for(std::size_t v = 0; v < c.vertex_handles.size(); ++v)
  {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for(int k = c.star_offset[v]; k < c.star_offset[v + 1]; ++k)
      n += c.face_area[c.star_face[k]] * c.face_normal[c.star_face[k]];
    if(!(n.squaredNorm() > 0)) continue;
    n.normalize();
    const Eigen::Vector3d b1 = n.unitOrthogonal(), b2 = n.cross(b1);
    std::complex<double> sum = 0;
    for(int k = c.star_offset[v]; k < c.star_offset[v + 1]; ++k)
    {
      const int f = c.star_face[k];
      const double a = 0.5 * std::arg(z[f]);
      const Eigen::Vector3d d = std::cos(a) * c.face_e1[f] + std::sin(a) * c.face_e2[f];
      sum += c.face_area[f] * std::abs(z[f]) * std::polar(1.0, 2 * std::atan2(d.dot(b2), d.dot(b1)));
    }
    const double a = 0.5 * std::arg(sum);
    const Eigen::Vector3d d = std::cos(a) * b1 + std::sin(a) * b2;
    put(smoothed_dmax, c.vertex_handles[v], Vector(d.x(), d.y(), d.z()));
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
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const internal::Face_connection<TriangleMesh> c(tm, vpm);
  return internal::to_singularities(c, internal::analyse_singularities(c, kmax, kmin, dmax, alpha, settings));
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Chooses the cones of a curvature-aligned layout: one cone of curvature \f$\pm\pi\f$ at an
/// interior vertex per singularity of index \f$\pm1/2\f$ of the maximal curvature line
/// field, with a total of `required_curvature_over_pi` (the Gauss-Bonnet requirement of the
/// boundary angles, `Boundary_angles_summary::required_cone_curvature_over_pi`).
///
/// The steps:
/// 1. The singularities of `compute_curvature_line_singularities()`.
/// 2. Clusters: singularities closer than `settings.cancellation_radius` to each other
///    (along edges, transitively) form a cluster, which keeps only its net index: a
///    spurious \f$+/-\f$ pair from noise cancels. A cluster of net index \f$n\f$ gets \f$|n|\f$ cones
///    at its interior vertices of that sign where the smoothed field is weakest (nearest the
///    umbilic); a cluster at the boundary has them at the interior neighbours of its members.
/// 3. Localisation: the cone of a cluster of net index \f$\pm1\f$ moves to the interior vertex
///    nearest the zero of a least-squares fit of the input traceless curvature tensor around
///    it (`settings.localisation_radius`; the zero is kept in `Curvature_line_cones::umbilics`):
///    the smoothing that makes the detection robust also shifts the zeros a little, and a
///    cone off its umbilic costs modulus far away. A \f$-\pi\f$ cone on a vertex of fewer than
///    `settings.min_negative_cone_valence` triangles moves to the nearest one with enough.
/// 4. Reconciliation. The cones now add up to the boundary's requirement computed from
///    `alpha` with the rule of `compute_boundary_angles()`. Should the caller's total differ
///    (other boundary angles), the least significant cones go first, those nearest the
///    boundary, where a small change of the field pushes a singularity out; only when no
///    cone of the sign to remove is left is a cone added, at the interior vertex next to the
///    boundary vertex whose interior angle was the most ambiguous choice.
///
/// \returns the cones (sorted by vertex index), and the counts of what each step did.
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class EdgeAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_cones<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
detect_curvature_line_cones(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                            VertexDirectionMap dmax, EdgeAngleMap alpha, int required_curvature_over_pi,
                            const Curvature_line_singularity_parameters& settings = {},
                            const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const internal::Face_connection<TriangleMesh> c(tm, vpm);
  const auto a = internal::analyse_singularities(c, kmax, kmin, dmax, alpha, settings);

  Curvature_line_cones<vertex_descriptor> result;
  result.field = internal::to_singularities(c, a);
  result.required_curvature_over_pi = required_curvature_over_pi;
  const std::size_t nv = c.vertex_handles.size();

  // Clusters by union-find over singularities within the radius.
  std::vector<int> singular;
  for(std::size_t v = 0; v < nv; ++v)
    if(a.twice_index[v] != 0) singular.push_back(int(v));
  std::vector<int> position(nv, -1);
  for(std::size_t k = 0; k < singular.size(); ++k) position[singular[k]] = int(k);
  internal::Union_find clustering(singular.size());
  internal::Edge_path_distances<TriangleMesh> paths(c);
  const double radius = settings.cancellation_radius * c.mean_edge_length;
  if(radius > 0)
    for(std::size_t k = 0; k < singular.size(); ++k)
      for(int w : paths.run({singular[k]}, radius))
        if(position[w] >= 0) clustering.unite(position[w], int(k));
  std::vector<std::vector<int>> clusters(singular.size());
  for(std::size_t k = 0; k < singular.size(); ++k) clusters[std::size_t(clustering.find(int(k)))].push_back(singular[k]);

  std::vector<char> is_cone(nv, 0);
  std::vector<int> cone_sign(nv, 0);
  std::vector<int> lone_cones; // the cones of clusters of net index +-1
  auto weaker = [&](int u, int w) {
    return a.vertex_anisotropy[u] != a.vertex_anisotropy[w] ? a.vertex_anisotropy[u] < a.vertex_anisotropy[w] : u < w;
  };
  for(const std::vector<int>& members : clusters)
  {
    if(members.empty()) continue;
    int net = 0;
    for(int v : members) net += a.twice_index[v];
    const int sign = net > 0 ? 1 : -1;
    int needed = std::abs(net);
    std::size_t singular_members = 0;
    for(int v : members) singular_members += std::size_t(std::abs(a.twice_index[v]));
    result.cancelled += int(singular_members) - needed;
    if(needed == 0) continue;
    // Candidates: interior members of the net sign, then other interior members, then the
    // interior neighbours of all members; weakest field first in each group.
    std::vector<int> first_choice, second_choice, third_choice;
    for(int v : members)
    {
      if(c.on_boundary[v]) continue;
      (a.twice_index[v] * sign > 0 ? first_choice : second_choice).push_back(v);
    }
    for(int v : members)
      for(int k = c.star_offset[v]; k < c.star_offset[v + 1]; ++k)
        for(int w : c.face_vertex[c.star_face[k]])
          if(!c.on_boundary[w] && position[w] < 0) third_choice.push_back(w);
    for(auto* group : {&first_choice, &second_choice, &third_choice})
    {
      std::sort(group->begin(), group->end(), weaker);
      group->erase(std::unique(group->begin(), group->end()), group->end());
    }
    bool moved = false;
    for(auto* group : {&first_choice, &second_choice, &third_choice})
    {
      for(int v : *group)
      {
        if(needed == 0) break;
        if(is_cone[v]) continue;
        is_cone[v] = 1;
        cone_sign[v] = sign;
        --needed;
        if(group == &third_choice) moved = true;
        if(std::abs(net) == 1) lone_cones.push_back(v);
      }
    }
    if(needed > 0)
    {
      // Crowded (a very noisy field): the nearest free interior vertices.
      for(int v : paths.run(members)) // nearest first
      {
        if(needed == 0) break;
        if(c.on_boundary[v] || is_cone[v]) continue;
        is_cone[v] = 1;
        cone_sign[v] = sign;
        --needed;
        moved = true;
      }
    }
    if(needed > 0)
      throw std::invalid_argument("no interior vertex is left for a cone near vertex " + std::to_string(members.front()));
    bool all_on_boundary = true;
    for(int v : members) all_on_boundary = all_on_boundary && c.on_boundary[v];
    if(moved || all_on_boundary) result.moved_inwards += std::abs(net);
  }

  // Each lone cone to the vertex nearest its umbilic.
  const double localisation = settings.localisation_radius * c.mean_edge_length;
  std::vector<char> has_umbilic(nv, 0);
  std::vector<Eigen::Vector3d> umbilic(nv, Eigen::Vector3d::Zero());
  if(localisation > 0)
    for(int v : lone_cones)
    {
      const internal::Umbilic_location l =
        internal::locate_umbilic(c, paths, v, cone_sign[v], localisation, kmax, kmin, dmax, is_cone);
      const int w = l.vertex;
      has_umbilic[w] = l.located;
      umbilic[w] = l.point;
      if(w == v) continue;
      std::swap(is_cone[v], is_cone[w]);
      std::swap(cone_sign[v], cone_sign[w]);
      ++result.relocated;
    }

  // -pi cones off vertices with too few triangles for the angle 3 pi.
  auto valence = [&](int v) { return std::size_t(c.star_offset[v + 1] - c.star_offset[v]); };
  for(std::size_t v = 0; v < nv; ++v)
  {
    if(cone_sign[v] >= 0 || valence(int(v)) >= settings.min_negative_cone_valence) continue;
    for(int w : paths.run({int(v)}, 4 * c.mean_edge_length)) // nearest first
      if(!c.on_boundary[w] && !is_cone[w] && valence(w) >= settings.min_negative_cone_valence)
      {
        std::swap(is_cone[v], is_cone[w]);
        std::swap(cone_sign[v], cone_sign[w]);
        std::swap(has_umbilic[v], has_umbilic[w]);
        std::swap(umbilic[v], umbilic[w]);
        ++result.moved_to_higher_valence;
        break;
      }
  }

  // Reconciliation with the caller's total.
  int total = 0;
  for(std::size_t v = 0; v < nv; ++v) total += cone_sign[v];
  int difference = required_curvature_over_pi - total;
  if(difference != 0)
  {
    std::vector<int> boundary;
    for(std::size_t v = 0; v < nv; ++v)
      if(c.on_boundary[v]) boundary.push_back(int(v));
    if(boundary.empty()) throw std::invalid_argument("the mesh has no boundary");
    paths.run(boundary);
    std::vector<double> to_boundary(nv);
    for(std::size_t v = 0; v < nv; ++v) to_boundary[v] = paths.distance(int(v));
    // Interior vertices next to the boundary vertices, most ambiguous interior angle first.
    std::vector<std::pair<double, int>> ambiguity;
    for(int v : boundary)
    {
      const int e_in = c.boundary_edges[v][0], e_out = c.boundary_edges[v][1];
      const double theta = boundary_interior_angle(CGAL::to_double(get(alpha, c.edge_handles[e_in])),
                                                   CGAL::to_double(get(alpha, c.edge_handles[e_out])), c.angle_sum[v]);
      ambiguity.push_back({-std::abs(theta - c.angle_sum[v]), v});
    }
    std::sort(ambiguity.begin(), ambiguity.end());
    while(difference != 0)
    {
      const int sign_to_remove = difference < 0 ? 1 : -1;
      int best = -1;
      for(std::size_t v = 0; v < nv; ++v)
        if(cone_sign[v] == sign_to_remove && (best < 0 || to_boundary[v] < to_boundary[best])) best = int(v);
      if(best >= 0)
      {
        cone_sign[best] = 0;
        is_cone[best] = 0;
        ++result.removed;
      }
      else
      {
        int chosen = -1;
        for(const auto& [key, b] : ambiguity)
        {
          for(int k = c.star_offset[b]; k < c.star_offset[b + 1] && chosen < 0; ++k)
            for(int w : c.face_vertex[c.star_face[k]])
              if(!c.on_boundary[w] && !is_cone[w])
              {
                chosen = w;
                break;
              }
          if(chosen >= 0) break;
        }
        if(chosen < 0) throw std::invalid_argument("no interior vertex is left for a cone the boundary requires");
        cone_sign[chosen] = -sign_to_remove;
        is_cone[chosen] = 1;
        ++result.added;
      }
      difference += sign_to_remove;
    }
  }
  for(std::size_t v = 0; v < nv; ++v)
    if(cone_sign[v] != 0)
    {
      result.cones.push_back({c.vertex_handles[v], cone_sign[v]});
      if(has_umbilic[v]) result.umbilics.push_back({c.vertex_handles[v], {umbilic[v].x(), umbilic[v].y(), umbilic[v].z()}});
    }
  return result;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_SINGULARITIES_H
