// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/seamless_system.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Weights of the distortion that the seamless correction minimises. The correction is a
/// map from the input layout to the output one; per triangle its Jacobian splits into a
/// conformal distortion (the anti-conformal part, weight 1), a rotation, and a change of
/// scale. A rotation turns the parameter lines against the curvature lines, i.e. adds to the
/// modulus \f$Q\f$ directly, hence its large weight; a change of scale only changes the size
/// of the quads. (Measured on the analytic quadrics and the roof: rotation weight 1 adds
/// about 0.002 rad to the mean modulus, 100 about 0.0003; beyond that the system gets stiff.)
struct Seamless_layout_parameters
{
  double rotation_weight = 100.0; ///< weight of the rotation of a triangle
  double scale_weight = 0.1;      ///< weight of its change of scale
  /// The cones are put on the combination of admissible half-integer points (four
  /// candidates per cone) of least energy when there are at most this many combinations,
  /// else greedily, the cone nearest to an admissible point first.
  std::size_t max_rounding_combinations = 4096;
  /// At most this many re-solves with larger weights on the triangles the correction folds.
  std::size_t max_unfolding_rounds = 8;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What `make_seamless()` did. Lengths are in grid units (grid lines at integers).
struct Seamless_layout_report
{
  std::size_t seam_edges = 0;   ///< interior edges of the cut graph
  std::size_t transitions = 0;  ///< distinct transition maps (one per chain of the cut graph)
  std::size_t cones = 0;        ///< cones placed on half-integer points
  std::size_t rounded_translations = 0; ///< transitions rounded on their own (not implied by the cones)
  /// Largest seam defect before and after: over every cut edge and both its endpoints, the
  /// distance between the coordinates of one side and the image of the other side under the
  /// nearest map "rotation by a multiple of pi/2, then an integer translation".
  double max_seam_defect_before = 0;
  double max_seam_defect = 0; ///< the seam defect after the correction: round-off
  double max_rotation_defect_before = 0; ///< largest deviation of a transition's rotation from k pi/2 (radians)
  double max_cone_offset = 0;   ///< largest distance of a cone from its half-integer point after the correction
  /// Largest change of direction of a boundary edge (radians): they are kept fixed.
  double max_boundary_direction_change = 0;
  /// false: the boundary rows, nearly dependent, were met only up to the penalty of the
  /// solver, see `max_boundary_direction_change`
  bool boundary_directions_exact = true;
  double max_displacement = 0;  ///< largest move of a corner
  /// Conformal distortion added, the modulus of the Beltrami coefficient
  /// \f$|\mu| = (\sigma_1-\sigma_2)/(\sigma_1+\sigma_2)\f$ of the correction per triangle:
  /// area-weighted mean and max.
  double mean_conformal_distortion = 0;
  double max_conformal_distortion = 0; ///< the largest \f$|\mu|\f$ of a triangle
  double max_rotation = 0;      ///< largest rotation of a triangle by the correction (radians)
  double min_scale = 1; ///< the smallest scale change of a triangle
  double max_scale = 1; ///< the largest scale change of a triangle
  std::size_t flipped_triangles_before = 0; ///< triangles of non-positive area before the correction
  std::size_t flipped_triangles = 0;        ///< the same after
  /// Re-solves with larger weights on folded triangles (see `Seamless_layout_parameters`).
  std::size_t unfolding_rounds = 0;
};

namespace internal {

/// The cut mesh: every vertex split into wedges, the maximal fans of its corners not
/// separated by a cut edge.
template <class TriangleMesh>
struct Cut_mesh_wedges
{
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  std::vector<int> corner_wedge;  // per halfedge index: the wedge of its corner (target), -1 on the border
  std::vector<int> wedge_vertex;
  std::vector<halfedge_descriptor> wedge_corner; // one corner of each wedge

  template <class SeamMap>
  Cut_mesh_wedges(const TriangleMesh& tm, SeamMap seam)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(tm);
    const auto him = CGAL::get_initialized_halfedge_index_map(tm);
    corner_wedge.assign(num_halfedges(tm), -1);
    auto is_cut = [&](halfedge_descriptor h) {
      return get(seam, edge(h, tm)) && !is_border(h, tm) && !is_border(opposite(h, tm), tm);
    };
    for(auto v : vertices(tm))
    {
      if(halfedge(v, tm) == boost::graph_traits<TriangleMesh>::null_halfedge()) continue; // isolated
      // Corners counterclockwise: from h to prev(opposite(h)), crossing edge(h).
      halfedge_descriptor start = boost::graph_traits<TriangleMesh>::null_halfedge();
      for(auto h : CGAL::halfedges_around_target(v, tm))
        if(is_border(h, tm))
        {
          start = prev(opposite(next(h, tm), tm), tm); // the first corner after the border
          break;
        }
      const bool boundary = start != boost::graph_traits<TriangleMesh>::null_halfedge();
      if(!boundary) start = halfedge(v, tm);
      std::vector<halfedge_descriptor> ring;
      for(halfedge_descriptor h = start;;)
      {
        ring.push_back(h);
        const halfedge_descriptor o = opposite(h, tm);
        if(is_border(o, tm)) break;
        h = prev(o, tm);
        if(h == start) break;
        if(ring.size() > num_halfedges(tm)) throw std::invalid_argument("the star of a vertex is not a fan");
      }
      if(!boundary)
        for(std::size_t k = 0; k < ring.size(); ++k)
          if(is_cut(ring[k]))
          {
            std::rotate(ring.begin(), ring.begin() + std::ptrdiff_t(k + 1), ring.end());
            break;
          }
      int wedge = new_wedge(int(get(vim, v)), ring.front());
      for(std::size_t k = 0; k < ring.size(); ++k)
      {
        corner_wedge[get(him, ring[k])] = wedge;
        if(k + 1 < ring.size() && is_cut(ring[k])) wedge = new_wedge(int(get(vim, v)), ring[k + 1]);
      }
    }
  }

