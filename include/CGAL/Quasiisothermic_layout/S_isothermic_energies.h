// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_S_ISOTHERMIC_ENERGIES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_S_ISOTHERMIC_ENERGIES_H

#include <CGAL/Quasiisothermic_layout/Energy_sum.h>
#include <CGAL/Quasiisothermic_layout/internal/element_residuals.h>
#include <CGAL/Quasiisothermic_layout/internal/s_isothermic_geometry.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
/// How `Planarity_energy` measures the non-planarity of a quad.
enum class Planarity_measure
{
  /// The distance between the two diagonal lines (paper eq. 7), over the mean edge length.
  diagonal_distance,
  /// Six times the volume of the tetrahedron of the four vertices over \f$2h^3\f$, with
  /// \f$h\f$ the mean edge length: the same value on a square, and smooth also where the
  /// diagonals are parallel.
  tetrahedron_volume
};

namespace internal {

/// The vertex index of every vertex of a face, in face order.
template <class PolygonMesh, class VertexIndexMap>
std::vector<std::size_t> face_vertex_indices(typename boost::graph_traits<PolygonMesh>::face_descriptor f,
                                             const PolygonMesh& pm, const VertexIndexMap& vim)
{
  std::vector<std::size_t> indices;
  for(auto v : vertices_around_face(halfedge(f, pm), pm)) indices.push_back(std::size_t(get(vim, v)));
  return indices;
}

/// The number of vertices of a face.
template <class PolygonMesh>
std::size_t face_size(typename boost::graph_traits<PolygonMesh>::face_descriptor f, const PolygonMesh& pm)
{
  std::size_t n = 0;
  for(auto h : halfedges_around_face(halfedge(f, pm), pm))
  {
    (void)h;
    ++n;
  }
  return n;
}

/// Whether a face has an edge on the border of the mesh.
template <class PolygonMesh>
bool has_border_edge(typename boost::graph_traits<PolygonMesh>::face_descriptor f, const PolygonMesh& pm)
{
  for(auto h : halfedges_around_face(halfedge(f, pm), pm))
    if(is_border(opposite(h, pm), pm)) return true;
  return false;
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The faces that `Incircle_energy` and `Touching_incircles_energy` ask for incircles.
enum class Incircle_faces
{
  /// Every face: every quad has an incircle, and those of any two neighbouring triangles
  /// or quads touch.
  all,
  /// The faces with no border edge only. The faces at the border of a quad mesh cut out of
  /// a layout are the cells trimmed by the boundary: their shape is the boundary's, not
  /// the grid's, and asking incircles of them pulls the whole mesh off the surface. They
  /// are left to the planarity term.
  inner
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Planarity of the faces of a polygon mesh, paper eq. (7): one residual per quad, the
/// distance between its diagonals over its mean edge length (or the tetrahedron volume,
/// see `Planarity_measure`). A face with \f$n \ge 5\f$ vertices has \f$n - 3\f$ residuals:
/// the distances of its vertices to the plane of three well-spread corners (0, n/3, 2n/3),
/// over the face's mean edge length (estimated as that triangle's perimeter over \f$n\f$);
/// each involves four vertices only, whatever \f$n\f$. Triangles are planar and have no
/// residual.
///
/// The variables are the vertex coordinates: coordinate \f$k\f$ of vertex \f$v\f$ is
/// `x[3 * get(vertex_index_map, v) + k]`. Every residual is invariant under rigid motions
/// and scaling.
///
/// \cgalModels `LeastSquaresEnergy`
class Planarity_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;

  /// \tparam PolygonMesh a model of `FaceListGraph`
  /// \param pm the mesh; only its combinatorics is read
  /// \param measure the residual of a quad
  /// \param np optional `vertex_index_map`
  template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
  explicit Planarity_energy(const PolygonMesh& pm, Planarity_measure measure = Planarity_measure::diagonal_distance,
                            const NamedParameters& np = parameters::default_values())
    : measure_(measure)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np);
    for(auto f : faces(pm))
    {
      const std::vector<std::size_t> v = internal::face_vertex_indices(f, pm, vim);
      if(v.size() == 4)
        quads_.push_back({v[0], v[1], v[2], v[3]});
      else if(v.size() > 4)
      {
        // Reference corners 0, n/3, 2n/3; one residual per other vertex.
        const std::size_t n = v.size(), a = n / 3, b = (2 * n) / 3;
        for(std::size_t k = 1; k < n; ++k)
          if(k != a && k != b)
          {
            polygon_stencils_.push_back({v[0], v[a], v[b], v[k]});
            polygon_sizes_.push_back(int(n));
          }
        ++larger_polygons_;
      }
    }
  }

