// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The gathering of vertex neighbourhoods on an indexed triangle mesh, for the curvature
// estimators: k-rings, the connected part of a Euclidean ball, and the faces and edges
// they touch. An estimator visits hundreds of neighbours per vertex; on contiguous
// arrays (vertices in Morton order) this is several times faster than through the graph
// interface.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_VERTEX_NEIGHBOURHOODS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_VERTEX_NEIGHBOURHOODS_H

#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Marks on the elements of one kind (vertices, faces or edges) for one neighbourhood at a
/// time: a stamp per element, so that clearing is O(1) and a lookup one load.
class Element_marks
{
public:
  void resize(std::size_t n)
  {
    if(stamps_.size() != n) stamps_.assign(n, 0);
  }
  /// Forgets every mark.
  void clear()
  {
    if(++current_ == 0)
    {
      std::fill(stamps_.begin(), stamps_.end(), 0);
      current_ = 1;
    }
  }
  /// Marks `i`; returns false when it was marked already.
  bool insert(int i)
  {
    if(stamps_[std::size_t(i)] == current_) return false;
    stamps_[std::size_t(i)] = current_;
    return true;
  }

private:
  std::vector<std::uint32_t> stamps_;
  std::uint32_t current_ = 0;
};

/// Gathers vertex neighbourhoods; one object per thread (it holds a mark per vertex).
class Neighbourhood_gatherer
{
public:
  explicit Neighbourhood_gatherer(const Indexed_triangle_mesh& mesh) : mesh_(mesh)
  {
    seen_.resize(mesh.number_of_vertices());
  }

  /// The vertices at most `rings` edges away from `v`, `v` first, ring by ring.
  void k_ring(int v, int rings, std::vector<int>& out)
  {
    out.clear();
    seen_.clear();
    out.push_back(v);
    seen_.insert(v);
    std::size_t ring_begin = 0;
    for(int r = 0; r < rings; ++r)
    {
      const std::size_t ring_end = out.size();
      for(std::size_t i = ring_begin; i < ring_end; ++i)
        for(int j = mesh_.star_offsets[std::size_t(out[i])]; j < mesh_.star_offsets[std::size_t(out[i]) + 1]; ++j)
          if(seen_.insert(mesh_.star_vertices[std::size_t(j)])) out.push_back(mesh_.star_vertices[std::size_t(j)]);
      ring_begin = ring_end;
    }
  }

  /// Starts a ball around `centre`, grown from the seed vertices (which are in the ball
  /// whatever their distance); `grow_to` then adds the vertices within a radius that are
  /// connected to the seeds through vertices within that radius.
  template <class SeedRange>
  void start_ball(const Eigen::Vector3d& centre, const SeedRange& seeds, std::vector<int>& out)
  {
    centre_ = centre;
    out.clear();
    seen_.clear();
    pending_.clear();
    for(int s : seeds)
      if(seen_.insert(s)) out.push_back(s);
    expanded_ = 0;
  }

  /// Grows the ball of `start_ball` to `radius` (non-decreasing from call to call); the
  /// new vertices are appended to `out`.
  void grow_to(double radius, std::vector<int>& out)
  {
    const double r2 = radius * radius;
    // Vertices left outside at a smaller radius may now be inside.
    std::size_t keep = 0;
    for(int p : pending_)
    {
      if((mesh_.points[std::size_t(p)] - centre_).squaredNorm() <= r2) out.push_back(p);
      else pending_[keep++] = p;
    }
    pending_.resize(keep);
    for(; expanded_ < out.size(); ++expanded_)
    {
      const std::size_t u = std::size_t(out[expanded_]);
      for(int j = mesh_.star_offsets[u]; j < mesh_.star_offsets[u + 1]; ++j)
      {
        const int w = mesh_.star_vertices[std::size_t(j)];
        if(!seen_.insert(w)) continue;
        if((mesh_.points[std::size_t(w)] - centre_).squaredNorm() <= r2) out.push_back(w);
        else pending_.push_back(w);
      }
    }
  }

  /// Whether the ball holds every vertex it can reach: growing it further adds nothing.
  bool exhausted() const { return pending_.empty(); }

  /// The connected part of the ball of `radius` around vertex `v`, `v` first.
  void ball(int v, double radius, std::vector<int>& out)
  {
    const int seed[1] = {v};
    start_ball(mesh_.points[std::size_t(v)], seed, out);
    grow_to(radius, out);
  }

  /// The faces that have a corner in `vertices_in`, each once.
  void incident_faces(const std::vector<int>& vertices_in, std::vector<int>& out)
  {
    out.clear();
    faces_.resize(mesh_.number_of_faces());
    faces_.clear();
    for(int v : vertices_in)
      for(int j = mesh_.star_offsets[std::size_t(v)]; j < mesh_.star_offsets[std::size_t(v) + 1]; ++j)
      {
        const int c = mesh_.star_corners[std::size_t(j)];
        if(c >= 0 && faces_.insert(c / 3)) out.push_back(c / 3);
      }
  }

  /// The edges of the faces `faces_in`, each once.
  void edges_of(const std::vector<int>& faces_in, std::vector<int>& out)
  {
    out.clear();
    edges_.resize(mesh_.number_of_edges());
    edges_.clear();
    for(int f : faces_in)
      for(int e : mesh_.side_edge[std::size_t(f)])
        if(edges_.insert(e)) out.push_back(e);
  }

private:
  const Indexed_triangle_mesh& mesh_;
  Element_marks seen_;  // vertices of the current neighbourhood
  Element_marks faces_; // its faces
  Element_marks edges_; // its edges
  std::vector<int> pending_;
  std::size_t expanded_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_VERTEX_NEIGHBOURHOODS_H