  std::size_t number_of_wedges() const { return wedge_vertex.size(); }

private:
  int new_wedge(int vertex, halfedge_descriptor corner)
  {
    wedge_vertex.push_back(vertex);
    wedge_corner.push_back(corner);
    return int(wedge_vertex.size()) - 1;
  }
};

/// Rotation by k pi/2 applied to (x, y).
inline Eigen::Vector2d rotate_quarter_turns(int k, const Eigen::Vector2d& p)
{
  switch(((k % 4) + 4) % 4)
  {
  case 1: return {-p.y(), p.x()};
  case 2: return {-p.x(), -p.y()};
  case 3: return {p.y(), -p.x()};
  default: return p;
  }
}

/// The matrix of the rotation by k pi/2.
inline Eigen::Matrix2d quarter_turn_matrix(int k)
{
  Eigen::Matrix2d R;
  R.col(0) = rotate_quarter_turns(k, Eigen::Vector2d(1, 0));
  R.col(1) = rotate_quarter_turns(k, Eigen::Vector2d(0, 1));
  return R;
}

/// The nearest point c with 2c an integer vector whose coordinates sum to `parity` mod 2.
inline Eigen::Vector2d nearest_half_integer_point(const Eigen::Vector2d& p, int parity)
{
  const Eigen::Vector2d q = 2 * p;
  Eigen::Vector2d r(std::round(q.x()), std::round(q.y()));
  if(((long long)(r.x() + r.y()) % 2 + 2) % 2 != parity)
  {
    // Move the coordinate that was closer to the other choice.
    const double dx = q.x() - r.x(), dy = q.y() - r.y();
    if(std::abs(dx) >= std::abs(dy)) r.x() += dx >= 0 ? 1 : -1;
    else r.y() += dy >= 0 ? 1 : -1;
  }
  return 0.5 * r;
}

/// One crossing of the cut at a vertex: the wedge on the second side is the image of the one
/// on the first side under the transition of `chain`.
struct Seam_crossing
{
  int chain, first, second;
};

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Makes a layout with cones seamless on the integer grid (the paper's "rectification"):
/// across every cut edge the texture coordinates of the two sides then differ by a rotation
/// by a multiple of \f$\pi/2\f$ (\f$\pi\f$ for the cones of a curvature line field) and an
/// integer translation, so the integer grid lines continue across the cut and the quad
/// mesh closes up. Every cone of odd curvature then sits on a half-integer point, chosen for
/// clean faces: a \f$+\pi\f$ cone at the midpoint of a grid edge (\f$2c\f$ of odd coordinate
/// sum), where the quad mesh gets a triangle; a \f$-\pi\f$ cone at a cell centre or a grid vertex
/// (\f$2c\f$ of even sum), a hexagon or a valence-6 vertex.
///
/// Method. The unknowns are the coordinates of the wedges of the cut mesh (the fans of
/// corners between cut edges) and one translation per chain of the cut graph; the energy is
/// the distortion of the correction relative to the input triangles
/// (`Seamless_layout_parameters`), a sparse quadratic form. The transitions, with the
/// rotations of the input rounded to multiples of \f$\pi/2\f$, are substituted: around every
/// vertex each wedge is the image of the vertex's first wedge under the transitions crossed,
/// so the remaining unknowns are one point per vertex and the translations (one point stays
/// fixed: the gauge). What stays linear is few rows: the crossings that close up around
/// cones and branchings of the cut graph, and every boundary edge kept at the direction it
/// has in the input (for a `Quasiisothermic_parameterization`, its \f$\alpha\f$). These are
/// solved by the method of multipliers on one sparse Cholesky factorisation of
/// \f$H + \rho C^T C\f$ (CHOLMOD's supernodal one, ordered by nested dissection, when
/// available), each step refining against the exact system, to round-off in both the
/// stationarity and the rows; dependent rows (a straight boundary between two cut ends) need
/// no special case. Fixing a set of unknowns to integer values then costs a small dense
/// Schur complement from the responses of the system to them, the cones' computed in the
/// same block solve as the minimiser, and a free translation of the whole layout is solved
/// with it: the cones go to the combination of admissible points (the four nearest to each)
/// of least added energy, or greedily when there are too many combinations; then the
/// translations the cones do not determine are rounded the same way. The transitions hold
/// exactly by construction: the seam defect is round-off.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` (triangles)
/// \tparam HalfedgeUVMap a read-write property map from halfedges to a 2D point type
///         constructible from two `double`: the corner of `target(h)` in `face(h)`, in grid
///         units; the corners of one wedge must agree
/// \tparam EdgeSeamMap a readable property map from edges to `bool`: the cut graph
///
/// \param tm the mesh
/// \param uv the layout, corrected in place
/// \param seam the cut graph (`true` on its edges)
/// \param cones the cones of the layout (interior vertices on the cut graph)
/// \param parameters the weights of the distortion
///
/// \throws std::invalid_argument when the corner coordinates do not match the cut graph, a
///         cone is not on it, or a transition is not a rotation by a multiple of pi/2;
///         std::runtime_error when the system cannot be solved or the rounded integer
///         constraints are inconsistent (the grid would stay discontinuous across the cut)
template <class TriangleMesh, class HalfedgeUVMap, class EdgeSeamMap>
Seamless_layout_report
make_seamless(const TriangleMesh& tm, HalfedgeUVMap uv, EdgeSeamMap seam,
              const std::vector<Cone<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>& cones,
              const Seamless_layout_parameters& parameters = Seamless_layout_parameters())
{
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using Point_2 = typename boost::property_traits<HalfedgeUVMap>::value_type;
  using Vec = Eigen::Vector2d;
  const double pi = internal::pi;
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);
  const auto him = CGAL::get_initialized_halfedge_index_map(tm);

  Seamless_layout_report report;
  const internal::Cut_mesh_wedges<TriangleMesh> cut(tm, seam);
  const std::size_t nw = cut.number_of_wedges();
  auto corner_uv = [&](halfedge_descriptor h) {
    const auto& p = get(uv, h);
    return Vec(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
  };
  auto wedge_of = [&](halfedge_descriptor h) { return cut.corner_wedge[get(him, h)]; };

  // Input coordinates per wedge; its corners must agree.
  std::vector<Vec> old(nw, Vec::Zero());
  double extent = 0;
  for(std::size_t w = 0; w < nw; ++w) old[w] = corner_uv(cut.wedge_corner[w]);
  for(std::size_t w = 0; w < nw; ++w) extent = std::max(extent, old[w].lpNorm<Eigen::Infinity>());
  const double agreement = 1e-7 * std::max(1.0, extent);
  for(auto h : halfedges(tm))
  {
    if(is_border(h, tm)) continue;
    const double difference = (corner_uv(h) - old[wedge_of(h)]).norm();
    if(!(difference <= agreement))
      throw std::invalid_argument("the texture coordinates of vertex " + std::to_string(get(vim, target(h, tm))) +
                                  " differ by " + std::to_string(difference) +
                                  " between faces that no cut edge separates");
  }

  // Cones by vertex index.
  std::map<int, int> cone_curvature;
  for(const auto& c : cones) cone_curvature[int(get(vim, c.vertex))] = c.curvature_over_pi;

  // Cut edges with their wedges: side 1 is face(h), side 2 face(opposite(h)).
  struct Cut_edge
  {
    int a, b;               // vertex indices: source, target of h
    int first_a, first_b;   // wedges on side 1
    int second_a, second_b; // wedges on side 2
    int quarter_turns = 0;
    int chain = -1;
  };
  std::vector<Cut_edge> cut_edges;
  std::vector<std::vector<int>> cut_edges_at(num_vertices(tm));
  for(auto e : edges(tm))
  {
    const halfedge_descriptor h = halfedge(e, tm), o = opposite(h, tm);
    if(!get(seam, e) || is_border(h, tm) || is_border(o, tm)) continue;
    Cut_edge c;
    c.a = int(get(vim, source(h, tm)));
    c.b = int(get(vim, target(h, tm)));
    c.first_b = wedge_of(h);
    c.first_a = wedge_of(prev(h, tm));
    c.second_a = wedge_of(o);
    c.second_b = wedge_of(prev(o, tm));
    cut_edges_at[c.a].push_back(int(cut_edges.size()));
    cut_edges_at[c.b].push_back(int(cut_edges.size()));
    cut_edges.push_back(c);
  }
  report.seam_edges = cut_edges.size();

  // Rotation of every transition from the edge vectors.
  for(Cut_edge& c : cut_edges)
  {
    const Vec d1 = old[c.first_b] - old[c.first_a], d2 = old[c.second_b] - old[c.second_a];
    const double angle = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));
    c.quarter_turns = int(std::lround(angle / (pi / 2)));
    report.max_rotation_defect_before =
      std::max(report.max_rotation_defect_before, std::abs(angle - c.quarter_turns * pi / 2));
    c.quarter_turns = ((c.quarter_turns % 4) + 4) % 4;
  }
  if(report.max_rotation_defect_before > 0.1)
    throw std::invalid_argument("a transition across the cut is not a rotation by a multiple of pi/2 (off by " +
                                std::to_string(report.max_rotation_defect_before) + " rad): the layout has a cone whose "
                                "curvature is not a multiple of pi/2");