  /// The planarity measure of the quads.
  Planarity_measure measure() const { return measure_; }
  /// The quads measured.
  std::size_t number_of_quads() const { return quads_.size(); }
  /// The faces of more than four sides measured (distances to their plane fit).
  std::size_t number_of_larger_polygons() const { return larger_polygons_; }

  /// One residual per quad (in face order), then \f$n - 3\f$ per larger polygon.
  std::size_t number_of_residuals() const { return quads_.size() + polygon_stencils_.size(); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    const bool volume = measure_ == Planarity_measure::tetrahedron_volume;
    const Eigen::Index quads = Eigen::Index(quads_.size());
    internal::evaluate_element_residuals<4, 1>(quads_, x, r.head(quads), jacobian,
                                               [volume](std::size_t, const auto& p, auto* out) {
                                                 out[0] = volume ? internal::quad_tetrahedron_volume(p.data())
                                                                 : internal::quad_diagonal_distance(p.data());
                                               });
    if(polygon_stencils_.empty()) return;
    std::vector<Jacobian_triplets::Triplet> polygon_entries;
    Jacobian_triplets polygon_jacobian(polygon_entries, 0);
    internal::evaluate_element_residuals<4, 1>(
      polygon_stencils_, x, r.segment(quads, Eigen::Index(polygon_stencils_.size())),
      jacobian ? &polygon_jacobian : nullptr, [this](std::size_t e, const auto& p, auto* out) {
        out[0] = internal::polygon_vertex_plane_distance(p.data(), polygon_sizes_[e]);
      });
    for(const auto& t : polygon_entries) jacobian->add(quads_.size() + std::size_t(t.row()), std::size_t(t.col()), t.value());
  }

private:
  Planarity_measure measure_;
  std::vector<std::array<std::size_t, 4>> quads_;
  std::vector<std::array<std::size_t, 4>> polygon_stencils_;
  std::vector<int> polygon_sizes_;
  std::size_t larger_polygons_ = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Incircles of the quads, paper eq. (8): one residual per quad, the Pitot defect
/// \f$(l_{01} + l_{23} - l_{12} - l_{30})\f$ over the mean edge length. A convex planar quad
/// has an incircle exactly when it vanishes. Triangles always have an incircle; larger
/// polygons are not asked to have one, nor, with `Incircle_faces::inner`, the quads with
/// a border edge.
///
/// The variables are those of `Planarity_energy`.
///
/// \cgalModels `LeastSquaresEnergy`
class Incircle_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;

  /// \param pm a model of `FaceListGraph`; only its combinatorics is read
  /// \param np optional `vertex_index_map`
  /// \param which the quads that are asked for an incircle
  template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
  explicit Incircle_energy(const PolygonMesh& pm, const NamedParameters& np = parameters::default_values(),
                           Incircle_faces which = Incircle_faces::all)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np);
    for(auto f : faces(pm))
    {
      if(which == Incircle_faces::inner && internal::has_border_edge(f, pm)) continue;
      const std::vector<std::size_t> v = internal::face_vertex_indices(f, pm, vim);
      if(v.size() == 4) quads_.push_back({v[0], v[1], v[2], v[3]});
    }
  }

  /// One residual per quad, in face order.
  std::size_t number_of_residuals() const { return quads_.size(); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    internal::evaluate_element_residuals<4, 1>(quads_, x, r, jacobian, [](std::size_t, const auto& p, auto* out) {
      out[0] = internal::quad_pitot(p.data());
    });
  }

private:
  std::vector<std::array<std::size_t, 4>> quads_;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Touching incircles, paper eq. (9): one residual per interior edge whose two faces are
