// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Milnor's Lobachevsky function L(x) = -int_0^x log|2 sin t| dt, the building block of
// the discrete conformal energy.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOBACHEVSKY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOBACHEVSKY_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <array>
#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// The Riemann zeta function at an even integer s >= 2: the sum of n^-s up to n = 63,
/// smallest terms first, plus the Euler-Maclaurin tail up to B6 (its remainder is below
/// 1e-18 for s = 2 and shrinks with s).
inline double zeta_even(int s)
{
  const double N = 64;
  double sum = 0;
  for(int n = 63; n >= 1; --n) sum += std::pow(double(n), -s);
  const double Ns = std::pow(N, -s);
  double tail = N * Ns / (s - 1) + 0.5 * Ns;
  tail += (1.0 / 12) * s * Ns / N;
  tail -= (1.0 / 720) * s * (s + 1.0) * (s + 2.0) * Ns / (N * N * N);
  tail += (1.0 / 30240) * s * (s + 1.0) * (s + 2.0) * (s + 3.0) * (s + 4.0) * Ns / (N * N * N * N * N);
  return sum + tail;
}

/// Coefficients c_k = zeta(2k) / (k (2k + 1) pi^2k), k = 1..K, of the expansion
///   L(y) = y (1 - log 2y) + y sum_k c_k y^2k,   0 < y <= pi/2,
/// which follows from log(sin y / y) = -sum_k zeta(2k) (y/pi)^2k / k. Its ratio of terms
/// is at most (y/pi)^2 = 1/4 on the range used, so 26 terms reach round-off.
struct Lobachevsky_series
{
  static constexpr int terms = 26;
  std::array<double, terms> c{};
  Lobachevsky_series()
  {
    const double pi = internal::pi;
    double pi_power = 1;
    for(int k = 1; k <= terms; ++k)
    {
      pi_power *= pi * pi;
      c[k - 1] = zeta_even(2 * k) / (k * (2.0 * k + 1) * pi_power);
    }
  }
};

/// Milnor's Lobachevsky function, odd and pi-periodic; accurate to about 1e-16 absolute.
inline double lobachevsky(double x)
{
  static const Lobachevsky_series series;
  const double pi = internal::pi;
  // Reduce to (-pi/2, pi/2], then to [0, pi/2] by oddness.
  double y = x - pi * std::round(x / pi);
  double sign = 1;
  if(y < 0)
  {
    y = -y;
    sign = -1;
  }
  if(y == 0) return 0;
  const double w = y * y;
  double p = 0;
  for(int k = Lobachevsky_series::terms - 1; k >= 0; --k) p = p * w + series.c[k];
  p *= w;
  return sign * (y * (1 - std::log(2 * y)) + y * p);
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LOBACHEVSKY_H
