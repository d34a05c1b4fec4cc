// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Straight-edged border panels. The trimmed cells of the extraction follow the input border
// through every one of its vertices; a panel that is built has straight edges. Here the
// faces of the quad mesh are rewritten, as cycles of vertex ids with fixed positions:
// - between two consecutive vertices of a face that must stay (where grid lines meet the
//   border, or that other faces share), the input border vertices that lie within a
//   tolerance of the chord are dropped (Douglas-Peucker, so that a corner of the footprint
//   farther from the chord stays); a face that is reduced to its chord (a cap of the border
//   over one grid segment) is removed;
// - an edge at the border shorter than a fraction of the grid spacing is collapsed into its
//   end that matters more (an interior grid point, then a grid point on the border, then a
//   grid line crossing), where the link condition allows it: the tiny corner triangles and
//   thin strips that a border passing close to a grid point or along a grid line cuts off
//   disappear, and their neighbours reach the border.
// Lengths are measured against the local grid spacing: the length on the surface of one
// grid unit at the border, from the border edges' lengths in 3D and in the layout.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_PANEL_BORDER_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_PANEL_BORDER_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {
namespace quad_extraction {

struct Panel_border_statistics
{
  std::size_t dropped_border_vertices = 0;
  std::size_t removed_caps = 0;
  std::size_t collapsed_edges = 0;
  std::size_t collapsed_faces = 0;
  double max_chord_deviation = 0; // of a dropped vertex, in local grid spacings
};

/// The faces of the quad mesh under edit. Faces are kept in place (removed ones empty) so
/// that their indices stay valid.
class Panel_faces
{
public:
  using Point = std::array<double, 3>;

  /// `rank[id]`: which end of a collapsed edge stays (the lower rank); `scale[id]`: the
  /// length on the surface of one grid unit at a border vertex.
  Panel_faces(std::vector<std::vector<int>>& faces, const std::vector<Point>& position, std::vector<double>& scale,
              const std::vector<unsigned char>& rank)
    : faces_(faces), position_(position), scale_(scale), rank_(rank), faces_of_(position.size())
  {
    for(std::size_t f = 0; f < faces_.size(); ++f) attach(int(f));
  }

  /// Drops the removable border vertices within `tolerance` (grid spacings) of the chords.
  void straighten(double tolerance, Panel_border_statistics& stats)
  {
    std::vector<int> kept;
    std::vector<char> keep;
    // Which vertices are in one face only, before any face changes: the result does not
    // depend on the order of the faces.
    single_.assign(faces_of_.size(), 0);
    for(std::size_t v = 0; v < faces_of_.size(); ++v) single_[v] = faces_of_[v].size() == 1;
    for(std::size_t f = 0; f < faces_.size(); ++f)
    {
      std::vector<int>& c = faces_[f];
      const std::size_t n = c.size();
      if(n == 0) continue;
      // A vertex in this face only is on the border, and only this face has a corner there.
      std::size_t anchors = 0, first_anchor = n;
      for(std::size_t i = 0; i < n; ++i)
        if(!single_[std::size_t(c[i])])
        {
          ++anchors;
          if(first_anchor == n) first_anchor = i;
        }
      if(anchors < 2 || anchors == n) continue;
      keep.assign(n, 1);
      bool changed = false;
      for(std::size_t k = 0; k < n;)
      {
        const std::size_t i = (first_anchor + k) % n;
        std::size_t j = 1;
        while(single_[std::size_t(c[(i + j) % n])]) ++j;
        if(j > 1) changed |= simplify(c, i, j, tolerance, keep, stats);
        k += j;
      }
      if(!changed) continue;
      detach(int(f));
      kept.clear();
      for(std::size_t i = 0; i < n; ++i)
        if(keep[i]) kept.push_back(c[i]);
      c = kept;
      if(c.size() < 3)
      {
        c.clear();
        ++stats.removed_caps;
      }
      else
        attach(int(f));
    }
  }

