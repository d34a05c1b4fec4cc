// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Disjoint sets of the integers 0..n-1 (union-find with path halving).

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_UNION_FIND_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_UNION_FIND_H

#include <CGAL/assertions.h>

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// `unite()` keeps the smaller representative, so that the representatives do not depend on
/// the order of the unions; `attach()` lets the caller choose it.
class Union_find
{
public:
  explicit Union_find(std::size_t n = 0) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

  std::size_t size() const { return parent_.size(); }

  /// Makes `n` singletons again, reusing the storage.
  void reset(std::size_t n)
  {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  /// The representative of the set of `x`.
  int find(int x)
  {
    while(parent_[std::size_t(x)] != x)
    {
      parent_[std::size_t(x)] = parent_[std::size_t(parent_[std::size_t(x)])];
      x = parent_[std::size_t(x)];
    }
    return x;
  }

  /// Joins the sets of `a` and `b`; returns false when they were one set already.
  bool unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if(a == b) return false;
    parent_[std::size_t(std::max(a, b))] = std::min(a, b);
    return true;
  }

  /// Makes the set of the representative `root` part of the set of `x`, whose
  /// representative then represents both.
  void attach(int root, int x)
  {
    CGAL_precondition(parent_[std::size_t(root)] == root);
    x = find(x);
    if(x != root) parent_[std::size_t(root)] = x;
  }

private:
  std::vector<int> parent_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_UNION_FIND_H
