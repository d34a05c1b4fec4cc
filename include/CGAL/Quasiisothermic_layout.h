// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole package: the pipeline (Quasiisothermic_mesh_layout) and every step of it.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_H

// The pipeline, on one surface and on each connected component of a mesh.
#include <CGAL/Quasiisothermic_layout/Connected_component_layouts.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/Surface_topology.h>

// 1. Principal curvatures and the edge angles.
#include <CGAL/Quasiisothermic_layout/Adaptive_jet_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/Jet_fitting_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/Normal_cycle_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/interpolate_principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>

// 2. Boundary angles; 3. cones.
#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_confidence.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_singularities.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/place_cones_at_umbilics.h>
#include <CGAL/Quasiisothermic_layout/split_boundary_slivers.h>
#include <CGAL/Quasiisothermic_layout/Inserted_vertex.h>

// 4. The discrete conformal map; 5. cut, layout and seamless correction.
#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/cut_graph.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

// 6. The quad mesh.
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>

// 7. The S-isothermic optimisation.
#include <CGAL/Quasiisothermic_layout/Closeness_energy.h>
#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/Least_squares_optimizer.h>
#include <CGAL/Quasiisothermic_layout/S_isothermic_energies.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>

// 8. Quality.
#include <CGAL/Quasiisothermic_layout/modulus.h>

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_H
