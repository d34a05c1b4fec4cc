// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CONNECTED_COMPONENT_LAYOUTS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CONNECTED_COMPONENT_LAYOUTS_H

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/Surface_topology.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/surface_topology.h>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The visitor of `Connected_component_layouts`: told when the layout of each component
/// starts, then of its stages as `Quasiisothermic_mesh_layout` tells them.
struct Connected_component_layouts_visitor : Quasiisothermic_layout_visitor
{
  /// The layout of component `component` (from 0) of `components`, which has `faces` faces, starts.
  virtual void component_started(std::size_t /* component */, std::size_t /* components */, std::size_t /* faces */) {}
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The method of `Quasiisothermic_mesh_layout` on a mesh of several connected components
/// (across edges): a scan of separate parts, a model of several shells. Each component is a
/// surface of its own, laid out on its own with the same options; the results are kept per
/// component and the quad meshes are joined into one mesh.
///
/// The components are numbered by their first face in the face order of the input (as
/// `Polygon_mesh_processing::connected_components()` numbers them). Each is copied into a mesh
/// of its own, its vertices and faces in the input's order, and laid out by one
/// `Quasiisothermic_mesh_layout`; the maps between the vertices and faces of the input and
/// those of the components go both ways. A mesh of one component is laid out in place, by
/// one `Quasiisothermic_mesh_layout` on the input mesh itself: the results are exactly the
/// pipeline's, and the vertices it inserts are added to the input mesh. With several
/// components the input mesh is not changed.
///
/// The grid is the same on every component: the grid spacing that
/// `Quasiisothermic_layout_options::grid` gives for the whole input (its area, its mean edge
/// length) is given to each component, so that panels have one size across the components.
/// The other lengths of the options, in mean edge lengths, are of each component's own
/// mean edge length: they are about how finely the surface is sampled.
///
/// Every component must be one the pipeline takes; when one is not (too small to hold a
/// grid cell, handles whose holonomy cannot be met, a numerical failure), `compute()` throws for the whole mesh, naming the
/// component, rather than leave it out: results that silently lack a part of the input
/// would look complete.
///
/// \tparam TriangleMesh a model of `MutableFaceGraph`, `FaceListGraph`, `EdgeListGraph` and
///         `HalfedgeListGraph` with triangle faces, whose components are oriented surfaces,
///         and whose `vertices()` and `faces()` list them in the order they were added
/// \tparam PolygonMesh a model of `MutableFaceGraph` and `FaceListGraph` for the quad meshes.
///         <b>%Default:</b> `TriangleMesh`
/// \tparam SolverTraits, ConformalSolver as for `Quasiisothermic_mesh_layout`
///
/// The points are those of the internal point map, of the input and of the components.
template <class TriangleMesh, class PolygonMesh = TriangleMesh, class SolverTraits = Default,
          class ConformalSolver = Default>
class Connected_component_layouts
{
  using Graph_traits = boost::graph_traits<TriangleMesh>;
  using Polygon_traits = boost::graph_traits<PolygonMesh>;

public:
  /// \name Types
  /// @{

  /// The layout of one component.
  using Layout = Quasiisothermic_mesh_layout<TriangleMesh, PolygonMesh, SolverTraits, ConformalSolver>;
  using vertex_descriptor = typename Graph_traits::vertex_descriptor; ///< a vertex of the input or of a component
  using face_descriptor = typename Graph_traits::face_descriptor;     ///< a face of the input or of a component
  using polygon_face_descriptor = typename Polygon_traits::face_descriptor; ///< a face of a quad mesh
  using Conformal_solver = typename Layout::Conformal_solver; ///< the conformal solver of each component
  using Solver_traits = typename Layout::Solver_traits;       ///< the linear algebra of each component
  using Options = Quasiisothermic_layout_options;             ///< the options, the same for every component
  using Report = typename Layout::Report;                     ///< what the layout of one component did
  using Cone_type = Cone<vertex_descriptor>;                  ///< a cone
  /// A face of the joined S-isothermic mesh with its incircle.
  using Incircle = typename Layout::Incircle;
  /// A vertex of a component: the component's number and the vertex in its mesh.
  using Component_vertex = std::pair<std::size_t, vertex_descriptor>;
  /// A face of a component: the component's number and the face in its mesh.
  using Component_face = std::pair<std::size_t, face_descriptor>;
  /// @}

