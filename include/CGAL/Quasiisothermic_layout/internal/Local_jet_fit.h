// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Least-squares fit of a height function z = f(x, y), a polynomial of degree <= 4, in a
// local frame (x, y tangent, z along a normal), by normal equations on fixed-size
// matrices. The sums are accumulated once per point; fits of every degree and every ball
// that the accumulated points make up are then solved from them, with the covariance of
// the second derivatives and the residual, which is what an adaptive choice of degree
// and radius needs. Also: the principal frame of a height function from its first and
// second derivatives.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOCAL_JET_FIT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOCAL_JET_FIT_H

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Principal curvatures and directions in double precision; (dmin, dmax, normal) is
/// positively oriented, i.e. dmin = dmax x normal, and kmax >= kmin.
struct Principal_frame_d
{
  double kmax = 0, kmin = 0;
  Eigen::Vector3d dmax = Eigen::Vector3d::Zero(), dmin = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
};

/// An orthonormal frame (e1, e2, n), positively oriented, at `origin`.
struct Local_frame
{
  Eigen::Vector3d origin, e1, e2, n;

  static Local_frame from_normal(const Eigen::Vector3d& origin, const Eigen::Vector3d& n)
  {
    Local_frame f;
    f.origin = origin;
    f.n = n;
    // The world axis least aligned with n, made orthogonal to it.
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    f.e1 = (Eigen::Vector3d::Unit(axis) - n[axis] * n).normalized();
    f.e2 = n.cross(f.e1);
    return f;
  }
  Eigen::Vector3d local(const Eigen::Vector3d& p) const
  {
    const Eigen::Vector3d d = p - origin;
    return Eigen::Vector3d(d.dot(e1), d.dot(e2), d.dot(n));
  }
};

/// Derivatives at the origin of a height function z = f(x, y) over a local frame.
struct Height_derivatives
{
  double fx = 0, fy = 0, fxx = 0, fxy = 0, fyy = 0;
};

/// The principal frame of the graph of `f` over `frame` at its point above the origin.
/// Curvatures are positive where the graph bends towards its normal, the one on the side
/// of `frame.n`.
inline Principal_frame_d principal_frame_of_height(const Local_frame& frame, const Height_derivatives& f)
{
  const double w = std::sqrt(1 + f.fx * f.fx + f.fy * f.fy);
  Principal_frame_d r;
  r.normal = ((-f.fx) * frame.e1 - f.fy * frame.e2 + frame.n) / w;
  // Orthonormal tangent basis of the graph, and the second fundamental form in it: a
  // tangent vector E has coordinates (E.e1, E.e2) in the basis (X_x, X_y).
  const Eigen::Vector3d E1 = (frame.e1 + f.fx * frame.n).normalized();
  const Eigen::Vector3d E2 = r.normal.cross(E1);
  const Eigen::Vector2d a(E1.dot(frame.e1), E1.dot(frame.e2)), b(E2.dot(frame.e1), E2.dot(frame.e2));
  Eigen::Matrix2d hessian;
  hessian << f.fxx, f.fxy, f.fxy, f.fyy;
  const double s11 = a.dot(hessian * a) / w, s12 = a.dot(hessian * b) / w, s22 = b.dot(hessian * b) / w;
  const double mean = 0.5 * (s11 + s22), half_difference = 0.5 * (s11 - s22);
  const double radius = std::hypot(half_difference, s12);
  r.kmax = mean + radius;
  r.kmin = mean - radius;
  const double phi = 0.5 * std::atan2(s12, half_difference);
  r.dmax = (std::cos(phi) * E1 + std::sin(phi) * E2).normalized();
  r.dmin = r.dmax.cross(r.normal);
  return r;
}

/// Number of monomials x^i y^j with i + j <= degree.
constexpr int jet_size(int degree) { return (degree + 1) * (degree + 2) / 2; }

/// Monomial k of the jets is x^(d-j) y^j with k = jet_size(d-1) + j.
constexpr int jet_monomial_degree(int k)
{
  int d = 0;
  while(jet_size(d) <= k) ++d;
  return d;
}
constexpr int jet_monomial_power_of_y(int k) { return k - jet_size(jet_monomial_degree(k) - 1); }

