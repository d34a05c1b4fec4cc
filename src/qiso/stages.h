// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The stages this build of qiso has, in pipeline order.

#ifndef QISO_STAGES_H
#define QISO_STAGES_H

#include "pipeline.h"

namespace qiso {

using Stage_function = void (*)(Pipeline&, Output_files&);

/// The function that runs `stage`, or nullptr when this build does not have it.
inline Stage_function stage_function(Stage stage)
{
  switch(stage)
  {
  case Stage::curvature: return nullptr;
  case Stage::layout: return nullptr;
  case Stage::remesh: return nullptr;
  case Stage::optimize: return nullptr;
  }
  return nullptr;
}

} // namespace qiso

#endif // QISO_STAGES_H
