// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The topology of a triangulated surface (connected components, boundary loops, Euler
// characteristic, genus) and the check that the mesh is one surface.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SURFACE_TOPOLOGY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SURFACE_TOPOLOGY_H

#include <CGAL/Quasiisothermic_layout/Surface_topology.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

inline Surface_topology surface_topology(const Indexed_triangle_mesh& mesh)
{
  Surface_topology t;
  const std::size_t nf = mesh.number_of_faces(), ne = mesh.number_of_edges();
  Union_find faces(nf);
  for(std::size_t e = 0; e < ne; ++e)
    if(!mesh.is_border_edge(int(e))) faces.unite(mesh.edge_sides[e][0] / 3, mesh.edge_sides[e][1] / 3);
  for(std::size_t f = 0; f < nf; ++f)
    if(faces.find(int(f)) == int(f)) ++t.components;
  // At the end of every fan, the incoming border edge continues with the fan's outgoing one.
  Union_find border(ne);
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
    for(int j = mesh.star_offsets[v], first = j; j < mesh.star_offsets[v + 1]; ++j)
      if(mesh.star_corners[std::size_t(j)] < 0)
      {
        border.unite(mesh.star_edges[std::size_t(first)], mesh.star_edges[std::size_t(j)]);
        first = j + 1;
      }
  for(std::size_t e = 0; e < ne; ++e)
    if(mesh.is_border_edge(int(e)) && border.find(int(e)) == int(e)) ++t.boundary_loops;
  t.euler_characteristic = (long long)mesh.number_of_vertices() - (long long)ne + (long long)nf;
  // Summed over the components: chi = sum of (2 - 2 g - b).
  t.genus = (2 * (long long)t.components - (long long)t.boundary_loops - t.euler_characteristic) / 2;
  return t;
}

/// Throws std::invalid_argument unless `mesh` is one connected triangulated surface (of any
/// genus, with any number of boundary loops); the message names what was found. Returns
/// the topology.
inline Surface_topology check_connected_surface(const Indexed_triangle_mesh& mesh)
{
  if(mesh.number_of_faces() == 0) throw std::invalid_argument("the mesh has no faces");
  const Surface_topology t = surface_topology(mesh);
  if(t.components != 1)
    throw std::invalid_argument("the mesh has " + std::to_string(t.components) +
                                " connected components; the layout takes one at a time (Connected_component_layouts "
                                "lays out each)");
  return t;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SURFACE_TOPOLOGY_H