  /// \name Creation
  /// @{

  /// Splits `tm` into its connected components; each is laid out with a copy of `solver`
  /// and of `traits`.
  explicit Connected_component_layouts(TriangleMesh& tm, Conformal_solver solver = Conformal_solver(),
                                       Solver_traits traits = Solver_traits())
    : tm_(tm)
  {
    const std::vector<std::size_t> component = face_components();
    face_counts_.assign(component_count(component), 0);
    for(std::size_t c : component) ++face_counts_[c];
    if(face_counts_.size() == 1) keep_single_component(solver, traits);
    else copy_components(component, solver, traits);
    for(std::size_t c = 0; c < number_of_components(); ++c)
      topologies_.push_back(internal::surface_topology(internal::make_indexed_triangle_mesh(component_mesh(c))));
  }
  /// @}

  /// \name Settings
  /// @{

  /// The cones used with `Cone_choice::given`, at vertices of the input: each goes to the
  /// layout of its component. A component with none is laid out without cones.
  void set_cones(const std::vector<Cone_type>& cones)
  {
    std::vector<std::vector<Cone_type>> per_component(number_of_components());
    for(const Cone_type& k : cones)
    {
      const Component_vertex v = component_vertex(k.vertex);
      per_component[v.first].push_back(Cone_type{v.second, k.curvature_over_pi});
    }
    for(std::size_t c = 0; c < number_of_components(); ++c) layouts_[c]->set_cones(std::move(per_component[c]));
  }
  /// @}

  /// \name Computation
  /// @{

  /// Checks that every component is one surface, then lays out each one, from the
  /// first, up to `options.last_stage`, and joins their quad meshes. `visitor` is told when
  /// each component and each of its stages starts and ends.
  ///
  /// \throws std::invalid_argument for a component the method cannot take, and
  ///         std::runtime_error for any other failure of the layout of a component, the
  ///         message starting with the component, e.g. "component 3 of 17 (1204 faces): ";
  ///         of a connected mesh, the exceptions of `Quasiisothermic_mesh_layout::compute()`.
  ///         The results are then undefined.
  void compute(const Options& options = Options(), Connected_component_layouts_visitor&& visitor = {})
  {
    compute(options, visitor);
  }

  /// The same with a visitor kept by the caller.
  void compute(const Options& options, Connected_component_layouts_visitor& visitor)
  {
    check_components();
    component_options_ = options_per_component(options);
    for(std::size_t c = 0; c < number_of_components(); ++c)
    {
      visitor.component_started(c, number_of_components(), face_counts_[c]);
      // One component: the pipeline's exceptions as they are.
      if(number_of_components() == 1)
      {
        layouts_[c]->compute(component_options_[c], visitor);
        continue;
      }
      try
      {
        layouts_[c]->compute(component_options_[c], visitor);
      }
      catch(const std::invalid_argument& e)
      {
        throw std::invalid_argument(component_name(c) + e.what());
      }
      catch(const std::exception& e)
      {
        throw std::runtime_error(component_name(c) + e.what());
      }
    }
    join_results();
  }
  /// @}

  /// \name Components
  /// @{
  std::size_t number_of_components() const { return face_counts_.size(); } ///< the connected components
  Layout& layout(std::size_t c) { return *layouts_.at(c); }             ///< the layout of component `c`
  const Layout& layout(std::size_t c) const { return *layouts_.at(c); } ///< the layout of component `c`
  /// What the layout of component `c` did.
  const Report& report(std::size_t c) const { return layouts_.at(c)->report(); }
  /// The mesh of component `c`, with the vertices its layout inserted (the input mesh itself
  /// when it has one component).
  TriangleMesh& component_mesh(std::size_t c) const { return layouts_.at(c)->mesh(); }
  /// The topology of component `c`, as in the input.
  const Surface_topology& topology(std::size_t c) const { return topologies_.at(c); }
  /// The faces of component `c` in the input.
  std::size_t number_of_faces(std::size_t c) const { return face_counts_.at(c); }
  /// The options component `c` was laid out with: those of `compute()`, with the grid
  /// spacing of the whole input when there are several components.
  const Options& options(std::size_t c) const { return component_options_.at(c); }
  /// @}

  /// \name Maps between the input and the components
  /// @{

