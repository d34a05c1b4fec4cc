// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The package's pipeline on qiso's mesh type.

#ifndef QISO_LAYOUT_H
#define QISO_LAYOUT_H

#include "input_mesh.h"

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>

namespace qiso {

namespace QL = CGAL::Quasiisothermic_layout;
using Layout = QL::Quasiisothermic_mesh_layout<Mesh>;
using Layout_report = Layout::Report;

} // namespace qiso

#endif // QISO_LAYOUT_H