/// The moment (index in the monomials of degree <= 8) that the product of the jet
/// monomials i and j is, for i, j < 15: jet_size(d_i + d_j - 1) + j_i + j_j.
constexpr std::array<unsigned char, 15 * 15> make_jet_moment_table()
{
  std::array<unsigned char, 15 * 15> t{};
  for(int a = 0; a < 15; ++a)
    for(int b = 0; b < 15; ++b)
      t[a * 15 + b] = (unsigned char)(jet_size(jet_monomial_degree(a) + jet_monomial_degree(b) - 1) +
                                      jet_monomial_power_of_y(a) + jet_monomial_power_of_y(b));
  return t;
}
inline constexpr std::array<unsigned char, 15 * 15> jet_moment_table = make_jet_moment_table();

/// Normal equations of the height fit of degree <= 4, accumulated point by point.
/// Monomials are ordered by degree (1, x, y, x^2, xy, y^2, x^3, ...), so the fit of a
/// lower degree uses the leading block. The normal matrix is a moment matrix, entry
/// (x^a y^b, x^c y^d) being sum w x^(a+c) y^(b+d): only the 45 moments of degree <= 8 are
/// accumulated. Coordinates are divided by `unit` (a length of the order of the
/// neighbourhood) to keep the sums well scaled.
class Height_jet_normal_equations
{
public:
  static constexpr int max_degree = 4;
  static constexpr int max_size = jet_size(max_degree);
  static constexpr int moment_count = jet_size(2 * max_degree);

  explicit Height_jet_normal_equations(double unit = 1) : unit_(unit) { clear(); }

  void clear()
  {
    std::fill(moments_.begin(), moments_.end(), 0.0);
    std::fill(rhs_.begin(), rhs_.end(), 0.0);
    zz_ = 0;
    count_ = 0;
  }
  double unit() const { return unit_; }
  int number_of_points() const { return count_; }

  /// Adds the point with local coordinates (x, y, z) and weight `w`.
  void add(double x, double y, double z, double w = 1)
  {
    x /= unit_;
    y /= unit_;
    z /= unit_;
    std::array<double, 2 * max_degree + 1> px, py;
    px[0] = w;
    py[0] = 1;
    for(int i = 1; i <= 2 * max_degree; ++i)
    {
      px[i] = px[i - 1] * x;
      py[i] = py[i - 1] * y;
    }
    int k = 0;
    for(int d = 0; d <= 2 * max_degree; ++d)
      for(int j = 0; j <= d; ++j, ++k) moments_[k] += px[d - j] * py[j];
    const double wz = z;
    k = 0;
    for(int d = 0; d <= max_degree; ++d)
      for(int j = 0; j <= d; ++j, ++k) rhs_[k] += wz * px[d - j] * py[j];
    zz_ += w * z * z;
    ++count_;
  }

  /// Entry (i, j) of the normal matrix.
  double matrix(int i, int j) const { return moments_[moment_index(i, j)]; }
  double rhs(int i) const { return rhs_[i]; }
  double zz() const { return zz_; }

  /// The index of the moment that entry (i, j) of the normal matrix is.
  static int moment_index(int i, int j) { return jet_moment_table[i * max_size + j]; }

private:
  std::array<double, moment_count> moments_;
  std::array<double, max_size> rhs_;
  double zz_;
  int count_;
  double unit_;
};

/// A solved fit: derivatives at the origin, the covariance of (fxx, fxy, fyy) for unit
/// noise variance in z, and the residual.
struct Height_jet_fit
{
  bool ok = false;
  int degree = 0;
  int points = 0;
  Height_derivatives derivatives;
  Eigen::Matrix3d hessian_covariance = Eigen::Matrix3d::Zero(); // times sigma^2: covariance
  double residual_sum_of_squares = 0; // in squared lengths
  double constant = 0;                // f(0, 0)

  /// The unbiased estimate of the noise variance of z, when there are spare points.
  double residual_variance() const
  {
    const int dof = points - jet_size(degree);
    return dof > 0 ? residual_sum_of_squares / dof : 0;
  }
};

/// The Cholesky factorization of accumulated normal equations, from which the fits of
/// every degree follow: the factor of a leading block is the leading block of the factor,
/// and so are the forward substitutions, so one factorization serves degrees 2 to 4.
///
/// With weights equal to inverse noise variances (relative to a common sigma^2; 1 for
/// equally noisy points), `hessian_covariance` times sigma^2 is the covariance of the
/// fitted second derivatives.
class Height_jet_factorization
{
public:
  static constexpr int n = Height_jet_normal_equations::max_size;

