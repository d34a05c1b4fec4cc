// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Forward-mode dual numbers with a fixed number of partial derivatives, and a small 3D
// vector over any scalar. The residuals of the S-isothermic energies are written once as
// templates on the scalar; evaluated with `double` they give values, with `Dual<N>` they
// give values and exact derivatives with respect to the N coordinates of their stencil.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_DUAL_NUMBER_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_DUAL_NUMBER_H

#include <Eigen/Core>

#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

template <int N>
struct Dual
{
  using Gradient = Eigen::Matrix<double, N, 1>;
  double value = 0;
  Gradient gradient = Gradient::Zero();

  Dual() = default;
  Dual(double v) : value(v), gradient(Gradient::Zero()) {}
  Dual(double v, const Gradient& g) : value(v), gradient(g) {}

  /// The independent variable number `i` at value `v`.
  static Dual variable(double v, int i)
  {
    Dual d(v);
    d.gradient[i] = 1;
    return d;
  }
};

template <int N> Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) { return {a.value + b.value, a.gradient + b.gradient}; }
template <int N> Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) { return {a.value - b.value, a.gradient - b.gradient}; }
template <int N> Dual<N> operator-(const Dual<N>& a) { return {-a.value, -a.gradient}; }
template <int N> Dual<N> operator*(const Dual<N>& a, const Dual<N>& b)
{
  return {a.value * b.value, b.value * a.gradient + a.value * b.gradient};
}
template <int N> Dual<N> operator/(const Dual<N>& a, const Dual<N>& b)
{
  const double inv = 1 / b.value;
  return {a.value * inv, (a.gradient - (a.value * inv) * b.gradient) * inv};
}
template <int N> Dual<N> operator+(const Dual<N>& a, double b) { return {a.value + b, a.gradient}; }
template <int N> Dual<N> operator+(double a, const Dual<N>& b) { return {a + b.value, b.gradient}; }
template <int N> Dual<N> operator-(const Dual<N>& a, double b) { return {a.value - b, a.gradient}; }
template <int N> Dual<N> operator-(double a, const Dual<N>& b) { return {a - b.value, -b.gradient}; }
template <int N> Dual<N> operator*(const Dual<N>& a, double b) { return {a.value * b, a.gradient * b}; }
template <int N> Dual<N> operator*(double a, const Dual<N>& b) { return {a * b.value, a * b.gradient}; }
template <int N> Dual<N> operator/(const Dual<N>& a, double b) { return {a.value / b, a.gradient / b}; }
template <int N> Dual<N> operator/(double a, const Dual<N>& b)
{
  const double inv = 1 / b.value;
  return {a * inv, (-a * inv * inv) * b.gradient};
}
template <int N> Dual<N> sqrt(const Dual<N>& a)
{
  const double s = std::sqrt(a.value);
  return {s, a.gradient * (0.5 / s)};
}

inline double value_of(double a) { return a; }
template <int N> double value_of(const Dual<N>& a) { return a.value; }

/// A 3D vector over the scalar `T` (`double` or `Dual<N>`).
template <class T>
struct Vec3
{
  T x, y, z;
};

template <class T> Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T, class S> Vec3<T> operator*(const S& s, const Vec3<T>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> T dot(const Vec3<T>& a, const Vec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> T norm(const Vec3<T>& a)
{
  using std::sqrt;
  return sqrt(dot(a, a));
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_DUAL_NUMBER_H