  /// The component and component vertex of vertex `v` of the input.
  Component_vertex component_vertex(vertex_descriptor v) const
  {
    return component_vertex_.at(std::size_t(get(input_vertex_index_, v)));
  }
  /// The component and component face of face `f` of the input (a face the layout split
  /// keeps one of its parts).
  Component_face component_face(face_descriptor f) const { return component_face_.at(std::size_t(get(input_face_index_, f))); }
  /// The input vertex of vertex `v` of component `c`; `null_vertex()` for a vertex its layout inserted.
  vertex_descriptor input_vertex(std::size_t c, vertex_descriptor v) const { return get(input_vertex_of_.at(c), v); }
  /// The input face of face `f` of component `c`; `null_face()` for a face its layout added.
  face_descriptor input_face(std::size_t c, face_descriptor f) const { return get(input_face_of_.at(c), f); }
  /// @}

  /// \name Joined results
  /// Each valid once its stage ran; the faces of the components follow each other, from the
  /// first. With one component, these are the meshes of its layout themselves.
  /// @{

  /// The quad meshes of all components.
  const PolygonMesh& quad_mesh() const { return single() ? layouts_[0]->quad_mesh() : quads_; }
  /// The optimised meshes of all components.
  const PolygonMesh& s_isothermic_mesh() const { return single() ? layouts_[0]->s_isothermic_mesh() : s_isothermic_; }
  /// The incircles of every component, on the faces of `s_isothermic_mesh()`.
  const std::vector<Incircle>& incircles() const { return single() ? layouts_[0]->incircles() : incircles_; }
  /// The faces of `quad_mesh()` that are those of component `c`.
  const std::vector<polygon_face_descriptor>& quad_faces(std::size_t c) const { return quad_faces_.at(c); }
  /// The faces of `s_isothermic_mesh()` that are those of component `c`.
  const std::vector<polygon_face_descriptor>& s_isothermic_faces(std::size_t c) const { return s_isothermic_faces_.at(c); }
  /// @}

private:
  using Vertex_index_map = typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type;
  using Face_index_map = typename CGAL::GetInitializedFaceIndexMap<TriangleMesh>::const_type;
  using Input_vertex_map = typename boost::property_map<TriangleMesh, dynamic_vertex_property_t<vertex_descriptor>>::type;
  using Input_face_map = typename boost::property_map<TriangleMesh, dynamic_face_property_t<face_descriptor>>::type;
  using Component_point = typename boost::property_traits<
    typename boost::property_map<TriangleMesh, vertex_point_t>::type>::value_type;

  // ---- the split ----------------------------------------------------------------------------

  // The component of every face, by the input's face index.
  std::vector<std::size_t> face_components()
  {
    input_vertex_index_ = CGAL::get_initialized_vertex_index_map(tm_);
    input_face_index_ = CGAL::get_initialized_face_index_map(tm_);
    std::vector<std::size_t> component(num_faces(tm_), 0);
    Polygon_mesh_processing::connected_components(tm_, boost::make_iterator_property_map(component.begin(), input_face_index_),
                                                  parameters::face_index_map(input_face_index_));
    return component;
  }

  static std::size_t component_count(const std::vector<std::size_t>& component)
  {
    std::size_t count = 0;
    for(std::size_t c : component) count = std::max(count, c + 1);
    return count;
  }

  // One component: the pipeline on the input mesh, the maps the identity. The vertices and
  // faces the layout adds get a default descriptor: the null one of CGAL's graphs.
  void keep_single_component(const Conformal_solver& solver, const Solver_traits& traits)
  {
    input_vertex_of_.push_back(get(dynamic_vertex_property_t<vertex_descriptor>(), tm_));
    input_face_of_.push_back(get(dynamic_face_property_t<face_descriptor>(), tm_));
    for(vertex_descriptor v : vertices(tm_))
    {
      put(input_vertex_of_[0], v, v);
      component_vertex_.emplace_back(0, v);
    }
    for(face_descriptor f : faces(tm_))
    {
      put(input_face_of_[0], f, f);
      component_face_.emplace_back(0, f);
    }
    layouts_.push_back(std::make_unique<Layout>(tm_, get(vertex_point, tm_), solver, traits));
  }

