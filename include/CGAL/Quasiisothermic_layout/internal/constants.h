// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The numerical constants of the package, once.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONSTANTS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONSTANTS_H

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// pi rounded to double.
constexpr double pi = 3.14159265358979323846;

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CONSTANTS_H
