// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The stages this build of qiso has, in pipeline order.

#ifndef QISO_STAGES_H
#define QISO_STAGES_H

#include "pipeline.h"
#include "stage_curvature.h"
#include "stage_layout.h"
#include "stage_remesh.h"
#include "stage_optimize.h"

namespace qiso {

using Stage_function = void (*)(Pipeline&, Output_files&);

/// The function that runs `stage`, or nullptr when this build does not have it.
inline Stage_function stage_function(Stage stage)
{
  switch(stage)
  {
  case Stage::curvature: return run_curvature_stage;
  case Stage::layout: return run_layout_stage;
  case Stage::remesh: return run_remesh_stage;
  case Stage::optimize: return run_optimize_stage;
  }
  return nullptr;
}

} // namespace qiso

#endif // QISO_STAGES_H