  /// Collapses the edges at the border shorter than `min_length` (grid spacings).
  void collapse_short_border_edges(double min_length, Panel_border_statistics& stats, std::vector<int>& collapsed_into)
  {
    std::vector<std::tuple<double, int, int>> candidates;
    for(std::size_t f = 0; f < faces_.size(); ++f)
    {
      const std::vector<int>& c = faces_[f];
      for(std::size_t i = 0; i < c.size(); ++i)
      {
        const int a = c[i], b = c[(i + 1) % c.size()];
        if(a > b && !is_border_edge(a, b)) continue; // an interior edge once
        const double s = border_scale(a, b);
        if(!(s > 0)) continue;
        const double l = distance(position_[std::size_t(a)], position_[std::size_t(b)]);
        if(l < min_length * s) candidates.emplace_back(l / s, a, b);
      }
    }
    std::sort(candidates.begin(), candidates.end());
    for(const auto& candidate : candidates)
    {
      int a = std::get<1>(candidate), b = std::get<2>(candidate);
      if(faces_of_[std::size_t(a)].empty() || faces_of_[std::size_t(b)].empty()) continue;
      // Keep the end of lower rank; between equals, the one with the longer edges (a choice
      // that does not depend on the numbering).
      if(std::make_tuple(rank_[std::size_t(b)], -incident_length(b), b) <
         std::make_tuple(rank_[std::size_t(a)], -incident_length(a), a))
        std::swap(a, b);
      if(!collapsible(a, b)) continue;
      collapse(a, b, stats);
      collapsed_into[std::size_t(b)] = a;
      ++stats.collapsed_edges;
    }
  }

  bool is_border_vertex(int v) const
  {
    for(int f : faces_of_[std::size_t(v)])
    {
      const std::vector<int>& c = faces_[std::size_t(f)];
      const std::size_t i = std::size_t(std::find(c.begin(), c.end(), v) - c.begin());
      if(is_border_edge(v, c[(i + 1) % c.size()])) return true;
    }
    return false;
  }

private:
  static double distance(const Point& p, const Point& q)
  {
    const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  static double segment_distance(const Point& x, const Point& a, const Point& b)
  {
    double ab[3], ax[3], l2 = 0, t = 0;
    for(int i = 0; i < 3; ++i)
    {
      ab[i] = b[std::size_t(i)] - a[std::size_t(i)];
      ax[i] = x[std::size_t(i)] - a[std::size_t(i)];
      l2 += ab[i] * ab[i];
      t += ab[i] * ax[i];
    }
    t = l2 > 0 ? std::min(1.0, std::max(0.0, t / l2)) : 0.0;
    double d2 = 0;
    for(int i = 0; i < 3; ++i) d2 += (ax[i] - t * ab[i]) * (ax[i] - t * ab[i]);
    return std::sqrt(d2);
  }
  static std::uint64_t key(int a, int b) { return std::uint64_t(std::uint32_t(a)) << 32 | std::uint32_t(b); }

  bool is_border_edge(int a, int b) const { return directed_.find(key(b, a)) == directed_.end(); }
  double border_scale(int a, int b) const
  {
    const double sa = scale_[std::size_t(a)], sb = scale_[std::size_t(b)];
    if(sa > 0 && sb > 0) return 0.5 * (sa + sb);
    return std::max(sa, sb);
  }

  void attach(int f)
  {
    const std::vector<int>& c = faces_[std::size_t(f)];
    for(std::size_t i = 0; i < c.size(); ++i)
    {
      faces_of_[std::size_t(c[i])].push_back(f);
      directed_[key(c[i], c[(i + 1) % c.size()])] = f;
    }
  }
  void detach(int f)
  {
    const std::vector<int>& c = faces_[std::size_t(f)];
    for(std::size_t i = 0; i < c.size(); ++i)
    {
      auto& list = faces_of_[std::size_t(c[i])];
      list.erase(std::find(list.begin(), list.end(), f));
      directed_.erase(key(c[i], c[(i + 1) % c.size()]));
    }
  }

  // Douglas-Peucker on c[i], c[i+1], ..., c[i+j] (cyclic): clears keep[] of the dropped ones.
  bool simplify(const std::vector<int>& c, std::size_t i, std::size_t j, double tolerance, std::vector<char>& keep,
                Panel_border_statistics& stats)
  {
    const std::size_t n = c.size();
    auto at = [&](std::size_t k) { return std::size_t(c[(i + k) % n]); };
    const double s = border_scale(int(at(0)), int(at(j)));
    if(!(s > 0)) return false;
    bool changed = false;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{0, j}};
    while(!stack.empty())
    {
      const auto [lo, hi] = stack.back();
      stack.pop_back();
      if(hi - lo < 2) continue;
      double worst = -1;
      std::size_t worst_k = lo;
      for(std::size_t k = lo + 1; k < hi; ++k)
      {
        const double d = segment_distance(position_[at(k)], position_[at(lo)], position_[at(hi)]);
        if(d > worst)
        {
          worst = d;
          worst_k = k;
        }
      }
      if(worst <= tolerance * s)
      {
        for(std::size_t k = lo + 1; k < hi; ++k)
        {
          keep[(i + k) % n] = 0;
          ++stats.dropped_border_vertices;
        }
        stats.max_chord_deviation = std::max(stats.max_chord_deviation, worst / s);
        changed = true;
      }
      else
      {
        stack.emplace_back(lo, worst_k);
        stack.emplace_back(worst_k, hi);
      }
    }
    return changed;
  }

