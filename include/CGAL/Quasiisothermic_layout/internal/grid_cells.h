// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Where a triangle of a layout in grid units lies with respect to the integer grid.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_GRID_CELLS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_GRID_CELLS_H

#include <array>
#include <cmath>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Whether the triangle with corners `p` (anything indexable by 0 and 1, in grid units) lies
/// in the interior of one cell of the integer grid. No grid line then meets it, and the quad
/// mesh does not depend on its shape: a fold there (a sliver turned over where the conformal
/// scale collapses) is harmless to the extraction.
template <class Point_2>
bool inside_one_grid_cell(const std::array<Point_2, 3>& p)
{
  for(int a = 0; a < 2; ++a)
  {
    const double cell = std::floor(p[0][a]);
    for(const Point_2& q : p)
      if(!(q[a] > cell && q[a] < cell + 1)) return false;
  }
  return true;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_GRID_CELLS_H