/// triangles or quads (with `Incircle_faces::inner`, with no border edge). In a tangential
/// polygon the tangent length at a corner of angle \f$\beta\f$ is \f$r\cot(\beta/2)\f$, so
/// the incircle touches edge \f$ij\f$ at the fraction
/// \f$\cot(\beta^i/2)/(\cot(\beta^i/2)+\cot(\beta^j/2))\f$ of it from \f$i\f$; the residual is
/// the distance between the touching points of the two faces, over the mean edge length
/// of the two faces. It vanishes exactly when eq. (9) does, and it stays well scaled where
/// the cotangents are large.
///
/// The variables are those of `Planarity_energy`.
///
/// \cgalModels `LeastSquaresEnergy`
class Touching_incircles_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;

  /// \param pm a model of `FaceListGraph` and `EdgeListGraph`; only its combinatorics is read
  /// \param np optional `vertex_index_map`
  /// \param which the faces whose incircles are asked to touch
  template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
  explicit Touching_incircles_energy(const PolygonMesh& pm, const NamedParameters& np = parameters::default_values(),
                                     Incircle_faces which = Incircle_faces::all)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np);
    for(auto e : edges(pm))
    {
      const auto h = halfedge(e, pm), o = opposite(h, pm);
      if(is_border(h, pm) || is_border(o, pm)) continue;
      const std::size_t left_size = internal::face_size(face(h, pm), pm);
      const std::size_t right_size = internal::face_size(face(o, pm), pm);
      if(left_size > 4 || right_size > 4) continue;
      if(which == Incircle_faces::inner &&
         (internal::has_border_edge(face(h, pm), pm) || internal::has_border_edge(face(o, pm), pm)))
        continue;
      // Left face (a, i, j, b) along h = (i -> j); right face (c, j, i, d) along o.
      const std::size_t i = std::size_t(get(vim, source(h, pm))), j = std::size_t(get(vim, target(h, pm)));
      const std::size_t a = std::size_t(get(vim, source(prev(h, pm), pm)));
      const std::size_t b = std::size_t(get(vim, target(next(h, pm), pm)));
      const std::size_t c = std::size_t(get(vim, source(prev(o, pm), pm)));
      const std::size_t d = std::size_t(get(vim, target(next(o, pm), pm)));
      stencils_.push_back({i, j, a, b, c, d});
      triangles_.push_back({left_size == 3, right_size == 3});
    }
  }

  /// One residual per interior edge between two faces with at most four vertices, in
  /// edge order.
  std::size_t number_of_residuals() const { return stencils_.size(); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    internal::evaluate_element_residuals<6, 1>(stencils_, x, r, jacobian, [this](std::size_t e, const auto& p, auto* out) {
      out[0] = internal::touching_point_distance(p.data(), triangles_[e][0], triangles_[e][1]);
    });
  }

private:
  std::vector<std::array<std::size_t, 6>> stencils_;
  std::vector<std::array<bool, 2>> triangles_;
};
/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Displacement from the initial positions: per vertex, (x - x0) over the mean length of
/// the edges at the vertex, x0 being the positions of the mesh given to the constructor.
/// With `Closeness_energy` it keeps vertices from sliding along the reference surface
/// where nothing asks them to, so that the optimisation moves the mesh as little as the
/// constraints require.
///
/// The variables are those of `Planarity_energy`; residuals 3i, 3i+1, 3i+2 belong to the
/// vertex of index i.
///
/// \cgalModels `LeastSquaresEnergy`
class Displacement_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;

  /// \param pm a model of `VertexListGraph` and `HalfedgeListGraph`: its geometry is x0
  /// \param np optional `vertex_point_map` and `vertex_index_map`
  template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
  explicit Displacement_energy(const PolygonMesh& pm, const NamedParameters& np = parameters::default_values())
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, pm));
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np);
    const std::vector<double> length = internal::local_edge_lengths(pm, vpm, vim, "Displacement_energy");
    initial_.resize(Eigen::Index(3 * length.size()));
    inverse_scale_.resize(length.size());
    for(std::size_t i = 0; i < length.size(); ++i) inverse_scale_[i] = 1.0 / length[i];
    for(auto v : vertices(pm))
    {
      const auto& p = get(vpm, v);
      const Eigen::Index i = Eigen::Index(get(vim, v));
      initial_.segment<3>(3 * i) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    }
  }

  /// Three residuals per vertex.
  std::size_t number_of_residuals() const { return std::size_t(initial_.size()); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    if(jacobian) jacobian->reserve(std::size_t(x.size()));
    for(Eigen::Index k = 0; k < initial_.size(); ++k)
    {
      const double s = inverse_scale_[std::size_t(k / 3)];
      r[k] = s * (x[k] - initial_[k]);
      if(jacobian) jacobian->add(std::size_t(k), std::size_t(k), s);
    }
  }