  // Several: each component copied into a mesh of its own, vertices and faces in the input's
  // order (a polygon soup keeps them, where copying the graph would renumber the vertices).
  void copy_components(const std::vector<std::size_t>& component, const Conformal_solver& solver,
                       const Solver_traits& traits)
  {
    const std::size_t count = number_of_components();
    const auto vpm = get(vertex_point, tm_);
    std::vector<std::vector<face_descriptor>> component_faces(count);
    for(face_descriptor f : faces(tm_)) component_faces[component[std::size_t(get(input_face_index_, f))]].push_back(f);
    component_vertex_.assign(num_vertices(tm_), Component_vertex(0, Graph_traits::null_vertex()));
    component_face_.assign(num_faces(tm_), Component_face(0, Graph_traits::null_face()));
    // Every vertex of a face is of that face's component; each goes to its component's soup.
    const std::size_t none = count;
    std::vector<std::size_t> vertex_component(num_vertices(tm_), none), soup_index(num_vertices(tm_), 0);
    for(face_descriptor f : faces(tm_))
      for(vertex_descriptor v : vertices_around_face(halfedge(f, tm_), tm_))
        vertex_component[get(input_vertex_index_, v)] = component[std::size_t(get(input_face_index_, f))];
    std::vector<std::vector<vertex_descriptor>> component_vertices(count);
    std::vector<std::vector<Component_point>> component_points(count);
    for(vertex_descriptor v : vertices(tm_))
    {
      const std::size_t i = get(input_vertex_index_, v), c = vertex_component[i];
      if(c == none) continue; // a vertex of no face
      soup_index[i] = component_points[c].size();
      component_points[c].push_back(Component_point(get(vpm, v)));
      component_vertices[c].push_back(v);
    }
    for(std::size_t c = 0; c < count; ++c)
    {
      const std::vector<vertex_descriptor>& input_vertices = component_vertices[c];
      const std::vector<Component_point>& points = component_points[c];
      std::vector<std::vector<std::size_t>> triangles;
      for(face_descriptor f : component_faces[c])
      {
        triangles.emplace_back();
        for(vertex_descriptor v : vertices_around_face(halfedge(f, tm_), tm_))
          triangles.back().push_back(soup_index[get(input_vertex_index_, v)]);
      }
      meshes_.push_back(std::make_unique<TriangleMesh>());
      TriangleMesh& mesh = *meshes_.back();
      Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, mesh);
      link_component(c, mesh, input_vertices, component_faces[c]);
      layouts_.push_back(std::make_unique<Layout>(mesh, get(vertex_point, mesh), solver, traits));
    }
  }

  // The maps both ways between component `c`, whose mesh lists its vertices and faces in the
  // order of `input_vertices` and `input_faces`, and the input.
  void link_component(std::size_t c, TriangleMesh& mesh, const std::vector<vertex_descriptor>& input_vertices,
                      const std::vector<face_descriptor>& input_faces)
  {
    if(num_vertices(mesh) != input_vertices.size() || num_faces(mesh) != input_faces.size())
      throw std::invalid_argument(component_name(c) + "its faces do not form a polygon mesh");
    input_vertex_of_.push_back(get(dynamic_vertex_property_t<vertex_descriptor>(), mesh));
    input_face_of_.push_back(get(dynamic_face_property_t<face_descriptor>(), mesh));
    std::size_t i = 0;
    for(vertex_descriptor v : vertices(mesh))
    {
      put(input_vertex_of_[c], v, input_vertices[i]);
      component_vertex_[get(input_vertex_index_, input_vertices[i++])] = Component_vertex(c, v);
    }
    i = 0;
    for(face_descriptor f : faces(mesh))
    {
      put(input_face_of_[c], f, input_faces[i]);
      component_face_[get(input_face_index_, input_faces[i++])] = Component_face(c, f);
    }
  }

  // ---- the layouts --------------------------------------------------------------------------

  // The start of the messages about component `c`, counted from 1 for people; nothing for
  // the one component of a connected mesh.
  std::string component_name(std::size_t c) const
  {
    if(number_of_components() == 1) return std::string();
    const std::size_t faces = face_counts_[c];
    return "component " + std::to_string(c + 1) + " of " + std::to_string(number_of_components()) + " (" +
           std::to_string(faces) + (faces == 1 ? " face" : " faces") + "): ";
  }