  double incident_length(int v) const
  {
    double sum = 0;
    for(int x : neighbours(v)) sum += distance(position_[std::size_t(v)], position_[std::size_t(x)]);
    return sum;
  }

  std::vector<int> neighbours(int v) const
  {
    std::vector<int> out;
    for(int f : faces_of_[std::size_t(v)])
    {
      const std::vector<int>& c = faces_[std::size_t(f)];
      const std::size_t n = c.size(), i = std::size_t(std::find(c.begin(), c.end(), v) - c.begin());
      out.push_back(c[(i + 1) % n]);
      out.push_back(c[(i + n - 1) % n]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Whether merging b into a keeps the mesh a manifold with the same topology.
  bool collapsible(int a, int b) const
  {
    if(!directed_.count(key(a, b)) && !directed_.count(key(b, a))) return false; // no longer an edge
    const bool border_a = is_border_vertex(a), border_b = is_border_vertex(b);
    if(!border_a && !border_b) return false;
    const bool border_ab = is_border_edge(a, b) || is_border_edge(b, a);
    if(border_a && border_b && !border_ab) return false; // would pinch the border
    // Faces with both ends have them adjacent; the common neighbours are the third corners
    // of triangles on the edge.
    std::vector<int> triangle_corners;
    for(int f : faces_of_[std::size_t(b)])
    {
      const std::vector<int>& c = faces_[std::size_t(f)];
      if(std::find(c.begin(), c.end(), a) == c.end()) continue;
      const std::size_t n = c.size(), i = std::size_t(std::find(c.begin(), c.end(), a) - c.begin());
      if(c[(i + 1) % n] != b && c[(i + n - 1) % n] != b) return false;
      if(n == 3)
        for(int x : c)
          if(x != a && x != b) triangle_corners.push_back(x);
    }
    const std::vector<int> na = neighbours(a), nb = neighbours(b);
    for(int x : na)
    {
      if(x == b || !std::binary_search(nb.begin(), nb.end(), x)) continue;
      if(std::find(triangle_corners.begin(), triangle_corners.end(), x) == triangle_corners.end()) return false;
    }
    return true;
  }

  void collapse(int a, int b, Panel_border_statistics& stats)
  {
    const std::vector<int> touched = faces_of_[std::size_t(b)];
    for(int f : touched)
    {
      detach(f);
      std::vector<int>& c = faces_[std::size_t(f)];
      for(int& x : c)
        if(x == b) x = a;
      std::vector<int> cleaned;
      for(int x : c)
        if(cleaned.empty() || cleaned.back() != x) cleaned.push_back(x);
      while(cleaned.size() > 1 && cleaned.front() == cleaned.back()) cleaned.pop_back();
      c = cleaned;
      if(c.size() < 3)
      {
        c.clear();
        ++stats.collapsed_faces;
      }
      else
        attach(f);
    }
    if(!(scale_[std::size_t(a)] > 0)) scale_[std::size_t(a)] = scale_[std::size_t(b)];
  }

  std::vector<std::vector<int>>& faces_;
  const std::vector<Point>& position_;
  std::vector<double>& scale_;
  const std::vector<unsigned char>& rank_;
  std::vector<std::vector<int>> faces_of_;
  std::unordered_map<std::uint64_t, int> directed_;
  std::vector<char> single_;
};

} // namespace quad_extraction
} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_QUAD_EXTRACTION_PANEL_BORDER_H
