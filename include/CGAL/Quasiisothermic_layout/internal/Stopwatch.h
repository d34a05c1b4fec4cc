// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Wall-clock timing of the steps, for their reports.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_STOPWATCH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_STOPWATCH_H

#include <chrono>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// Wall-clock seconds since construction (or the last `restart()`).
class Stopwatch
{
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  void restart() { start_ = std::chrono::steady_clock::now(); }

private:
  std::chrono::steady_clock::time_point start_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_STOPWATCH_H