  // Chains: cut edges through interior non-cone vertices where the cut does not branch share
  // their transition; orient them so that side 1 and side 2 agree along the chain.
  std::vector<char> on_border(num_vertices(tm), 0);
  for(auto h : halfedges(tm))
    if(is_border(h, tm)) on_border[get(vim, target(h, tm))] = 1;
  auto passes_through = [&](int v) {
    return !on_border[v] && cut_edges_at[v].size() == 2 && cone_curvature.count(v) == 0;
  };
  int chains = 0;
  for(std::size_t start = 0; start < cut_edges.size(); ++start)
  {
    if(cut_edges[start].chain >= 0) continue;
    const int chain = chains++;
    cut_edges[start].chain = chain;
    std::vector<int> stack{int(start)};
    while(!stack.empty())
    {
      const Cut_edge c = cut_edges[stack.back()];
      stack.pop_back();
      for(int v : {c.a, c.b})
      {
        if(!passes_through(v)) continue;
        for(int other : cut_edges_at[v])
        {
          Cut_edge& d = cut_edges[other];
          if(d.chain >= 0) continue;
          const int c_first = v == c.a ? c.first_a : c.first_b;
          const int d_first = v == d.a ? d.first_a : d.first_b;
          if(c_first != d_first)
          {
            std::swap(d.first_a, d.second_a);
            std::swap(d.first_b, d.second_b);
            d.quarter_turns = (4 - d.quarter_turns) % 4;
          }
          if(d.quarter_turns != c.quarter_turns)
            throw std::invalid_argument("the rotation across the cut changes at vertex " + std::to_string(v) +
                                        ", which is no cone");
          d.chain = chain;
          stack.push_back(other);
        }
      }
    }
  }
  report.transitions = std::size_t(chains);
  std::vector<int> chain_turns(std::size_t(chains), 0);
  for(const Cut_edge& c : cut_edges) chain_turns[c.chain] = c.quarter_turns;

  // One equation per (chain, first wedge, second wedge).
  std::vector<internal::Seam_crossing> crossings;
  {
    std::map<std::array<int, 3>, int> seen;
    for(const Cut_edge& c : cut_edges)
      for(const auto& pair : {std::make_pair(c.first_a, c.second_a), std::make_pair(c.first_b, c.second_b)})
        if(seen.emplace(std::array<int, 3>{c.chain, pair.first, pair.second}, 1).second)
          crossings.push_back({c.chain, pair.first, pair.second});
  }

  // The seam defect of a set of wedge coordinates.
  auto seam_defect = [&](const std::vector<Vec>& x) {
    double worst = 0;
    for(const Cut_edge& c : cut_edges)
    {
      const Vec ta = x[c.second_a] - internal::rotate_quarter_turns(c.quarter_turns, x[c.first_a]);
      const Vec tb = x[c.second_b] - internal::rotate_quarter_turns(c.quarter_turns, x[c.first_b]);
      const Vec mean = 0.5 * (ta + tb);
      const Vec t(std::round(mean.x()), std::round(mean.y()));
      worst = std::max({worst, (ta - t).norm(), (tb - t).norm()});
    }
    return worst;
  };
  report.max_seam_defect_before = seam_defect(old);

