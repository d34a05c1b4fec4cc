// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What the curvature estimators share: the loop over vertices (parallel with TBB when
// asked for and available, one scratch per thread), the conversion of the double
// precision results to the kernel's vectors and their writing into property maps.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CURVATURE_ESTIMATION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CURVATURE_ESTIMATION_H

#include <CGAL/Quasiisothermic_layout/internal/Local_jet_fit.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>

#include <CGAL/boost/graph/properties.h>
#include <CGAL/property_map.h>
#include <CGAL/tags.h>

#include <Eigen/Core>

#include <boost/graph/graph_traits.hpp>

#include <cstddef>
#include <type_traits>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Calls `body(i, scratch)` for every i in [0, n), in parallel when `ConcurrencyTag` is
/// `Parallel_tag` (each thread with its own scratch made by `make_scratch`).
template <class ConcurrencyTag, class MakeScratch, class Body>
void for_each_index(std::size_t n, const MakeScratch& make_scratch, const Body& body)
{
  using Scratch = decltype(make_scratch());
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr(std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value)
  {
    tbb::enumerable_thread_specific<Scratch> scratch([&] { return make_scratch(); });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& range) {
      Scratch& s = scratch.local();
      for(std::size_t i = range.begin(); i != range.end(); ++i) body(i, s);
    });
    return;
  }
#else
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
#endif
  Scratch s = make_scratch();
  for(std::size_t i = 0; i < n; ++i) body(i, s);
}

template <class Vector_3>
Vector_3 to_vector(const Eigen::Vector3d& v)
{
  return Vector_3(v.x(), v.y(), v.z());
}

template <class Vector_3>
Principal_curvature_frame<Vector_3> to_frame(const Principal_frame_d& f)
{
  Principal_curvature_frame<Vector_3> r;
  r.kmax = f.kmax;
  r.kmin = f.kmin;
  r.dmax = to_vector<Vector_3>(f.dmax);
  r.dmin = to_vector<Vector_3>(f.dmin);
  r.normal = to_vector<Vector_3>(f.normal);
  return r;
}

/// Writes the frames, indexed by `vim`, into the property maps.
template <class Vector_3, class TriangleMesh, class VertexIndexMap, class KmaxMap, class KminMap, class DmaxMap,
          class DminMap>
void write_frames(const TriangleMesh& tm, VertexIndexMap vim, const std::vector<Principal_frame_d>& frames,
                  KmaxMap kmax, KminMap kmin, DmaxMap dmax, DminMap dmin)
{
  for(auto v : vertices(tm))
  {
    const Principal_frame_d& f = frames[get(vim, v)];
    put(kmax, v, f.kmax);
    put(kmin, v, f.kmin);
    put(dmax, v, to_vector<Vector_3>(f.dmax));
    put(dmin, v, to_vector<Vector_3>(f.dmin));
  }
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_CURVATURE_ESTIMATION_H