  explicit Height_jet_factorization(const Height_jet_normal_equations& eq) : eq_(eq)
  {
    // Cholesky, column by column: the leading blocks are factored first.
    factor_size_ = n;
    for(int j = 0; j < n; ++j)
    {
      double d = eq.matrix(j, j);
      for(int k = 0; k < j; ++k) d -= L_[j][k] * L_[j][k];
      if(!(d > 0))
      {
        factor_size_ = j;
        break;
      }
      L_[j][j] = std::sqrt(d);
      inverse_pivot_[j] = 1 / L_[j][j];
      for(int i = j + 1; i < n; ++i)
      {
        double v = eq.matrix(j, i);
        for(int k = 0; k < j; ++k) v -= L_[i][k] * L_[j][k];
        L_[i][j] = v * inverse_pivot_[j];
      }
    }
    // y = L^-1 b, and X = L^-1 [e3 e4 e5] (zero above row 3).
    for(int i = 0; i < factor_size_; ++i)
    {
      double v = eq.rhs(i);
      for(int k = 0; k < i; ++k) v -= L_[i][k] * y_[k];
      y_[i] = v * inverse_pivot_[i];
    }
    for(int c = 0; c < 3; ++c)
      for(int i = 0; i < factor_size_; ++i)
      {
        double v = (i == 3 + c) ? 1.0 : 0.0;
        for(int k = 3; k < i; ++k) v -= L_[i][k] * X_[k][c];
        X_[i][c] = i < 3 ? 0.0 : v * inverse_pivot_[i];
      }
  }

  /// The fit of `degree` (2, 3 or 4), judged well posed when its normal matrix, in
  /// coordinates scaled to `radius`, is far from singular.
  Height_jet_fit fit(int degree, double radius) const
  {
    Height_jet_fit fit;
    fit.degree = degree;
    fit.points = eq_.number_of_points();
    const int p = jet_size(degree);
    if(fit.points < p || factor_size_ < p) return fit;
    // Pivots of the matrix of monomials in x / radius: monomial k of degree d scales by
    // (unit / radius)^d, and so does row k of the factor.
    const double s = eq_.unit() / radius;
    double smallest = std::numeric_limits<double>::infinity(), largest = 0;
    double scale = 1; // s^d
    for(int d = 0, k = 0; d <= degree; ++d, scale *= s)
    {
      for(int i = 0; i <= d; ++i, ++k)
      {
        const double pivot = L_[k][k] * scale;
        smallest = std::min(smallest, pivot * pivot);
        largest = std::max(largest, pivot * pivot);
      }
    }
    if(!(smallest > 1e-11 * largest)) return fit; // ill-posed: too few or degenerate points

    // Back substitution L^T c = y on the leading block.
    std::array<double, n> c;
    for(int i = p - 1; i >= 0; --i)
    {
      double v = y_[i];
      for(int k = i + 1; k < p; ++k) v -= L_[k][i] * c[k];
      c[i] = v * inverse_pivot_[i];
    }
    double explained = 0;
    for(int i = 0; i < p; ++i) explained += y_[i] * y_[i];

    // z / unit = sum c_ij (x / unit)^i (y / unit)^j: back to lengths.
    const double u = eq_.unit();
    fit.constant = c[0] * u;
    fit.derivatives.fx = c[1];
    fit.derivatives.fy = c[2];
    fit.derivatives.fxx = 2 * c[3] / u;
    fit.derivatives.fxy = c[4] / u;
    fit.derivatives.fyy = 2 * c[5] / u;
    fit.residual_sum_of_squares = std::max(0.0, eq_.zz() - explained) * u * u;

    // Covariance of (c3, c4, c5) for unit noise in z / unit: X^T X over the leading rows;
    // then (fxx, fxy, fyy) = (2 c3, c4, 2 c5) / unit with noise in lengths.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for(int i = 3; i < p; ++i)
      for(int a = 0; a < 3; ++a)
        for(int b = 0; b < 3; ++b) cov(a, b) += X_[i][a] * X_[i][b];
    const Eigen::Vector3d factor(2 / (u * u), 1 / (u * u), 2 / (u * u));
    fit.hessian_covariance = factor.asDiagonal() * cov * factor.asDiagonal();
    fit.ok = true;
    return fit;
  }

private:
  const Height_jet_normal_equations& eq_;
  double L_[n][n];
  std::array<double, n> inverse_pivot_;
  std::array<double, n> y_;
  double X_[n][3];
  int factor_size_ = 0;
};

/// The fit of `degree` (2, 3 or 4) from the normal equations, judged in the coordinate
/// scale `radius` (the radius of the neighbourhood the sums cover).
inline Height_jet_fit solve_height_jet(int degree, const Height_jet_normal_equations& eq, double radius)
{
  return Height_jet_factorization(eq).fit(degree, radius);
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOCAL_JET_FIT_H
