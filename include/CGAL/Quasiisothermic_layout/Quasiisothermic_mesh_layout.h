// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_MESH_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_MESH_LAYOUT_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/Discrete_conformal_map_solver.h>
#include <CGAL/Quasiisothermic_layout/Inserted_vertex.h>
#include <CGAL/Quasiisothermic_layout/Normal_cycle_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>
#include <CGAL/Quasiisothermic_layout/incircles.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Stopwatch.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/surface_topology.h>
#include <CGAL/Quasiisothermic_layout/interpolate_principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>
#include <CGAL/Quasiisothermic_layout/place_cones_at_umbilics.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>
#include <CGAL/Quasiisothermic_layout/split_boundary_slivers.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Default.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The stages of `Quasiisothermic_mesh_layout`, in the order they run.
enum class Pipeline_stage
{
  curvature, ///< principal curvatures and directions, and the edge angles \f$\alpha\f$
  layout,    ///< boundary angles, cones, conformal map, cut, seamless integer-grid layout
  remesh,    ///< the quad mesh along the integer grid lines
  optimize   ///< the S-isothermic optimisation and the incircles
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The name of a stage: "curvature", "layout", "remesh" or "optimize".
inline const char* stage_name(Pipeline_stage stage)
{
  switch(stage)
  {
  case Pipeline_stage::curvature: return "curvature";
  case Pipeline_stage::layout: return "layout";
  case Pipeline_stage::remesh: return "remesh";
  case Pipeline_stage::optimize: return "optimize";
  }
  return "?";
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where the cones of the layout come from.
enum class Cone_choice
{
  automatic, ///< the singularities of the curvature line field (`detect_curvature_line_cones()`)
  none,      ///< no cone: the boundary angles must turn by \f$2\pi\chi\f$ on their own
  given      ///< the cones of `Quasiisothermic_mesh_layout::set_cones()`
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where the automatic cones of positive curvature go.
enum class Cone_placement
{
  /// On a vertex inserted at the umbilic located for the cone (`place_cones_at_umbilics()`).
  umbilic,
  /// On the vertex the detection chose, the nearest to the umbilic.
  nearest_vertex
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The options of `Quasiisothermic_mesh_layout`: one member per step, each the options
/// type of the function that does the step.
struct Quasiisothermic_layout_options
{
  Quasiisothermic_layout_options() { s_isothermic.incircle_faces = Incircle_faces::inner; }

  /// The last stage that runs.
  Pipeline_stage last_stage = Pipeline_stage::optimize;
  /// The principal curvature estimator (`estimate_principal_curvatures()`). With the normal
  /// cycle, the edge angles come from its tensor at the edge midpoints, as in the paper.
  Principal_curvature_options curvature;
  /// Boundary triangles whose angle opposite the boundary edge exceeds this (radians) are
  /// split first (`split_boundary_slivers()`); \f$\pi\f$ splits none.
  double max_boundary_opposite_angle = 150.0 * internal::pi / 180.0;
  /// Where the cones come from.
  Cone_choice cones = Cone_choice::automatic;
  /// Where automatic cones of positive curvature go.
  Cone_placement cone_placement = Cone_placement::umbilic;
  /// The lengths of the cone detection (`detect_curvature_line_cones()`); its
  /// `min_cone_separation` is raised to the grid spacing.
  Curvature_line_singularity_parameters cone_detection;
  /// The snapping of `place_cones_at_umbilics()`.
  Umbilic_placement_parameters umbilic_placement;
  /// When the seamless correction folds triangles or leaves the grid discontinuous, or the
  /// grid cells do not close into a manifold quad mesh (automatic cones closer to each other
  /// than the grid resolves cannot all sit on half-integer points), the cones are detected
  /// again with the cancellation radius times 8/3 and the smoothing length times 1.5, at
  /// most this many times.
  std::size_t max_cone_detection_coarsenings = 2;
  /// The grid: its spacing or the number of cells (`Quasiisothermic_parameterization`).
  Parameterization_options grid;
  /// The weights of the seamless correction (`make_seamless()`).
  Seamless_layout_parameters seamless;
  /// The quad extraction (`extract_quad_mesh()`).
  Quad_extraction_options quad_extraction;
  /// The S-isothermic optimisation (`optimize_s_isothermic()`); touching incircles on the
  /// inner faces by default, the border panels being cells trimmed by the boundary.
  S_isothermic_options s_isothermic;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What the automatic cone detection of `Quasiisothermic_mesh_layout` did.
template <class VertexDescriptor>
struct Cone_detection_report
{
  Curvature_line_cones<VertexDescriptor> detection; ///< the cones found, before placement
  bool placed_at_umbilics = false;                  ///< whether `Cone_placement::umbilic` was used
  Umbilic_placement_report<VertexDescriptor> placement; ///< what the placement did
  /// The times the cones were detected again on a coarser scale (see
  /// `Quasiisothermic_layout_options::max_cone_detection_coarsenings`).
  std::size_t coarsenings = 0;
  Curvature_line_singularity_parameters parameters; ///< the lengths of the last detection
  /// Gauss-Bonnet of the layout metric with the cones found (paper eq. 5), radians.
  double gauss_bonnet_residual = 0;
  double seconds = 0; ///< the detections and placements, all rounds
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `Quasiisothermic_mesh_layout::compute()` did: the reports of its steps, each as the
/// step's function returns it, and what the pipeline measured between them. A member is
/// meaningful when its stage ran (`stages_run`).
template <class VertexDescriptor>
struct Quasiisothermic_layout_report
{
  std::vector<Pipeline_stage> stages_run; ///< the stages that ran, in order
  std::array<double, 4> stage_seconds{{0, 0, 0, 0}}; ///< wall-clock time per stage, by `Pipeline_stage`

  // curvature
  /// The curvatures were given (`Quasiisothermic_mesh_layout::set_principal_curvatures()`),
  /// not estimated; `curvature` is then empty.
  bool given_curvatures = false;
  Principal_curvature_report curvature; ///< the estimation
  bool alpha_from_edge_tensors = false; ///< the edge angles come from the normal cycle at edge midpoints
  /// The curvature line field the layout follows (`continue_curvature_line_field()`): the
  /// confidence in the estimated directions, and the continuation where they are not defined.
  Curvature_line_smoothing_report curvature_line_field;
  /// The directions are defined nowhere, on less than 1% of the area (a spherical cap): the
  /// boundary alignment is free (`set_free_boundary_line_angles()`) and the layout has no cone.
  bool free_boundary = false;

  // layout
  Surface_topology topology; ///< of the input: connected, of any genus, with any number of boundary loops
  std::size_t split_boundary_slivers = 0; ///< boundary edges split first
  Cone_choice cone_choice = Cone_choice::automatic; ///< where the cones came from
  /// The cones of the layout: the given ones in their order, the automatic ones sorted by vertex.
  std::vector<Cone<VertexDescriptor>> cones;
  /// When the cones are automatic: how they were found.
  std::optional<Cone_detection_report<VertexDescriptor>> cone_detection;
  Parameterization_report parameterization; ///< the boundary angles, the conformal map, the layout
  /// The seamless correction, when the layout has cuts.
  std::optional<Seamless_layout_report> seamless;
  /// RMS residual of the log scale factors refitted to the corrected layout (`refit_log_scale()`).
  double log_scale_refit_rms = 0;
  Modulus_statistics modulus; ///< the quasiisothermic modulus against the estimated directions

  // remesh
  Quad_mesh_extraction_report<VertexDescriptor> quad_extraction; ///< the quad mesh
  /// The times the layout was redone from a coarser cone detection because its grid cells
  /// did not close into a manifold quad mesh (the layout's members are then those of the
  /// last layout, and `stage_seconds` counts the new layouts in the remesh stage).
  std::size_t remesh_relayouts = 0;
  /// Mean length of the edges of whole (untrimmed) cells of the quad mesh, input units.
  double mean_quad_edge_length = 0;
  long quad_mesh_euler_characteristic = 0; ///< V - E + F of the quad mesh
  /// The largest distance of an input vertex to the quad mesh, in `mean_quad_edge_length`s.
  /// Below 1 when the quad mesh covers the surface (about 1 at a sharp corner, which the
  /// panels cut); above 2 the pipeline warns: the layout shrank a thin part (a limb, a horn)
  /// below one grid cell, and no panel follows it.
  double max_input_distance_to_quads = 0;

  // optimize
  S_isothermic_report s_isothermic; ///< the optimisation
  std::size_t incircles = 0;        ///< faces of the result with an incircle

  /// Conditions the results do not show by themselves (an optimisation that found no
  /// S-isothermic mesh near the surface), one sentence each.
  std::vector<std::string> warnings;

  /// The wall-clock time of `stage`.
  double seconds(Pipeline_stage stage) const { return stage_seconds[std::size_t(stage)]; }
  /// Whether `stage` ran.
  bool ran(Pipeline_stage stage) const
  {
    return std::find(stages_run.begin(), stages_run.end(), stage) != stages_run.end();
  }
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Is told when a stage of `Quasiisothermic_mesh_layout::compute()` starts and ends, e.g. to
/// show progress or measure memory. Derive from it and override what you need.
struct Quasiisothermic_layout_visitor
{
  virtual ~Quasiisothermic_layout_visitor() = default;
  /// `stage` starts.
  virtual void stage_started(Pipeline_stage /* stage */) {}
  /// `stage` ended after `seconds`.
  virtual void stage_finished(Pipeline_stage /* stage */, double /* seconds */) {}
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The whole method of Sechelmann, R&ouml;rig and Bobenko (2012): from a triangulated disk to
/// a quad mesh along its principal curvature lines and to an S-isothermic mesh, every
/// decision made here, each step done by the package function named below.
///
/// `compute()` runs the stages up to `Quasiisothermic_layout_options::last_stage`:
/// 1. *curvature*: principal curvatures and directions (`estimate_principal_curvatures()`,
///    or `Normal_cycle_curvature_estimator` with its edge tensors), and the line angle
///    \f$\alpha\f$ of every edge (`compute_curvature_line_angles()`, paper eq. 1), against
///    the field continued where the directions are not defined
///    (`continue_curvature_line_field()`; with none defined, `set_free_boundary_line_angles()`);
/// 2. *layout*: boundary triangles flat across their boundary edge are split
///    (`split_boundary_slivers()`); the cones are given, none, or found at the
///    singularities of the curvature line field with the total that the boundary angles
///    require (`compute_boundary_angles()`, `detect_curvature_line_cones()`), the positive
///    ones then moved onto vertices inserted at their umbilics (`place_cones_at_umbilics()`);
///    every inserted vertex gets curvatures by one rule (`interpolate_principal_curvatures()`)
///    and its edges their \f$\alpha\f$; the quasiisothermic parameterization
///    (`Quasiisothermic_parameterization`) is corrected onto the integer grid
///    (`make_seamless()`), and where that folds triangles the cones are detected again on a
///    coarser scale; the log scale factors are refitted to the corrected layout
///    (`refit_log_scale()`), and the modulus measured (`compute_modulus()`);
/// 3. *remesh*: the quad mesh along the integer grid lines (`extract_quad_mesh()`), checked
///    against the layout's cuts and cones;
/// 4. *optimize*: a copy of it made S-isothermic near the input (`optimize_s_isothermic()`)
///    and its incircles (`compute_incircles()`).
///
/// The split and the placement insert vertices into the input mesh (on its triangles: the
/// surface does not change); they come after the existing vertices for `Surface_mesh`. The
/// per-element results are property maps of the input mesh, which must outlive this object.
///
/// \tparam TriangleMesh a model of `MutableFaceGraph`, `FaceListGraph`, `EdgeListGraph` and
///         `HalfedgeListGraph` with triangle faces: an oriented disk
/// \tparam PolygonMesh a model of `MutableFaceGraph` and `FaceListGraph` for the quad meshes.
///         <b>%Default:</b> `TriangleMesh`
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d`: the linear
///         algebra of every step (the conformal solver's fallback, the seamless correction,
///         the refit, the S-isothermic optimisation).
///         <b>%Default:</b> the `Solver_traits` of `ConformalSolver` when given, else
///         `Default_sparse_cholesky_solver_traits`
/// \tparam ConformalSolver a model of `ConformalSolver`.
///         <b>%Default:</b> `Discrete_conformal_map_solver<TriangleMesh, SolverTraits>`
/// \tparam VertexPointMap a read-write property map from the vertices of `TriangleMesh` to
///         its points. <b>%Default:</b> the internal point map
template <class TriangleMesh, class PolygonMesh = TriangleMesh, class SolverTraits = Default,
          class ConformalSolver = Default, class VertexPointMap = Default>
class Quasiisothermic_mesh_layout
{
  using Graph_traits = boost::graph_traits<TriangleMesh>;

public:
  /// \name Types
  /// @{
  using vertex_descriptor = typename Graph_traits::vertex_descriptor;     ///< a vertex of the mesh
  using halfedge_descriptor = typename Graph_traits::halfedge_descriptor; ///< a halfedge of the mesh
  using edge_descriptor = typename Graph_traits::edge_descriptor;         ///< an edge of the mesh
  using face_descriptor = typename Graph_traits::face_descriptor;         ///< a face of the mesh
  /// The vertex point map.
  using Vertex_point_map =
    typename Default::Get<VertexPointMap, typename boost::property_map<TriangleMesh, vertex_point_t>::type>::type;
  using Point_3 = typename boost::property_traits<Vertex_point_map>::value_type; ///< the point type
  using Geom_traits = typename Kernel_traits<Point_3>::Kernel;                   ///< its kernel
  using Vector_3 = typename Geom_traits::Vector_3;                               ///< a direction
  using Point_2 = typename Geom_traits::Point_2;                                 ///< a point of the layout
  /// The conformal solver.
  using Conformal_solver = typename Default::Get<
    ConformalSolver,
    Discrete_conformal_map_solver<TriangleMesh, typename Default::Get<SolverTraits, Default_sparse_cholesky_solver_traits>::type>>::type;
  /// The linear algebra.
  using Solver_traits = typename Default::Get<SolverTraits, internal::Conformal_solver_traits<Conformal_solver>>::type;
  using Cone_type = Cone<vertex_descriptor>;                          ///< a cone
  using Report = Quasiisothermic_layout_report<vertex_descriptor>;    ///< what `compute()` did
  using Options = Quasiisothermic_layout_options;                     ///< the options
  /// A face of the S-isothermic mesh with its incircle.
  using Incircle = std::pair<typename boost::graph_traits<PolygonMesh>::face_descriptor,
                             Face_incircle<typename GetGeomTraits<PolygonMesh>::type>>;

  /// A property map from the vertices of the mesh to `double`.
  using Vertex_scalar_map = typename boost::property_map<TriangleMesh, dynamic_vertex_property_t<double>>::type;
  /// A property map from the vertices of the mesh to `Vector_3`.
  using Vertex_vector_map = typename boost::property_map<TriangleMesh, dynamic_vertex_property_t<Vector_3>>::type;
  /// A property map from the edges of the mesh to `double`.
  using Edge_scalar_map = typename boost::property_map<TriangleMesh, dynamic_edge_property_t<double>>::type;
  /// A property map from the edges of the mesh to `char`, nonzero on the marked edges (a
  /// `bool` map would not work on every mesh model: OpenMesh has no `bool&` to hand out).
  using Edge_flag_map = typename boost::property_map<TriangleMesh, dynamic_edge_property_t<char>>::type;
  /// A property map from the halfedges of the mesh to `Point_2`.
  using Halfedge_uv_map = typename boost::property_map<TriangleMesh, dynamic_halfedge_property_t<Point_2>>::type;
  /// @}

  /// \name Creation
  /// @{

  /// The layout of `tm`, with its internal point map.
  explicit Quasiisothermic_mesh_layout(TriangleMesh& tm) : Quasiisothermic_mesh_layout(tm, get(vertex_point, tm)) {}

  /// The layout of `tm` with the points `vpm`, the conformal solver `solver` and the linear
  /// algebra `traits`.
  Quasiisothermic_mesh_layout(TriangleMesh& tm, Vertex_point_map vpm, Conformal_solver solver = Conformal_solver(),
                              Solver_traits traits = Solver_traits())
    : tm_(tm), vpm_(vpm), conformal_solver_(std::move(solver)), solver_traits_(std::move(traits))
  {}
  /// @}

  /// \name Settings
  /// @{

  /// The cones used with `Cone_choice::given`: interior vertices with curvature
  /// \f$\pm\pi\f$ (at most \f$\pi\f$, not 0), adding up to what the boundary angles require.
  void set_cones(std::vector<Cone_type> cones) { given_cones_ = std::move(cones); }

  /// Principal curvatures and unit directions known from elsewhere (the exact ones of a CAD
  /// surface, say), read at every vertex now: the curvature stage then takes them instead of
  /// estimating them, and computes the edge angles from `dmax`. The conventions are those of
  /// `estimate_principal_curvatures()`.
  ///
  /// \tparam KMap a readable property map from vertices to `double`
  /// \tparam DirectionMap a readable property map from vertices to `Vector_3`
  template <class KMap, class DirectionMap>
  void set_principal_curvatures(KMap kmax, KMap kmin, DirectionMap dmax, DirectionMap dmin)
  {
    curvature_ = new_curvature_maps();
    for(vertex_descriptor v : vertices(tm_))
    {
      put(curvature_.kmax, v, get(kmax, v));
      put(curvature_.kmin, v, get(kmin, v));
      put(curvature_.dmax, v, get(dmax, v));
      put(curvature_.dmin, v, get(dmin, v));
    }
    given_curvatures_ = true;
  }
  Conformal_solver& conformal_solver() { return conformal_solver_; } ///< the conformal solver
  Solver_traits& solver_traits() { return solver_traits_; }          ///< the linear algebra
  /// @}

  /// \name Computation
  /// @{

  /// Runs the stages up to `options.last_stage` and returns what they did. `visitor` is told
  /// when each stage starts and ends.
  ///
  /// \throws std::invalid_argument for a mesh the method cannot take (not a triangulated
  ///         disk, invalid given cones, invalid options), with the reason; the exceptions of
  ///         the steps for numerical failure (`Gauss_bonnet_error`, `Conformal_map_error`,
  ///         `Quad_extraction_error`, `std::runtime_error`). The results are then undefined;
  ///         the mesh may have the vertices inserted so far.
  const Report& compute(const Options& options = Options(), Quasiisothermic_layout_visitor&& visitor = {})
  {
    return compute(options, visitor);
  }

  /// The same with a visitor kept by the caller.
  const Report& compute(const Options& options, Quasiisothermic_layout_visitor& visitor)
  {
    report_ = Report();
    quads_.clear();
    s_isothermic_.clear();
    incircles_.clear();
    const std::array<void (Quasiisothermic_mesh_layout::*)(const Options&), 4> stages{
      {&Quasiisothermic_mesh_layout::run_curvature_stage, &Quasiisothermic_mesh_layout::run_layout_stage,
       &Quasiisothermic_mesh_layout::run_remesh_stage, &Quasiisothermic_mesh_layout::run_optimize_stage}};
    for(std::size_t s = 0; s <= std::size_t(options.last_stage); ++s)
    {
      const Pipeline_stage stage = Pipeline_stage(s);
      visitor.stage_started(stage);
      const internal::Stopwatch watch;
      (this->*stages[s])(options);
      report_.stage_seconds[s] = watch.seconds();
      report_.stages_run.push_back(stage);
      visitor.stage_finished(stage, report_.stage_seconds[s]);
    }
    return report_;
  }
  /// @}

  /// \name Results
  /// Each valid once its stage ran.
  /// @{
  TriangleMesh& mesh() const { return tm_; }                  ///< the input mesh, with its inserted vertices
  Vertex_point_map vertex_point_map() const { return vpm_; }   ///< its points
  const Report& report() const { return report_; }             ///< what `compute()` did
  Vertex_scalar_map kmax() const { return curvature_.kmax; }   ///< maximal principal curvature per vertex
  Vertex_scalar_map kmin() const { return curvature_.kmin; }   ///< minimal principal curvature per vertex
  Vertex_vector_map dmax() const { return curvature_.dmax; }   ///< unit direction of maximal curvature
  Vertex_vector_map dmin() const { return curvature_.dmin; }   ///< unit direction of minimal curvature
  /// How well the principal directions are defined at every vertex, in [0, 1]
  /// (`compute_curvature_line_confidence()`).
  Vertex_scalar_map confidence() const { return curvature_.confidence; }
  /// The direction of the curvature line field the layout follows: `dmax` where it is
  /// defined, continued where it is not (`continue_curvature_line_field()`).
  Vertex_vector_map line_dmax() const { return curvature_.line_dmax; }
  /// The line angle of every edge (paper eq. 1) against that field.
  Edge_scalar_map alpha() const { return curvature_.alpha; }
  /// The cones of the layout (`Quasiisothermic_layout_report::cones`).
  const std::vector<Cone_type>& cones() const { return report_.cones; }
  /// The seamless layout: per non-border halfedge `h` the corner of `target(h)` in `face(h)`,
  /// the quad grid lines at the integers.
  Halfedge_uv_map uv() const { return layout_.uv; }
  Vertex_scalar_map log_scale() const { return layout_.log_scale; } ///< log scale factors of the layout
  Edge_flag_map seams() const { return layout_.seam; }             ///< the cut graph: nonzero on its edges
  Edge_scalar_map modulus() const { return layout_.modulus; }      ///< the quasiisothermic modulus per edge
  const PolygonMesh& quad_mesh() const { return quads_; }          ///< the quad mesh before the optimisation
  const PolygonMesh& s_isothermic_mesh() const { return s_isothermic_; } ///< the optimised mesh
  const std::vector<Incircle>& incircles() const { return incircles_; }  ///< the incircles of the optimised mesh
  /// @}

private:
  struct Curvature_maps
  {
    Vertex_scalar_map kmax, kmin;
    Vertex_vector_map dmax, dmin;
    Edge_scalar_map alpha;
    Vertex_vector_map line_dmax;
    Vertex_scalar_map confidence;
  };
  struct Layout_maps
  {
    Halfedge_uv_map uv;
    Vertex_scalar_map log_scale;
    Edge_flag_map seam;
    Edge_scalar_map modulus;
  };

  // ---- the stages -------------------------------------------------------------------------

  void run_curvature_stage(const Options& options)
  {
    initialize_index_maps();
    report_.given_curvatures = given_curvatures_;
    if(given_curvatures_)
      compute_curvature_line_angles(tm_, curvature_.dmax, curvature_.alpha, parameters::vertex_point_map(vpm_));
    else
    {
      curvature_ = new_curvature_maps();
      estimate_curvature(options.curvature);
    }
    check_curvature_is_finite();
    follow_curvature_line_field(options.cone_detection);
  }

  Curvature_maps new_curvature_maps()
  {
    return Curvature_maps{get(dynamic_vertex_property_t<double>(), tm_),   get(dynamic_vertex_property_t<double>(), tm_),
                          get(dynamic_vertex_property_t<Vector_3>(), tm_), get(dynamic_vertex_property_t<Vector_3>(), tm_),
                          get(dynamic_edge_property_t<double>(), tm_),     get(dynamic_vertex_property_t<Vector_3>(), tm_),
                          get(dynamic_vertex_property_t<double>(), tm_)};
  }

  void run_layout_stage(const Options& options)
  {
    if(options.cones == Cone_choice::given) report_.cones = given_cones_;
    report_.cone_choice = options.cones;
    report_.topology = internal::check_connected_surface(internal::make_indexed_triangle_mesh(tm_, parameters::vertex_point_map(vpm_)));
    split_slivers(options.max_boundary_opposite_angle);

    detection_ = options.cone_detection;
    detection_.min_cone_separation = std::max(detection_.min_cone_separation, grid_spacing_in_mean_edge_lengths(options.grid));
    lay_out_from_coarsening(options, 0);
  }

  // The layout with the cones detected at `first` coarsening, then coarser while the seamless
  // correction folds triangles that grid lines meet or leaves the grid discontinuous (cones
  // that no seamless layout can put on the grid together), then its refitted scale and its
  // modulus.
  void lay_out_from_coarsening(const Options& options, std::size_t first)
  {
    const std::size_t max_coarsenings = this->max_coarsenings(options);
    for(coarsening_ = first;; ++coarsening_)
    {
      if(options.cones == Cone_choice::automatic) detect_cones(options, detection_, coarsening_);
      bool torn = false;
      try
      {
        lay_out(options);
      }
      catch(const Seamless_layout_error&)
      {
        if(coarsening_ == max_coarsenings) throw;
        torn = true;
      }
      const bool folded = torn || (report_.seamless && report_.seamless->flipped_triangles_meeting_grid_lines > 0);
      if(!folded || coarsening_ == max_coarsenings) break;
      coarsen(detection_);
    }
    if(report_.seamless)
      report_.log_scale_refit_rms = refit_log_scale(tm_, layout_.uv, layout_.log_scale,
                                                    parameters::vertex_point_map(vpm_).sparse_linear_solver(solver_traits_));
    report_.modulus = compute_modulus(tm_, curvature_.alpha, layout_.uv, layout_.modulus, directions_defined());
  }

  std::size_t max_coarsenings(const Options& options) const
  {
    return options.cones == Cone_choice::automatic ? options.max_cone_detection_coarsenings : 0;
  }

  static void coarsen(Curvature_line_singularity_parameters& detection)
  {
    detection.cancellation_radius *= 8.0 / 3.0;
    detection.smoothing_length *= 1.5;
  }

  // A layout whose grid cells do not close into a manifold quad mesh (automatic cones that
  // the grid does not resolve: two +pi cones in one cell) is laid out again from a coarser
  // cone detection, as a folded one is.
  void run_remesh_stage(const Options& options)
  {
    for(;;)
    {
      check_seams_match_layout();
      try
      {
        quads_.clear();
        report_.quad_extraction = extract_quad_mesh(tm_, layout_.uv, layout_.log_scale, quads_,
                                                    options.quad_extraction, parameters::vertex_point_map(vpm_));
        break;
      }
      catch(const Quad_extraction_error&)
      {
        if(coarsening_ >= max_coarsenings(options)) throw;
      }
      ++report_.remesh_relayouts;
      coarsen(detection_);
      lay_out_from_coarsening(options, coarsening_ + 1);
    }
    check_cones_match_layout();
    measure_quad_mesh();
    measure_input_distance_to_quads();
  }

  void run_optimize_stage(const Options& options)
  {
    if(num_faces(quads_) == 0) throw std::runtime_error("the quad mesh is empty: there is nothing to optimise");
    CGAL::copy_face_graph(quads_, s_isothermic_);
    report_.s_isothermic = optimize_s_isothermic(s_isothermic_, tm_, options.s_isothermic,
                                                 parameters::sparse_linear_solver(solver_traits_),
                                                 parameters::vertex_point_map(vpm_));
    incircles_ = compute_incircles(s_isothermic_, options.s_isothermic.incircle_tolerance);
    report_.incircles = incircles_.size();
    const std::string warning = report_.s_isothermic.warning();
    if(!warning.empty()) report_.warnings.push_back(warning);
  }

  // ---- curvature ----------------------------------------------------------------------------

  // The estimate per vertex, and alpha per edge: from the vertex directions, or with the
  // normal cycle from its tensor at the edge midpoints (the paper's choice).
  void estimate_curvature(const Principal_curvature_options& options)
  {
    if(options.method == Principal_curvature_method::normal_cycle)
    {
      Normal_cycle_options o;
      o.radius = options.radius;
      const Normal_cycle_curvature_estimator<TriangleMesh, Parallel_if_available_tag, Vertex_point_map, Geom_traits>
        estimator(tm_, o, vpm_);
      report_.curvature = estimator.estimate_all(curvature_.kmax, curvature_.kmin, curvature_.dmax, curvature_.dmin);
      auto edge_dmax = get(dynamic_edge_property_t<Vector_3>(), tm_);
      estimator.estimate_all_edges(edge_dmax);
      compute_curvature_line_angles_from_edge_lines(tm_, edge_dmax, curvature_.alpha, parameters::vertex_point_map(vpm_));
      report_.alpha_from_edge_tensors = true;
    }
    else
    {
      report_.curvature = estimate_principal_curvatures(tm_, curvature_.kmax, curvature_.kmin, curvature_.dmax,
                                                        curvature_.dmin, options, parameters::vertex_point_map(vpm_));
      compute_curvature_line_angles(tm_, curvature_.dmax, curvature_.alpha, parameters::vertex_point_map(vpm_));
    }
  }

  void check_curvature_is_finite() const
  {
    std::size_t index = 0;
    for(vertex_descriptor v : vertices(tm_))
    {
      const Vector_3 d = get(curvature_.dmax, v);
      for(double x : {double(get(curvature_.kmax, v)), double(get(curvature_.kmin, v)), CGAL::to_double(d.x()),
                      CGAL::to_double(d.y()), CGAL::to_double(d.z())})
        if(!std::isfinite(x))
          throw std::runtime_error("curvature estimation produced a non-finite value at vertex " + std::to_string(index));
      ++index;
    }
    for(edge_descriptor e : edges(tm_))
      if(!std::isfinite(get(curvature_.alpha, e)))
        throw std::runtime_error("the curvature line angle of an edge is not finite");
  }

  // The steps read the index maps of a const mesh, which CGAL does not initialize; the
  // internal ones of a mesh that has them (Polyhedron_3 with ids) are numbered here, at the
  // start and after every insertion of vertices.
  void initialize_index_maps()
  {
    CGAL::get_initialized_vertex_index_map(tm_);
    CGAL::get_initialized_halfedge_index_map(tm_);
    CGAL::get_initialized_edge_index_map(tm_);
    CGAL::get_initialized_face_index_map(tm_);
  }

  // Inserted vertices get curvatures by the one rule, the edges around them their alpha from
  // the vertex directions (the only edges that are new or changed).
  void give_curvature_to(const std::vector<Inserted_vertex<vertex_descriptor>>& inserted)
  {
    if(inserted.empty()) return;
    initialize_index_maps();
    interpolate_principal_curvatures(inserted, curvature_.kmax, curvature_.kmin, curvature_.dmax, curvature_.dmin);
    auto from_vertices = get(dynamic_edge_property_t<double>(), tm_);
    compute_curvature_line_angles(tm_, curvature_.dmax, from_vertices, parameters::vertex_point_map(vpm_));
    for(const auto& i : inserted)
      for(halfedge_descriptor h : halfedges_around_target(i.vertex, tm_))
        put(curvature_.alpha, edge(h, tm_), get(from_vertices, edge(h, tm_)));
    // A vertex on the boundary changes the boundary angles: the field is followed again. An
    // interior one (at an umbilic) is as sure of its directions as the least of its
    // neighbours, and the field elsewhere stays.
    if(std::any_of(inserted.begin(), inserted.end(), [&](const auto& i) { return is_border(i.vertex, tm_); }))
      follow_curvature_line_field(field_settings_);
    else
      for(const auto& i : inserted)
      {
        double least = 1;
        for(vertex_descriptor w : vertices_around_target(halfedge(i.vertex, tm_), tm_))
          least = std::min(least, double(get(curvature_.confidence, w)));
        put(curvature_.confidence, i.vertex, least);
        put(curvature_.line_dmax, i.vertex, get(curvature_.dmax, i.vertex));
      }
  }

  // The field the layout follows (continue_curvature_line_field()) with the smoothing of
  // `settings`: alpha from it on the edges with an end whose directions are not quite
  // defined; the estimator's alpha on the others.
  void follow_curvature_line_field(const Curvature_line_singularity_parameters& settings)
  {
    field_settings_ = settings;
    report_.curvature_line_field =
      continue_curvature_line_field(tm_, curvature_.kmax, curvature_.kmin, curvature_.dmax, curvature_.line_dmax,
                                    curvature_.confidence, settings, parameters::vertex_point_map(vpm_));
    report_.free_boundary = false;
    if(report_.curvature_line_field.confidence.defined_vertices == num_vertices(tm_)) return;
    auto from_field = get(dynamic_edge_property_t<double>(), tm_);
    compute_curvature_line_angles(tm_, curvature_.line_dmax, from_field, parameters::vertex_point_map(vpm_));
    for(edge_descriptor e : edges(tm_))
      if(edge_confidence(e) < 1) put(curvature_.alpha, e, get(from_field, e));
    if(report_.curvature_line_field.confidence.defined_area_fraction < 0.01)
      report_.free_boundary = set_free_boundary_line_angles(tm_, curvature_.alpha, parameters::vertex_point_map(vpm_));
  }

  double edge_confidence(edge_descriptor e) const
  {
    const halfedge_descriptor h = halfedge(e, tm_);
    return std::min(get(curvature_.confidence, source(h, tm_)), get(curvature_.confidence, target(h, tm_)));
  }

  // The edges whose modulus measures the layout: both ends with their directions defined.
  Edge_flag_map directions_defined() const
  {
    Edge_flag_map defined = get(dynamic_edge_property_t<char>(), tm_);
    for(edge_descriptor e : edges(tm_)) put(defined, e, char(edge_confidence(e) >= 0.5));
    return defined;
  }

  // ---- layout ---------------------------------------------------------------------------------

  void split_slivers(double max_opposite_angle)
  {
    const auto inserted = split_boundary_slivers(tm_, max_opposite_angle, parameters::vertex_point_map(vpm_));
    give_curvature_to(inserted);
    report_.split_boundary_slivers = inserted.size();
  }

  // The grid spacing of `grid_spacing()` over the mean edge length.
  double grid_spacing_in_mean_edge_lengths(const Parameterization_options& grid) const
  {
    const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm_, parameters::vertex_point_map(vpm_));
    double area = 0;
    for(std::size_t f = 0; f < mesh.number_of_faces(); ++f) area += 0.5 * mesh.face_area_normal(int(f)).norm();
    return mesh.mean_edge_length > 0 ? grid_spacing(area, mesh.mean_edge_length, grid) / mesh.mean_edge_length : 0.0;
  }

  // The cones of the curvature line field with the total the boundary angles require, the
  // positive ones placed at their umbilics.
  void detect_cones(const Options& options, const Curvature_line_singularity_parameters& detection,
                    std::size_t coarsening)
  {
    const internal::Stopwatch watch;
    if(coarsening > 0) follow_curvature_line_field(detection);
    auto theta = get(dynamic_vertex_property_t<double>(), tm_);
    const Boundary_angles_summary boundary =
      compute_boundary_angles(tm_, curvature_.alpha, theta, parameters::vertex_point_map(vpm_));
    Cone_detection_report<vertex_descriptor> r;
    r.parameters = detection;
    r.coarsenings = coarsening;
    // Directions nowhere defined: the free boundary needs no cone, and there is no field
    // whose singularities they could be.
    if(report_.free_boundary) r.detection.required_curvature_over_pi = boundary.required_cone_curvature_over_pi;
    else
      r.detection = detect_curvature_line_cones(tm_, curvature_.kmax, curvature_.kmin, curvature_.dmax, curvature_.alpha,
                                                boundary.required_cone_curvature_over_pi, detection,
                                                parameters::vertex_point_map(vpm_));
    report_.cones = r.detection.cones;
    if(options.cone_placement == Cone_placement::umbilic && !report_.free_boundary)
    {
      r.placed_at_umbilics = true;
      r.placement = place_cones_at_umbilics(tm_, report_.cones, r.detection.umbilics, options.umbilic_placement,
                                            parameters::vertex_point_map(vpm_));
      give_curvature_to(r.placement.inserted);
    }
    std::sort(report_.cones.begin(), report_.cones.end(),
              [](const Cone_type& a, const Cone_type& b) { return a.vertex < b.vertex; });
    const double pi = internal::pi;
    r.gauss_bonnet_residual = total_curvature_over_pi(report_.cones) * pi + boundary.boundary_curvature -
                              2 * pi * boundary.euler_characteristic;
    r.seconds = watch.seconds() + (report_.cone_detection ? report_.cone_detection->seconds : 0.0);
    report_.cone_detection = std::move(r);
  }

  // The parameterization with the cones, corrected onto the integer grid when it has cuts.
  void lay_out(const Options& options)
  {
    layout_ = Layout_maps{get(dynamic_halfedge_property_t<Point_2>(), tm_), get(dynamic_vertex_property_t<double>(), tm_),
                          get(dynamic_edge_property_t<char>(), tm_), get(dynamic_edge_property_t<double>(), tm_)};
    report_.seamless.reset();
    // A temporary: its solver's factorization is released before the seamless correction
    // factorizes its own system.
    report_.parameterization =
      Quasiisothermic_parameterization<TriangleMesh, Conformal_solver>(options.grid, conformal_solver_)
        .parameterize(tm_, curvature_.alpha, report_.cones, layout_.uv, layout_.log_scale, layout_.seam,
                      parameters::vertex_point_map(vpm_));
    if(report_.parameterization.seam_edges > 0)
      report_.seamless = make_seamless(tm_, layout_.uv, layout_.seam, report_.cones, options.seamless,
                                       parameters::sparse_linear_solver(solver_traits_));
  }

  // ---- remesh ---------------------------------------------------------------------------------

  // An edge off the cut graph must have the same corners on both sides.
  void check_seams_match_layout() const
  {
    for(edge_descriptor e : edges(tm_))
    {
      if(is_border(e, tm_) || get(layout_.seam, e)) continue;
      const halfedge_descriptor h = halfedge(e, tm_), o = opposite(h, tm_);
      const Point_2 a[2] = {get(layout_.uv, h), get(layout_.uv, prev(h, tm_))};
      const Point_2 b[2] = {get(layout_.uv, prev(o, tm_)), get(layout_.uv, o)};
      for(int i = 0; i < 2; ++i)
      {
        const double x = CGAL::to_double(a[i].x()), y = CGAL::to_double(a[i].y());
        const double scale = std::max({1.0, std::abs(x), std::abs(y)});
        if(std::max(std::abs(x - CGAL::to_double(b[i].x())), std::abs(y - CGAL::to_double(b[i].y()))) > 1e-6 * scale)
          throw std::runtime_error("an edge off the cut graph has different layout coordinates on its two sides");
      }
    }
  }

  // The vertices where the quad extraction found the charts turning must be the cones.
  void check_cones_match_layout() const
  {
    const auto& found = report_.quad_extraction.cones;
    for(const auto& c : found)
    {
      const auto it = std::find_if(report_.cones.begin(), report_.cones.end(),
                                   [&](const Cone_type& k) { return k.vertex == c.vertex; });
      if(it == report_.cones.end())
        throw std::runtime_error("the layout turns its charts around a vertex that is not a cone");
      if(double(it->curvature_over_pi) != c.curvature_over_pi)
        throw std::runtime_error("a cone of curvature " + std::to_string(it->curvature_over_pi) +
                                 " pi has a different curvature in the layout");
    }
    for(const Cone_type& k : report_.cones)
      if(std::none_of(found.begin(), found.end(), [&](const auto& c) { return c.vertex == k.vertex; }))
        throw std::runtime_error("a cone is not a cone of the layout: its charts do not turn around it");
  }

  void measure_quad_mesh()
  {
    using Quad_halfedge = typename boost::graph_traits<PolygonMesh>::halfedge_descriptor;
    using Quad_face = typename boost::graph_traits<PolygonMesh>::face_descriptor;
    const auto qpm = get_const_property_map(vertex_point, quads_);
    std::set<Quad_face> trimmed;
    for(Quad_face f : faces(quads_))
      for(Quad_halfedge h : halfedges_around_face(halfedge(f, quads_), quads_))
        if(is_border(opposite(h, quads_), quads_)) trimmed.insert(f);
    double length = 0;
    std::size_t count = 0;
    for(auto e : edges(quads_))
    {
      const Quad_halfedge h = halfedge(e, quads_);
      if(is_border_edge(h, quads_) || trimmed.count(face(h, quads_)) || trimmed.count(face(opposite(h, quads_), quads_)))
        continue;
      length += std::sqrt(CGAL::to_double(CGAL::squared_distance(get(qpm, source(h, quads_)), get(qpm, target(h, quads_)))));
      ++count;
    }
    report_.mean_quad_edge_length = count > 0 ? length / double(count) : 0.0;
    report_.quad_mesh_euler_characteristic =
      long(num_vertices(quads_)) - long(num_edges(quads_)) + long(num_faces(quads_));
  }

  // The distances of the input vertices to the quad mesh (its faces fanned into triangles),
  // and the warning when a part of the surface is more than two panels away from it.
  void measure_input_distance_to_quads()
  {
    using Triangle_3 = typename Geom_traits::Triangle_3;
    using Primitive = CGAL::AABB_triangle_primitive<Geom_traits, typename std::vector<Triangle_3>::const_iterator>;
    const auto qpm = get_const_property_map(vertex_point, quads_);
    auto point = [&](auto v) {
      const auto& p = get(qpm, v);
      return Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    };
    std::vector<Triangle_3> triangles;
    for(auto f : faces(quads_))
    {
      const auto h0 = halfedge(f, quads_);
      for(auto h = next(h0, quads_); next(h, quads_) != h0; h = next(h, quads_))
        triangles.emplace_back(point(target(h0, quads_)), point(target(h, quads_)), point(target(next(h, quads_), quads_)));
    }
    report_.max_input_distance_to_quads = 0;
    if(triangles.empty() || !(report_.mean_quad_edge_length > 0)) return;
    CGAL::AABB_tree<CGAL::AABB_traits<Geom_traits, Primitive>> tree(triangles.begin(), triangles.end());
    tree.accelerate_distance_queries();
    double max_squared = 0;
    for(vertex_descriptor v : vertices(tm_))
      max_squared = std::max(max_squared, CGAL::to_double(tree.squared_distance(get(vpm_, v))));
    report_.max_input_distance_to_quads = std::sqrt(max_squared) / report_.mean_quad_edge_length;
    if(report_.max_input_distance_to_quads > 2)
    {
      char text[256];
      std::snprintf(text, sizeof text,
                    "parts of the surface are up to %.1f panel sizes away from the quad mesh: the layout shrinks "
                    "them below one grid cell (thin parts, limbs), and no panel follows them",
                    report_.max_input_distance_to_quads);
      report_.warnings.push_back(text);
    }
  }

  TriangleMesh& tm_;
  Vertex_point_map vpm_;
  Conformal_solver conformal_solver_;
  Solver_traits solver_traits_;
  std::vector<Cone_type> given_cones_;
  bool given_curvatures_ = false;
  Curvature_line_singularity_parameters detection_; // of the last cone detection
  std::size_t coarsening_ = 0;                      // its coarsening
  Report report_;
  Curvature_maps curvature_;
  Curvature_line_singularity_parameters field_settings_; // of the field the layout follows
  Layout_maps layout_;
  PolygonMesh quads_, s_isothermic_;
  std::vector<Incircle> incircles_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_QUASIISOTHERMIC_MESH_LAYOUT_H