private:
  Eigen::VectorXd initial_;
  std::vector<double> inverse_scale_;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// An optional fairness term: for every interior vertex of valence 4, the two second
/// differences along the mesh lines through it; for other interior vertices the umbrella
/// operator; for border vertices other than corners (two edges) the second difference
/// along the border. Each residual is
/// (mean of the neighbours concerned − the vertex), per coordinate, over the mean length
/// of the edges at the vertex in the mesh given to the constructor. It is linear in the
/// variables (those of `Planarity_energy`).
///
/// \cgalModels `LeastSquaresEnergy`
class Fairness_energy
{
public:
  /// `Least_squares_energy_tag`: a model of `LeastSquaresEnergy`.
  using Category = Least_squares_energy_tag;

  /// \param pm a model of `FaceListGraph`; its geometry gives the local length scales
  /// \param np optional `vertex_point_map` and `vertex_index_map`
  template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
  explicit Fairness_energy(const PolygonMesh& pm, const NamedParameters& np = parameters::default_values())
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, pm));
    const auto vim = CGAL::get_initialized_vertex_index_map(pm, np);
    const std::vector<double> length = internal::local_edge_lengths(pm, vpm, vim, "Fairness_energy");
    offsets_.push_back(0);
    for(auto v : vertices(pm))
    {
      if(halfedge(v, pm) == boost::graph_traits<PolygonMesh>::null_halfedge()) continue;
      std::vector<typename boost::graph_traits<PolygonMesh>::vertex_descriptor> around;
      for(auto h : halfedges_around_target(halfedge(v, pm), pm)) around.push_back(source(h, pm));
      if(around.size() < 2) continue;
      const double scale = 1.0 / length[std::size_t(get(vim, v))];
      auto add_difference = [&](const std::vector<std::size_t>& neighbours) {
        centres_.push_back(std::size_t(get(vim, v)));
        scales_.push_back(scale);
        neighbours_.insert(neighbours_.end(), neighbours.begin(), neighbours.end());
        offsets_.push_back(neighbours_.size());
      };
      if(is_border(v, pm))
      {
        std::vector<std::size_t> ends;
        for(auto h : halfedges_around_target(halfedge(v, pm), pm))
        {
          if(is_border(h, pm)) ends.push_back(std::size_t(get(vim, source(h, pm))));
          if(is_border(opposite(h, pm), pm)) ends.push_back(std::size_t(get(vim, source(h, pm))));
        }
        if(ends.size() == 2 && around.size() > 2) add_difference(ends); // not at corners
      }
      else if(around.size() == 4)
      {
        add_difference({std::size_t(get(vim, around[0])), std::size_t(get(vim, around[2]))});
        add_difference({std::size_t(get(vim, around[1])), std::size_t(get(vim, around[3]))});
      }
      else
      {
        std::vector<std::size_t> all;
        for(auto u : around) all.push_back(std::size_t(get(vim, u)));
        add_difference(all);
      }
    }
  }

  /// Three residuals (x, y, z) per difference.
  std::size_t number_of_residuals() const { return 3 * centres_.size(); }

  /// The residuals at the variables `x` into `r` (`number_of_residuals()` of them) and,
  /// unless `jacobian` is null, their derivatives into `jacobian`.
  void evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> r, Jacobian_triplets* jacobian) const
  {
    for(std::size_t d = 0; d < centres_.size(); ++d)
    {
      const std::size_t begin = offsets_[d], end = offsets_[d + 1];
      const double w = 1.0 / double(end - begin);
      for(std::size_t k = 0; k < 3; ++k)
      {
        double mean = 0;
        for(std::size_t n = begin; n < end; ++n) mean += x[Eigen::Index(3 * neighbours_[n] + k)];
        r[Eigen::Index(3 * d + k)] = scales_[d] * (w * mean - x[Eigen::Index(3 * centres_[d] + k)]);
        if(jacobian)
        {
          for(std::size_t n = begin; n < end; ++n) jacobian->add(3 * d + k, 3 * neighbours_[n] + k, scales_[d] * w);
          jacobian->add(3 * d + k, 3 * centres_[d] + k, -scales_[d]);
        }
      }
    }
  }

private:
  std::vector<std::size_t> centres_, neighbours_, offsets_;
  std::vector<double> scales_;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_S_ISOTHERMIC_ENERGIES_H