  // Every component one surface, before any is laid out.
  void check_components() const
  {
    for(std::size_t c = 0; c < number_of_components(); ++c)
    {
      try
      {
        internal::check_connected_surface(internal::make_indexed_triangle_mesh(component_mesh(c)));
      }
      catch(const std::invalid_argument& e)
      {
        throw std::invalid_argument(component_name(c) + e.what());
      }
    }
  }

  // The options of each component: with several, the grid spacing of the whole input.
  std::vector<Options> options_per_component(const Options& options) const
  {
    std::vector<Options> result(number_of_components(), options);
    if(number_of_components() == 1) return result;
    const double spacing = grid_spacing(internal::make_indexed_triangle_mesh(tm_), options.grid);
    for(std::size_t c = 0; c < number_of_components(); ++c)
    {
      const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(component_mesh(c));
      result[c].grid.cells = 0;
      result[c].grid.spacing_in_mean_edge_lengths = spacing / mesh.mean_edge_length;
    }
    return result;
  }

  static double grid_spacing(const internal::Indexed_triangle_mesh& mesh, const Parameterization_options& grid)
  {
    double area = 0;
    for(std::size_t f = 0; f < mesh.number_of_faces(); ++f) area += 0.5 * mesh.face_area_normal(int(f)).norm();
    return Quasiisothermic_layout::grid_spacing(area, mesh.mean_edge_length, grid);
  }

  // ---- the joined meshes --------------------------------------------------------------------

  bool single() const { return number_of_components() == 1; }

  void join_results()
  {
    clear(quads_);
    clear(s_isothermic_);
    incircles_.clear();
    quad_faces_.assign(number_of_components(), {});
    s_isothermic_faces_.assign(number_of_components(), {});
    for(std::size_t c = 0; c < number_of_components(); ++c)
    {
      const Layout& layout = *layouts_[c];
      if(layout.report().ran(Pipeline_stage::remesh))
        quad_faces_[c] = single() ? own_faces(layout.quad_mesh()) : append(layout.quad_mesh(), quads_);
      if(!layout.report().ran(Pipeline_stage::optimize)) continue;
      if(single())
      {
        s_isothermic_faces_[c] = own_faces(layout.s_isothermic_mesh());
        continue;
      }
      s_isothermic_faces_[c] = append(layout.s_isothermic_mesh(), s_isothermic_);
      const auto index = CGAL::get_initialized_face_index_map(layout.s_isothermic_mesh());
      for(const Incircle& circle : layout.incircles())
        incircles_.emplace_back(s_isothermic_faces_[c][std::size_t(get(index, circle.first))], circle.second);
    }
  }

  static std::vector<polygon_face_descriptor> own_faces(const PolygonMesh& mesh)
  {
    return std::vector<polygon_face_descriptor>(faces(mesh).begin(), faces(mesh).end());
  }

  // Appends `part` to `joined`; returns the new faces, by the face index of `part`.
  static std::vector<polygon_face_descriptor> append(const PolygonMesh& part, PolygonMesh& joined)
  {
    const auto index = CGAL::get_initialized_face_index_map(part);
    std::vector<polygon_face_descriptor> joined_faces(num_faces(part));
    std::vector<std::pair<polygon_face_descriptor, polygon_face_descriptor>> pairs;
    CGAL::copy_face_graph(part, joined, parameters::face_to_face_output_iterator(std::back_inserter(pairs)));
    for(const auto& p : pairs) joined_faces[std::size_t(get(index, p.first))] = p.second;
    return joined_faces;
  }

  TriangleMesh& tm_;
  Vertex_index_map input_vertex_index_;
  Face_index_map input_face_index_;
  std::vector<std::unique_ptr<TriangleMesh>> meshes_; // the copies of several components
  std::vector<std::unique_ptr<Layout>> layouts_;
  std::vector<std::size_t> face_counts_;
  std::vector<Surface_topology> topologies_;
  std::vector<Options> component_options_;
  std::vector<Component_vertex> component_vertex_; // by input vertex index
  std::vector<Component_face> component_face_;     // by input face index
  std::vector<Input_vertex_map> input_vertex_of_;  // per component
  std::vector<Input_face_map> input_face_of_;      // per component
  PolygonMesh quads_, s_isothermic_;
  std::vector<Incircle> incircles_;
  std::vector<std::vector<polygon_face_descriptor>> quad_faces_, s_isothermic_faces_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CONNECTED_COMPONENT_LAYOUTS_H