  // Faces: corner wedges and the input triangles.
  struct Face_data
  {
    std::array<int, 3> wedge;
    std::array<Vec, 3> gradient; // of the barycentric coordinates, in input coordinates
    double area;
  };
  std::vector<Face_data> face_data;
  face_data.reserve(num_faces(tm));
  for(auto f : faces(tm))
  {
    Face_data d;
    const halfedge_descriptor h0 = halfedge(f, tm), h1 = next(h0, tm), h2 = next(h1, tm);
    d.wedge = {wedge_of(h0), wedge_of(h1), wedge_of(h2)};
    const Vec p0 = old[d.wedge[0]], p1 = old[d.wedge[1]], p2 = old[d.wedge[2]];
    const double twice_area = (p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x();
    d.area = 0.5 * twice_area;
    if(!(d.area > 0)) ++report.flipped_triangles_before;
    if(twice_area == 0) throw std::invalid_argument("the layout has a triangle of zero area");
    // Gradient of the barycentric coordinate of corner k: perpendicular of the opposite side.
    for(int k = 0; k < 3; ++k)
    {
      const Vec& a = old[d.wedge[(k + 1) % 3]];
      const Vec& b = old[d.wedge[(k + 2) % 3]];
      d.gradient[k] = Vec(a.y() - b.y(), b.x() - a.x()) / twice_area;
    }
    face_data.push_back(d);
  }

  if(cut_edges.empty() && cone_curvature.empty())
  {
    report.flipped_triangles = report.flipped_triangles_before;
    return report; // already seamless: nothing to move
  }

  // Reduced unknowns, in blocks of two coordinates: the transitions and the gauge are
  // substituted. Around every vertex a walk over its crossings expresses each wedge by the
  // first wedge of the vertex and the translations of the crossings walked (one wedge stays
  // where it is: the gauge). A translation first met where the crossings around a
  // vertex close up (at a cone or a branching of the cut graph) is defined by that crossing;
  // a crossing that closes up with its translation known already stays a linear row.
  // The gauge is a vertex off the cut graph: a cone held there could reach its half-integer
  // point only by the free translation of the whole layout, which the other cones need too.
  std::size_t gauge = 0;
  for(std::size_t w = 0; w < nw; ++w)
    if(cut_edges_at[cut.wedge_vertex[w]].empty() && cone_curvature.count(cut.wedge_vertex[w]) == 0)
    {
      gauge = w;
      break;
    }
  std::vector<internal::Affine_point> wedge_point(nw);
  std::vector<internal::Affine_point> translation_point(static_cast<std::size_t>(chains));
  int blocks = 0;
  std::vector<std::vector<std::pair<int, double>>> rows; // constraints C z = row_value
  std::vector<double> row_value;
  // The row `coefficient^T p = 0` of an affine point p; false when it has no unknowns left
  // and does not hold.
  auto add_row = [&](const internal::Affine_point& p, const Vec& coefficient) {
    std::vector<std::pair<int, double>> row;
    for(const auto& [block, matrix] : p.terms)
    {
      const Eigen::RowVector2d c = coefficient.transpose() * matrix;
      for(int i = 0; i < 2; ++i)
        if(c[i] != 0) row.emplace_back(2 * block + i, c[i]);
    }
    const double value = -coefficient.dot(p.constant);
    if(row.empty()) return std::abs(value) <= 1e-9 * std::max(1.0, extent);
    rows.push_back(std::move(row));
    row_value.push_back(value);
    return true;
  };
  {
    std::vector<char> known(nw, 0), translation_known(static_cast<std::size_t>(chains), 0);
    auto translation = [&](int chain) -> const internal::Affine_point& {
      if(!translation_known[chain])
      {
        translation_point[chain] = internal::Affine_point::variable(blocks++);
        translation_known[chain] = 1;
      }
      return translation_point[chain];
    };
    // The crossings by vertex: the wedges of a vertex are consecutive.
    std::vector<int> order(crossings.size());
    for(std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::sort(order.begin(), order.end(), [&](int i, int j) { return crossings[i].first < crossings[j].first; });
    std::size_t next_crossing = 0;
    std::vector<int> pending;
    for(std::size_t begin = 0, end = 0; begin < nw; begin = end)
    {
      while(end < nw && cut.wedge_vertex[end] == cut.wedge_vertex[begin]) ++end;
      pending.clear();
      while(next_crossing < order.size() && std::size_t(crossings[order[next_crossing]].first) < end)
        pending.push_back(order[next_crossing++]);
      wedge_point[begin] =
        begin == gauge ? internal::Affine_point::fixed(old[gauge]) : internal::Affine_point::variable(blocks++);
      known[begin] = 1;
      while(!pending.empty())
      {
        bool progress = false;
        for(std::size_t i = 0; i < pending.size();)
        {
          const internal::Seam_crossing& s = crossings[pending[i]];
          const Eigen::Matrix2d R = internal::quarter_turn_matrix(chain_turns[s.chain]);
          if(known[s.first] && known[s.second])
          {
            // second - R first - t = 0 closes up.
            internal::Affine_point closing = wedge_point[s.second];
            closing.add(-R, wedge_point[s.first]);
            if(!translation_known[s.chain])
            {
              translation_point[s.chain] = closing;
              translation_known[s.chain] = 1;
            }
            else
            {
              closing.add(-Eigen::Matrix2d::Identity(), translation_point[s.chain]);
              if(!add_row(closing, Vec(1, 0)) || !add_row(closing, Vec(0, 1)))
                throw std::runtime_error("the seamless correction cannot be solved: its constraints are inconsistent");
            }
          }
          else if(known[s.first])
          {
            internal::Affine_point p = translation(s.chain);
            wedge_point[s.second] = p.add(R, wedge_point[s.first]);
            known[s.second] = 1;
          }
          else if(known[s.second])
          {
            internal::Affine_point p;
            p.add(R.transpose(), wedge_point[s.second]).add(-R.transpose(), translation(s.chain));
            wedge_point[s.first] = p;
            known[s.first] = 1;
          }
          else
          {
            ++i;
            continue;
          }
          pending[i] = pending.back();
          pending.pop_back();
          progress = true;
        }
        if(!progress)
        {
          // A wedge that the crossings do not link to the first one: unknowns of its own.
          wedge_point[crossings[pending.front()].first] = internal::Affine_point::variable(blocks++);
          known[crossings[pending.front()].first] = 1;
        }
      }
      for(std::size_t w = begin; w < end; ++w)
        if(!known[w])
        {
          wedge_point[w] = internal::Affine_point::variable(blocks++);
          known[w] = 1;
        }
    }
  }

  // Boundary edges keep their directions: cross(to - from, direction) = 0.
  struct Boundary_edge
  {
    int from, to;
    Vec direction;
  };
  std::vector<Boundary_edge> boundary_edges;
  for(auto h : halfedges(tm))
  {
    if(is_border(h, tm) || !is_border(opposite(h, tm), tm)) continue;
    Boundary_edge b{wedge_of(prev(h, tm)), wedge_of(h), Vec::Zero()};
    b.direction = (old[b.to] - old[b.from]).normalized();
    boundary_edges.push_back(b);
    internal::Affine_point difference = wedge_point[b.to];
    difference.add(-Eigen::Matrix2d::Identity(), wedge_point[b.from]);
    if(!add_row(difference, Vec(b.direction.y(), -b.direction.x())))
      throw std::runtime_error("the seamless correction cannot be solved: its constraints are inconsistent");
  }

  // The blocks of a set of wedges, and the affine map from them to the wedge coordinates.
  std::vector<int> local_blocks;
  Eigen::MatrixXd local_map, local_matrix;
  Eigen::VectorXd local_constant, local_force;
  auto gather = [&](const int* wedges, int count) {
    local_blocks.clear();
    for(int k = 0; k < count; ++k)
      for(const auto& term : wedge_point[std::size_t(wedges[k])].terms)
        if(std::find(local_blocks.begin(), local_blocks.end(), term.first) == local_blocks.end())
          local_blocks.push_back(term.first);
  };
  internal::Constrained_quadratic_solver system(
    blocks,
    [&](auto couple) {
      for(const Face_data& d : face_data)
      {
        gather(d.wedge.data(), 3);
        for(std::size_t i = 0; i < local_blocks.size(); ++i)
          for(std::size_t j = 0; j <= i; ++j) couple(local_blocks[i], local_blocks[j]);
      }
    },
    rows);
  rows = std::vector<std::vector<std::pair<int, double>>>(); // release
  const Eigen::Index unknowns = system.size();
  // Adds the energy 1/2 x^T H x - r^T x of the coordinates x of `count` wedges.
  Eigen::VectorXd force(unknowns);
  auto add_energy = [&](const int* wedges, int count, const Eigen::MatrixXd& H, const Eigen::VectorXd& r) {
    // Most wedges are unknowns of their own: then the energy goes in as it is.
    int direct[3];
    bool plain = true;
    for(int k = 0; k < count && plain; ++k)
    {
      const internal::Affine_point& p = wedge_point[std::size_t(wedges[k])];
      plain = p.terms.size() == 1 && p.constant.isZero(0) && p.terms.front().second.isIdentity(0);
      direct[k] = plain ? p.terms.front().first : -1;
      for(int l = 0; l < k && plain; ++l) plain = direct[l] != direct[k];
    }
    if(plain)
    {
      for(int i = 0; i < 2 * count; ++i)
      {
        const int gi = 2 * direct[i / 2] + i % 2;
        force[gi] += r[i];
        for(int j = 0; j < 2 * count; ++j)
        {
          const int gj = 2 * direct[j / 2] + j % 2;
          if(gi >= gj) system.add(gi, gj, H(i, j));
        }
      }
      return;
    }
    gather(wedges, count);
    const Eigen::Index m = 2 * Eigen::Index(local_blocks.size());
    local_map.setZero(2 * count, m);
    local_constant.resize(2 * count);
    for(int k = 0; k < count; ++k)
    {
      const internal::Affine_point& p = wedge_point[std::size_t(wedges[k])];
      local_constant.segment<2>(2 * k) = p.constant;
      for(const auto& [block, matrix] : p.terms)
      {
        const Eigen::Index b = Eigen::Index(std::find(local_blocks.begin(), local_blocks.end(), block) - local_blocks.begin());
        local_map.block<2, 2>(2 * k, 2 * b) = matrix;
      }
    }
    local_matrix.noalias() = local_map.transpose() * H * local_map;
    local_force.noalias() = local_map.transpose() * (r - H * local_constant);
    for(Eigen::Index i = 0; i < m; ++i)
    {
      const int gi = 2 * local_blocks[std::size_t(i / 2)] + int(i % 2);
      force[gi] += local_force[i];
      for(Eigen::Index j = 0; j < m; ++j)
      {
        const int gj = 2 * local_blocks[std::size_t(j / 2)] + int(j % 2);
        if(gi >= gj) system.add(gi, gj, local_matrix(i, j));
      }
    }
  };

  // The integer targets, each a pair of linear functions of the unknowns: a cone's wedge on
  // a half-integer point, a translation on an integer vector. A translation of the whole
  // layout by g costs nothing and moves a cone by g and a translation of rotation R by
  // (I - R) g: it is solved for with the fixed values.
  struct Target
  {
    int component;  // the first of two consecutive target components
    int wedge;      // of a cone; -1 for a translation
    int parity;     // cone: the parity of 2c; -1: a translation
    Eigen::Matrix2d gamma;
  };
  std::vector<Target> cone_targets, translation_targets;
  std::vector<const internal::Affine_point*> component_point; // per pair of components
  {
    std::vector<int> first_wedge(num_vertices(tm), -1);
    for(std::size_t w = nw; w-- > 0;) first_wedge[cut.wedge_vertex[w]] = int(w);
    for(const auto& [v, k] : cone_curvature)
    {
      if(on_border[v]) throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is on the boundary");
      if(cut_edges_at[v].empty())
        throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is not on the cut graph");
      if(k % 2 == 0) continue; // a multiple of 2 pi: the transitions around it are translations
      // +pi: an edge midpoint; -pi: a cell centre or a grid vertex.
      cone_targets.push_back({int(2 * component_point.size()), first_wedge[v], k > 0 ? 1 : 0, Eigen::Matrix2d::Identity()});
      component_point.push_back(&wedge_point[std::size_t(first_wedge[v])]);
    }
    for(int c = 0; c < chains; ++c)
    {
      translation_targets.push_back({int(2 * component_point.size()), -1, -1,
                                     Eigen::Matrix2d::Identity() - internal::quarter_turn_matrix(chain_turns[c])});
      component_point.push_back(&translation_point[std::size_t(c)]);
    }
  }
  const Eigen::Index components = 2 * Eigen::Index(component_point.size());
  auto component_value = [&](Eigen::Index i, const Eigen::VectorXd& z) {
    return component_point[std::size_t(i / 2)]->value(z)[i % 2];
  };
  auto component_linear = [&](Eigen::Index i, const Eigen::VectorXd& z) {
    return component_point[std::size_t(i / 2)]->linear(z)[i % 2];
  };
  auto component_force = [&](Eigen::Index i, Eigen::Ref<Eigen::VectorXd> f) {
    f.setZero();
    for(const auto& [block, matrix] : component_point[std::size_t(i / 2)]->terms)
      f.segment<2>(2 * Eigen::Index(block)) = matrix.row(i % 2).transpose();
  };

  // Energy: per face, area * (|anti|^2 + w_r rot^2 + w_s (scale - 1)^2), with the Jacobian
  // J = sum_k w_k grad_k^T; anti = ((a-d)/2, (b+c)/2), rot = (c-b)/2, scale = (a+d)/2.
  // The correction minimises a quadratic distortion, which does not prevent folds: where it
  // folds triangles that are unfolded in the input (typically the small triangles around a
  // -pi cone, whose layout scale goes to zero at the cone, when the cone moves to its
  // half-integer point), the weights of those triangles and of their neighbours grow
  // tenfold and the correction is solved again.
  std::vector<double> face_weight(face_data.size(), 1.0);
  std::vector<Vec> corrected;
  for(std::size_t round = 0;; ++round)
  {
    report.cones = cone_targets.size();
    report.rounded_translations = 0;
    system.clear();
    force.setZero();
    Eigen::MatrixXd H(6, 6);
    Eigen::VectorXd r(6);
    double diagonal_scale = 0;
    {
      const double weights[4] = {1.0, 1.0, parameters.rotation_weight, parameters.scale_weight};
      const double targets[4] = {0, 0, 0, 1};
      for(std::size_t f = 0; f < face_data.size(); ++f)
      {
        const Face_data& d = face_data[f];
        const double A = std::abs(d.area) * face_weight[f];
        // Coefficients of the four forms on the six coordinates (u0, v0, u1, v1, u2, v2).
        double L[4][6];
        for(int k = 0; k < 3; ++k)
        {
          const double gx = d.gradient[k].x(), gy = d.gradient[k].y();
          // a = sum u_k gx, b = sum u_k gy, c = sum v_k gx, d = sum v_k gy
          L[0][2 * k] = 0.5 * gx;  L[0][2 * k + 1] = -0.5 * gy; // (a - d)/2
          L[1][2 * k] = 0.5 * gy;  L[1][2 * k + 1] = 0.5 * gx;  // (b + c)/2
          L[2][2 * k] = -0.5 * gy; L[2][2 * k + 1] = 0.5 * gx;  // (c - b)/2
          L[3][2 * k] = 0.5 * gx;  L[3][2 * k + 1] = 0.5 * gy;  // (a + d)/2
        }
        H.setZero();
        r.setZero();
        for(int q = 0; q < 4; ++q)
          for(int i = 0; i < 6; ++i)
          {
            r[i] += 2 * A * weights[q] * targets[q] * L[q][i];
            for(int j = 0; j < 6; ++j) H(i, j) += 2 * A * weights[q] * L[q][i] * L[q][j];
          }
        diagonal_scale = std::max(diagonal_scale, H.diagonal().cwiseAbs().maxCoeff());
        add_energy(d.wedge.data(), 3, H, r);
      }
    }
    // The energy does not see translations; the gauge fixes them, and a tiny pull towards
    // the input keeps the system regular should the cut disconnect the mesh.
    if(!(diagonal_scale > 0)) diagonal_scale = 1;
    const Eigen::MatrixXd pull = 1e-12 * diagonal_scale * Eigen::MatrixXd::Identity(2, 2);
    for(std::size_t w = 0; w < nw; ++w)
    {
      const int wedge = int(w);
      add_energy(&wedge, 1, pull, pull * old[w]);
    }

    // The minimiser and the responses to the cone coordinates, in one block.
    if(!system.factorize(1e4)) throw std::runtime_error("the seamless correction cannot be solved");
    const Eigen::Index cone_columns = 2 * Eigen::Index(cone_targets.size());
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(unknowns, 1 + cone_columns);
    Eigen::MatrixXd values = Eigen::MatrixXd::Zero(system.number_of_constraints(), 1 + cone_columns);
    right.col(0) = force;
    values.col(0) = Eigen::Map<const Eigen::VectorXd>(row_value.data(), Eigen::Index(row_value.size()));
    for(Eigen::Index i = 0; i < cone_columns; ++i) component_force(cone_targets[std::size_t(i / 2)].component + i % 2, right.col(1 + i));
    double residual = 0;
    Eigen::MatrixXd solution = system.solve(right, values, residual);
    right = Eigen::MatrixXd();
    values = Eigen::MatrixXd();
    // Not down to round-off: the boundary rows are nearly dependent, and kept by the penalty.
    report.boundary_directions_exact = residual <= 1e-10;
    const Eigen::VectorXd base = solution.col(0);
    Eigen::VectorXd base_value(components);
    for(Eigen::Index i = 0; i < components; ++i) base_value[i] = component_value(i, base);

    // Fixing target components G z = tau - Gamma g: the solution is z0 - Y S^{-1} h with
    // Y = K^{-1} G^T, S = G Y, h = G z0 - tau + Gamma g (K the constrained system), and the
    // energy grows by h^T S^{-1} h / 2, which g minimises.
    struct Response
    {
      Eigen::VectorXd y;  // K^{-1} applied to the target component
      Eigen::VectorXd at; // its values at all target components
    };
    std::map<Eigen::Index, Response> response;
    auto store = [&](Eigen::Index component, Eigen::VectorXd y) {
      Response x;
      x.at.resize(components);
      for(Eigen::Index i = 0; i < components; ++i) x.at[i] = component_linear(i, y);
      x.y = std::move(y);
      response.emplace(component, std::move(x));
    };
    for(Eigen::Index i = 0; i < cone_columns; ++i)
      store(cone_targets[std::size_t(i / 2)].component + i % 2, solution.col(1 + i));
    solution = Eigen::MatrixXd();
    auto response_of = [&](Eigen::Index component) -> const Response& {
      auto it = response.find(component);
      if(it == response.end())
      {
        Eigen::MatrixXd f(unknowns, 1);
        component_force(component, f.col(0));
        double response_residual = 0;
        const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(system.number_of_constraints(), 1);
        store(component, system.solve(f, zero, response_residual).col(0));
        it = response.find(component);
      }
      return it->second;
    };
    // The fixed targets and, once solved, the multipliers and the translation.
    struct Fixed
    {
      std::vector<const Target*> targets;
      std::vector<Vec> values;
      Eigen::VectorXd multipliers;
      Vec shift = Vec::Zero();
    };
    auto components_of = [](const std::vector<const Target*>& targets) {
      std::vector<Eigen::Index> c;
      for(const Target* t : targets)
      {
        c.push_back(t->component);
        c.push_back(t->component + 1);
      }
      return c;
    };
    // The Schur complement of the fixed components c: the responses to them, at them.
    auto schur_complement = [&](const std::vector<Eigen::Index>& c) {
      const Eigen::Index m = Eigen::Index(c.size());
      Eigen::MatrixXd S(m, m);
      for(Eigen::Index j = 0; j < m; ++j)
      {
        const Response& y = response_of(c[std::size_t(j)]);
        for(Eigen::Index i = 0; i < m; ++i) S(i, j) = y.at[c[std::size_t(i)]];
      }
      return S;
    };
    // The energy increase and the solution of a set of fixed targets.
    auto settle = [&](Fixed& f) {
      const std::vector<Eigen::Index> c = components_of(f.targets);
      const Eigen::Index m = Eigen::Index(c.size());
      const Eigen::MatrixXd S = schur_complement(c);
      Eigen::MatrixXd Gamma(m, 2);
      Eigen::VectorXd h0(m);
      for(std::size_t k = 0; k < f.targets.size(); ++k)
      {
        Gamma.block<2, 2>(Eigen::Index(2 * k), 0) = f.targets[k]->gamma;
        h0.segment<2>(Eigen::Index(2 * k)) = Vec(base_value[c[2 * k]], base_value[c[2 * k + 1]]) - f.values[k];
      }
      const Eigen::MatrixXd S_inverse = S.completeOrthogonalDecomposition().pseudoInverse();
      const Eigen::Matrix2d normal = Gamma.transpose() * S_inverse * Gamma;
      f.shift = -normal.completeOrthogonalDecomposition().solve(Gamma.transpose() * S_inverse * h0);
      const Eigen::VectorXd h = h0 + Gamma * f.shift;
      f.multipliers = S_inverse * h;
      return 0.5 * h.dot(f.multipliers);
    };
    auto value_of = [&](const Fixed& f, Eigen::Index component) {
      double v = base_value[component];
      const std::vector<Eigen::Index> c = components_of(f.targets);
      for(std::size_t j = 0; j < c.size(); ++j) v -= response_of(c[j]).at[component] * f.multipliers[Eigen::Index(j)];
      return v;
    };
    auto target_value = [&](const Fixed& f, const Target& t) -> Vec {
      return Vec(value_of(f, t.component), value_of(f, t.component + 1)) + t.gamma * f.shift;
    };
    // The cones on half-integer points: the combination of least energy among the admissible
    // points nearest to every cone when there are not too many, else greedily, the cone
    // nearest to an admissible point first.
    Fixed fixed;
    const std::size_t nc = cone_targets.size();
    constexpr std::size_t candidates_per_cone = 4;
    std::size_t combinations = nc > 0 ? 1 : 0;
    for(std::size_t i = 0; i < nc && combinations <= parameters.max_rounding_combinations; ++i)
      combinations *= candidates_per_cone;
    if(nc > 0 && combinations <= parameters.max_rounding_combinations)
    {
      std::vector<std::vector<Vec>> candidates(nc);
      for(std::size_t i = 0; i < nc; ++i)
      {
        const Vec p(base_value[cone_targets[i].component], base_value[cone_targets[i].component + 1]);
        std::vector<Vec> points;
        for(int dx = -3; dx <= 3; ++dx)
          for(int dy = -3; dy <= 3; ++dy)
          {
            const double a = std::round(2 * p.x()) + dx, b2 = std::round(2 * p.y()) + dy;
            if((((long long)(a + b2)) % 2 + 2) % 2 == cone_targets[i].parity) points.push_back(0.5 * Vec(a, b2));
          }
        std::sort(points.begin(), points.end(), [&](const Vec& u, const Vec& w) { return (u - p).norm() < (w - p).norm(); });
        points.resize(candidates_per_cone);
        candidates[i] = points;
      }
      // The energy of every combination, from one pseudo-inverse.
      Fixed all;
      for(const Target& t : cone_targets)
      {
        all.targets.push_back(&t);
        all.values.push_back(Vec::Zero());
      }
      settle(all); // computes the responses
      const std::vector<Eigen::Index> c = components_of(all.targets);
      const Eigen::Index m = Eigen::Index(c.size());
      const Eigen::MatrixXd S = schur_complement(c);
      Eigen::MatrixXd Gamma(m, 2);
      Eigen::VectorXd current(m);
      for(Eigen::Index j = 0; j < m; ++j) current[j] = base_value[c[std::size_t(j)]];
      for(std::size_t k = 0; k < nc; ++k) Gamma.block<2, 2>(Eigen::Index(2 * k), 0) = cone_targets[k].gamma;
      const Eigen::MatrixXd S_inverse = S.completeOrthogonalDecomposition().pseudoInverse();
      const Eigen::Matrix2d normal = Gamma.transpose() * S_inverse * Gamma;
      const auto normal_solver = normal.completeOrthogonalDecomposition();
      // Combinations of equal energy (with a single cone, the free translation makes every
      // candidate cost the same) are decided by the least squared distance of the cones to
      // their points, not by round-off: the choice does not depend on the scale of the mesh.
      std::vector<std::size_t> best_choice(nc, 0);
      double best_energy = std::numeric_limits<double>::infinity(), best_distance = best_energy;
      Eigen::VectorXd h(m);
      for(std::size_t combination = 0; combination < combinations; ++combination)
      {
        std::size_t code = combination;
        std::vector<std::size_t> choice(nc);
        for(std::size_t i = 0; i < nc; ++i)
        {
          choice[i] = code % candidates_per_cone;
          code /= candidates_per_cone;
          h.segment<2>(Eigen::Index(2 * i)) = current.segment<2>(Eigen::Index(2 * i)) - candidates[i][choice[i]];
        }
        double distance = 0;
        for(std::size_t i = 0; i < nc; ++i) distance += h.segment<2>(Eigen::Index(2 * i)).squaredNorm();
        h += Gamma * Vec(-normal_solver.solve(Gamma.transpose() * S_inverse * h));
        const double energy = h.dot(S_inverse * h);
        const double tie = 1e-9 * std::max(1.0, best_energy);
        if(energy < best_energy - tie || (energy <= best_energy + tie && distance < best_distance))
        {
          best_energy = std::min(best_energy, energy);
          best_distance = distance;
          best_choice = choice;
        }
      }
      for(std::size_t i = 0; i < nc; ++i)
      {
        fixed.targets.push_back(&cone_targets[i]);
        fixed.values.push_back(candidates[i][best_choice[i]]);
      }
      settle(fixed);
    }
    else
    {
      std::vector<char> done(nc, 0);
      for(std::size_t round = 0; round < nc; ++round)
      {
        int best = -1;
        double best_distance = std::numeric_limits<double>::infinity();
        Vec best_point = Vec::Zero();
        for(std::size_t i = 0; i < nc; ++i)
        {
          if(done[i]) continue;
          const Vec p = target_value(fixed, cone_targets[i]);
          const Vec q = internal::nearest_half_integer_point(p, cone_targets[i].parity);
          if((p - q).norm() < best_distance)
          {
            best_distance = (p - q).norm();
            best = int(i);
            best_point = q;
          }
        }
        done[best] = 1;
        fixed.targets.push_back(&cone_targets[best]);
        fixed.values.push_back(best_point);
        settle(fixed);
      }
    }
    // Then the translations that are not integers yet (those the cones do not determine).
    // Each at most once: a translation that the fixed ones already determine is integral up
    // to the round-off of the solve.
    const double integral = 1e-9 * std::max(1.0, extent);
    std::vector<char> rounded(translation_targets.size(), 0);
    for(;;)
    {
      int best = -1;
      double best_distance = std::numeric_limits<double>::infinity();
      Vec best_point = Vec::Zero();
      for(std::size_t i = 0; i < translation_targets.size(); ++i)
      {
        if(rounded[i]) continue;
        const Vec p = target_value(fixed, translation_targets[i]);
        const Vec q(std::round(p.x()), std::round(p.y()));
        const double d = (p - q).lpNorm<Eigen::Infinity>();
        if(d > integral && d < best_distance)
        {
          best_distance = d;
          best = int(i);
          best_point = q;
        }
      }
      if(best < 0) break;
      rounded[std::size_t(best)] = 1;
      fixed.targets.push_back(&translation_targets[best]);
      fixed.values.push_back(best_point);
      settle(fixed);
      ++report.rounded_translations;
    }

    // The corrected coordinates.
    Eigen::VectorXd z = base;
    {
      const std::vector<Eigen::Index> c = components_of(fixed.targets);
      for(std::size_t j = 0; j < c.size(); ++j) z -= fixed.multipliers[Eigen::Index(j)] * response_of(c[j]).y;
    }
    corrected.assign(nw, Vec::Zero());
    for(std::size_t w = 0; w < nw; ++w) corrected[w] = wedge_point[w].value(z) + fixed.shift;

    report.max_cone_offset = 0;
    for(const Target& t : cone_targets)
    {
      const Vec p = corrected[std::size_t(t.wedge)];
      report.max_cone_offset =
        std::max(report.max_cone_offset, (p - internal::nearest_half_integer_point(p, t.parity)).norm());
    }
    report.max_boundary_direction_change = 0;
    for(const Boundary_edge& e : boundary_edges)
    {
      const Vec d = corrected[e.to] - corrected[e.from];
      const double change = std::abs(std::atan2(d.x() * e.direction.y() - d.y() * e.direction.x(), d.dot(e.direction)));
      report.max_boundary_direction_change = std::max(report.max_boundary_direction_change, change);
    }

    std::vector<char> at_fold(nw, 0);
    bool folded = false;
    for(const Face_data& d : face_data)
    {
      const Vec p0 = corrected[d.wedge[0]], p1 = corrected[d.wedge[1]], p2 = corrected[d.wedge[2]];
      if(d.area > 0 && !((p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x() > 0))
      {
        folded = true;
        for(int w : d.wedge) at_fold[std::size_t(w)] = 1;
      }
    }
    report.unfolding_rounds = round;
    if(!folded || round == parameters.max_unfolding_rounds) break;
    for(std::size_t f = 0; f < face_data.size(); ++f)
      for(int w : face_data[f].wedge)
        if(at_fold[std::size_t(w)])
        {
          face_weight[f] *= 10;
          break;
        }
  }

  // Report.
  report.max_seam_defect = seam_defect(corrected);
  if(!(report.max_seam_defect <= 1e-6 * std::max(1.0, extent)))
    throw std::runtime_error("the seamless correction leaves the grid discontinuous across the cut (seam defect " +
                             std::to_string(report.max_seam_defect) + " grid units): its integer constraints are inconsistent");
  for(std::size_t w = 0; w < nw; ++w)
    report.max_displacement = std::max(report.max_displacement, (corrected[w] - old[w]).norm());
  double weighted = 0, total_area = 0;
  for(const Face_data& d : face_data) total_area += std::abs(d.area);
  report.min_scale = std::numeric_limits<double>::infinity();
  report.max_scale = 0;
  for(const Face_data& d : face_data)
  {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    for(int k = 0; k < 3; ++k) J += corrected[d.wedge[k]] * d.gradient[k].transpose();
    const double a = J(0, 0), bb = J(0, 1), c = J(1, 0), dd = J(1, 1);
    const double anti = std::hypot(0.5 * (a - dd), 0.5 * (bb + c)), similar = std::hypot(0.5 * (a + dd), 0.5 * (c - bb));
    const double mu = similar > 0 ? anti / similar : std::numeric_limits<double>::infinity();
    weighted += std::abs(d.area) * mu;
    report.max_conformal_distortion = std::max(report.max_conformal_distortion, mu);
    report.max_rotation = std::max(report.max_rotation, std::abs(std::atan2(0.5 * (c - bb), 0.5 * (a + dd))));
    report.min_scale = std::min(report.min_scale, similar);
    report.max_scale = std::max(report.max_scale, similar);
    const Vec p0 = corrected[d.wedge[0]], p1 = corrected[d.wedge[1]], p2 = corrected[d.wedge[2]];
    if(!((p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x() > 0)) ++report.flipped_triangles;
  }
  report.mean_conformal_distortion = total_area > 0 ? weighted / total_area : 0;
  if(face_data.empty()) report.min_scale = 1;

  for(auto h : halfedges(tm))
  {
    if(is_border(h, tm)) continue;
    const Vec& p = corrected[wedge_of(h)];
    put(uv, h, Point_2(p.x(), p.y()));
  }
  return report;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H
