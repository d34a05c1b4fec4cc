// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The package's pipeline on qiso's mesh type: one layout per connected component.

#ifndef QISO_LAYOUT_H
#define QISO_LAYOUT_H

#include "input_mesh.h"

#include <CGAL/Quasiisothermic_layout/Connected_component_layouts.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace qiso {

namespace QL = CGAL::Quasiisothermic_layout;
using Component_layouts = QL::Connected_component_layouts<Mesh>;
using Layout = Component_layouts::Layout;
using Layout_report = Layout::Report;

/// The modulus statistics of all components' edges together: the means and the standard
/// deviation weighted by the edges each component measured; of one component, its own.
inline QL::Modulus_statistics combined_modulus(const Component_layouts& layouts)
{
  if(layouts.number_of_components() == 1) return layouts.report(0).modulus;
  QL::Modulus_statistics all;
  double sum = 0, sum_of_squares = 0;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
  {
    const QL::Modulus_statistics& m = layouts.report(c).modulus;
    const double n = double(m.edges);
    sum += n * m.mean;
    sum_of_squares += n * (m.standard_deviation * m.standard_deviation + m.mean * m.mean);
    all.max = std::max(all.max, m.max);
    all.boundary_max = std::max(all.boundary_max, m.boundary_max);
    all.edges += m.edges;
    all.boundary_edges += m.boundary_edges;
    all.left_out_edges += m.left_out_edges;
  }
  if(all.edges == 0) return all;
  all.mean = sum / double(all.edges);
  all.standard_deviation = std::sqrt(std::max(0.0, sum_of_squares / double(all.edges) - all.mean * all.mean));
  return all;
}

} // namespace qiso

#endif // QISO_LAYOUT_H
