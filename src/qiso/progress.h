// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What qiso shows and measures while the package works: a progress line per stage on
// stderr (only on a terminal, and not with --quiet) and the peak memory at the end of each
// stage, for report.json.

#ifndef QISO_PROGRESS_H
#define QISO_PROGRESS_H

#include <CGAL/Quasiisothermic_layout/Connected_component_layouts.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

namespace qiso {

/// Peak resident memory of this process so far, in MiB.
inline double peak_memory_mib()
{
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

/// Progress lines on stderr, only when it is a terminal and --quiet is not given.
class Progress
{
public:
  explicit Progress(bool quiet) : enabled_(!quiet && ::isatty(STDERR_FILENO)) {}
  void begin(const std::string& what)
  {
    if(enabled_) std::cerr << "qiso: " << what << "..." << std::flush;
  }
  void end(double seconds)
  {
    if(enabled_) std::fprintf(stderr, " %.2f s\n", seconds);
  }
  void end_line()
  {
    if(enabled_) std::cerr << '\n';
  }

private:
  bool enabled_;
};

/// The package's visitor: a progress line per component of several and per stage, and the
/// peak memory at the end of each stage (of its last component).
class Stage_monitor : public CGAL::Quasiisothermic_layout::Connected_component_layouts_visitor
{
public:
  explicit Stage_monitor(Progress& progress) : progress_(progress) {}

  void component_started(std::size_t component, std::size_t components, std::size_t faces) override
  {
    if(components == 1) return;
    progress_.begin("component " + std::to_string(component + 1) + " of " + std::to_string(components) + " (" +
                    std::to_string(faces) + " faces)");
    progress_.end_line();
  }

  void stage_started(CGAL::Quasiisothermic_layout::Pipeline_stage stage) override
  {
    progress_.begin(std::string(CGAL::Quasiisothermic_layout::stage_name(stage)) + " stage");
  }
  void stage_finished(CGAL::Quasiisothermic_layout::Pipeline_stage stage, double seconds) override
  {
    peak_memory_mib_[stage] = peak_memory_mib();
    progress_.end(seconds);
  }

  /// The peak memory at the end of each stage that ran.
  const std::map<CGAL::Quasiisothermic_layout::Pipeline_stage, double>& peak_memory() const { return peak_memory_mib_; }

private:
  Progress& progress_;
  std::map<CGAL::Quasiisothermic_layout::Pipeline_stage, double> peak_memory_mib_;
};

} // namespace qiso

#endif // QISO_PROGRESS_H
