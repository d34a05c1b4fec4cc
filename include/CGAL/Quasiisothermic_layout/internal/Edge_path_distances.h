// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Shortest edge-path distances on an indexed triangle mesh (Dijkstra over the vertex
// stars), for many small queries.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_EDGE_PATH_DISTANCES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_EDGE_PATH_DISTANCES_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>

#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Distances along the edges, of lengths `edge_length`; a query touches only the vertices
/// it reaches.
class Edge_path_distances
{
public:
  Edge_path_distances(const Indexed_triangle_mesh& mesh, const std::vector<double>& edge_length)
    : mesh_(mesh), edge_length_(edge_length), distance_(mesh.number_of_vertices(), std::numeric_limits<double>::infinity())
  {}

  /// Runs from `sources` up to `limit`; returns the vertices reached, nearest first.
  const std::vector<int>& run(const std::vector<int>& sources, double limit = std::numeric_limits<double>::infinity())
  {
    for(int v : reached_) distance_[std::size_t(v)] = std::numeric_limits<double>::infinity();
    reached_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for(int s : sources)
      if(distance_[std::size_t(s)] > 0)
      {
        distance_[std::size_t(s)] = 0;
        queue.push({0.0, s});
      }
    // Every vertex whose distance is lowered is popped once at its final distance, so the
    // reached list is all there is to reset next time.
    while(!queue.empty())
    {
      const auto [d, v] = queue.top();
      queue.pop();
      if(d > distance_[std::size_t(v)]) continue;
      reached_.push_back(v);
      for(int j = mesh_.star_offsets[std::size_t(v)]; j < mesh_.star_offsets[std::size_t(v) + 1]; ++j)
      {
        const int w = mesh_.star_vertices[std::size_t(j)];
        const double dw = d + edge_length_[std::size_t(mesh_.star_edges[std::size_t(j)])];
        if(dw < distance_[std::size_t(w)] && dw <= limit)
        {
          distance_[std::size_t(w)] = dw;
          queue.push({dw, w});
        }
      }
    }
    return reached_;
  }

  /// The distance found by the last run, +infinity where it did not reach.
  double distance(int v) const { return distance_[std::size_t(v)]; }

private:
  const Indexed_triangle_mesh& mesh_;
  const std::vector<double>& edge_length_;
  std::vector<double> distance_;
  std::vector<int> reached_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_EDGE_PATH_DISTANCES_H
