// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SEAMLESS_LAYOUT_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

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
  bool boundary_directions_exact = true; ///< false: kept by a penalty, see `max_boundary_direction_change`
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
/// corners between cut edges) and one translation per chain of the cut graph. Linear
/// constraints: the transitions, with the rotations of the input rounded to multiples of
/// \f$\pi/2\f$, and every boundary edge kept at the direction it has in the input (for a
/// `Quasiisothermic_parameterization`, its \f$\alpha\f$). The energy is the distortion of the
/// correction relative to the input triangles (`Seamless_layout_parameters`), a sparse
/// quadratic form. Its KKT system is factorised once (a sparse \f$LDL^T\f$ of its
/// quasi-definite regularisation, every solution refined against the exact system; a sparse
/// LU should that not be accurate). Fixing a set of unknowns to integer values then costs a
/// small dense Schur complement, and a free translation of the whole layout is solved with
/// it: the cones go to the combination of admissible points (the four nearest to each) of
/// least added energy, or greedily when there are too many combinations; then the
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
    report.cones = 0;
    report.rounded_translations = 0;
    report.boundary_directions_exact = true;
    const std::size_t nt = std::size_t(chains);
    const std::size_t n = 2 * nw + 2 * nt;
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(36 * face_data.size() + 2 * nw);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(n));
    double total_area = 0;
    {
      const double weights[4] = {1.0, 1.0, parameters.rotation_weight, parameters.scale_weight};
      const double targets[4] = {0, 0, 0, 1};
      for(std::size_t f = 0; f < face_data.size(); ++f)
      {
        const Face_data& d = face_data[f];
        const double A = std::abs(d.area) * face_weight[f];
        total_area += A;
        // Coefficients of the four forms on the six unknowns (u0, v0, u1, v1, u2, v2).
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
        double local[6][6] = {};
        for(int q = 0; q < 4; ++q)
          for(int i = 0; i < 6; ++i)
          {
            rhs[2 * d.wedge[i / 2] + i % 2] += 2 * A * weights[q] * targets[q] * L[q][i];
            for(int j = 0; j < 6; ++j) local[i][j] += 2 * A * weights[q] * L[q][i] * L[q][j];
          }
        for(int i = 0; i < 6; ++i)
          for(int j = 0; j < 6; ++j) triplets.emplace_back(2 * d.wedge[i / 2] + i % 2, 2 * d.wedge[j / 2] + j % 2, local[i][j]);
      }
    }
    // The energy does not see translations; a gauge row below fixes them, and a tiny pull
    // towards the input keeps the system regular should the cut disconnect the mesh.
    double diagonal_scale = 0;
    for(const auto& t : triplets)
      if(t.row() == t.col()) diagonal_scale = std::max(diagonal_scale, std::abs(t.value()));
    if(!(diagonal_scale > 0)) diagonal_scale = 1;
    for(std::size_t w = 0; w < nw; ++w)
      for(int i = 0; i < 2; ++i)
      {
        triplets.emplace_back(int(2 * w + i), int(2 * w + i), 1e-12 * diagonal_scale);
        rhs[Eigen::Index(2 * w + i)] += 1e-12 * diagonal_scale * old[w][i];
      }

    // Constraints: transitions, boundary directions.
    struct Row
    {
      std::vector<std::pair<int, double>> terms;
    };
    std::vector<Row> rows;
    std::vector<double> row_value; // right sides: zero but for the gauge
    for(int i = 0; i < 2; ++i)
    {
      // Gauge: one wedge stays (a sparse row); the rounding below translates freely.
      Row row;
      row.terms.push_back({i, 1.0});
      rows.push_back(row);
      row_value.push_back(old[0][i]);
    }
    for(const internal::Seam_crossing& s : crossings)
    {
      // second - R first - t = 0, per coordinate. R = rotation by k quarter turns.
      const int k = chain_turns[s.chain];
      const int t = int(2 * nw) + 2 * s.chain;
      // R first: (x, y) -> k=1: (-y, x); k=2: (-x, -y); k=3: (y, -x)
      const int fx = 2 * s.first, fy = 2 * s.first + 1;
      std::array<std::pair<int, double>, 2> r0, r1; // row 0: x-component of R first; row 1: y
      switch(k)
      {
      case 1: r0 = {{{fy, -1.0}, {fx, 0.0}}}; r1 = {{{fx, 1.0}, {fy, 0.0}}}; break;
      case 2: r0 = {{{fx, -1.0}, {fy, 0.0}}}; r1 = {{{fy, -1.0}, {fx, 0.0}}}; break;
      case 3: r0 = {{{fy, 1.0}, {fx, 0.0}}}; r1 = {{{fx, -1.0}, {fy, 0.0}}}; break;
      default: r0 = {{{fx, 1.0}, {fy, 0.0}}}; r1 = {{{fy, 1.0}, {fx, 0.0}}}; break;
      }
      for(int i = 0; i < 2; ++i)
      {
        Row row;
        row.terms.push_back({2 * s.second + i, 1.0});
        for(const auto& term : (i == 0 ? r0 : r1))
          if(term.second != 0) row.terms.push_back({term.first, -term.second});
        row.terms.push_back({t + i, -1.0});
        rows.push_back(row);
        row_value.push_back(0);
      }
    }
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
    }
    const std::size_t transition_rows = rows.size();
    for(const Boundary_edge& b : boundary_edges)
    {
      // cross(to - from, direction) = 0
      Row row;
      row.terms = {{2 * b.to, b.direction.y()},
                   {2 * b.to + 1, -b.direction.x()},
                   {2 * b.from, -b.direction.y()},
                   {2 * b.from + 1, b.direction.x()}};
      rows.push_back(row);
      row_value.push_back(0);
    }

    // The KKT system [H C^T; C 0]. It is factorised as the quasi-definite matrix
    // [H + e I, C^T; C, -d I] by a sparse LDL^T, with tiny e and d, and every solution is
    // refined against the exact system. Should that not converge, a sparse LU of the exact
    // system; should that fail too (dependent rows: a boundary straight between two cut
    // ends), the boundary rows become a stiff penalty.
    Eigen::SparseMatrix<double> K, K_regular;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    bool use_lu = false;
    Eigen::SparseMatrix<double> H(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    H.setFromTriplets(triplets.begin(), triplets.end());
    triplets = std::vector<Eigen::Triplet<double>>(); // release
    auto assemble = [&](std::size_t exact_rows, double penalty) {
      std::vector<Eigen::Triplet<double>> all;
      all.reserve(std::size_t(H.nonZeros()) + 4 * rows.size() * 4 + n);
      for(Eigen::Index k = 0; k < H.outerSize(); ++k)
        for(Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it)
          all.emplace_back(int(it.row()), int(it.col()), it.value());
      const int m = int(n);
      for(std::size_t r = 0; r < rows.size(); ++r)
      {
        if(r < exact_rows)
          for(const auto& [column, value] : rows[r].terms)
          {
            all.emplace_back(m + int(r), column, value);
            all.emplace_back(column, m + int(r), value);
          }
        else
          for(const auto& [ci, vi] : rows[r].terms)
            for(const auto& [cj, vj] : rows[r].terms) all.emplace_back(ci, cj, penalty * vi * vj);
      }
      const int size = m + int(exact_rows);
      K.resize(size, size);
      K.setFromTriplets(all.begin(), all.end());
      K.makeCompressed();
      Eigen::SparseMatrix<double> D(size, size);
      std::vector<Eigen::Triplet<double>> diagonal;
      for(int i = int(2 * nw); i < size; ++i)
        diagonal.emplace_back(i, i, i < m ? 1e-8 * diagonal_scale : -1e-8 / diagonal_scale);
      D.setFromTriplets(diagonal.begin(), diagonal.end());
      K_regular = K + D;
    };
    // Solutions for several right sides at once, refined against the exact system.
    auto refined = [&](const auto& factor, const Eigen::MatrixXd& right, double& residual) {
      Eigen::MatrixXd x = factor.solve(right);
      auto relative_residual = [&](const Eigen::MatrixXd& y) {
        double worst = 0;
        const Eigen::MatrixXd r = right - K * y;
        for(Eigen::Index j = 0; j < right.cols(); ++j)
          worst = std::max(worst, r.col(j).lpNorm<Eigen::Infinity>() /
                                    std::max(1e-300, right.col(j).lpNorm<Eigen::Infinity>()));
        return worst;
      };
      residual = relative_residual(x);
      for(int step = 0; step < 20 && residual > 1e-13; ++step)
      {
        x += factor.solve(Eigen::MatrixXd(right - K * x));
        const double next = relative_residual(x);
        if(!(next < 0.5 * residual))
        {
          residual = std::min(residual, next);
          break;
        }
        residual = next;
      }
      return x;
    };
    auto solve_block = [&](const Eigen::MatrixXd& right) -> Eigen::MatrixXd {
      double residual = 0;
      if(!use_lu)
      {
        Eigen::MatrixXd x = refined(ldlt, right, residual);
        if(residual < 1e-10) return x;
        use_lu = true; // the LDL^T is not accurate enough for this system
        lu.compute(K);
        if(lu.info() != Eigen::Success) throw std::runtime_error("the seamless correction cannot be solved");
      }
      return refined(lu, right, residual);
    };
    auto solve = [&](const Eigen::VectorXd& right) -> Eigen::VectorXd { return solve_block(right).col(0); };
    auto factorise = [&](std::size_t exact_rows, double penalty) {
      assemble(exact_rows, penalty);
      use_lu = false;
      ldlt.compute(K_regular);
      if(ldlt.info() == Eigen::Success) return true;
      use_lu = true;
      lu.compute(K);
      return lu.info() == Eigen::Success;
    };
    std::size_t exact_rows = rows.size();
    if(!factorise(exact_rows, 0))
    {
      report.boundary_directions_exact = false;
      exact_rows = transition_rows;
      if(!factorise(exact_rows, 1e6 * total_area / double(std::max<std::size_t>(1, boundary_edges.size()))))
        throw std::runtime_error("the seamless correction cannot be solved: its constraints are inconsistent");
    }
    const Eigen::Index size = K.rows();
    Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
    b.head(Eigen::Index(n)) = rhs;
    for(std::size_t r = 0; r < exact_rows; ++r) b[Eigen::Index(n + r)] = row_value[r];
    const Eigen::VectorXd base = solve(b);

    // Integer targets, each a pair of unknowns: a cone's wedge on a half-integer point, a
    // translation on an integer vector. A translation of the whole layout by g costs nothing
    // and moves a cone by g and a translation of rotation R by (I - R) g: it is solved for with
    // the fixed values. With the fixed unknowns G x = tau - Gamma g, the solution is
    // x0 - Y S^{-1} h with Y = K^{-1} G^T, S = G Y, h = G x0 - tau + Gamma g, and the energy
    // grows by h^T S^{-1} h / 2, which g minimises.
    struct Target
    {
      int column;     // the first of two consecutive unknowns
      int parity;     // cone: the parity of 2c; -1: a translation
      Eigen::Matrix2d gamma;
    };
    std::vector<Target> cone_targets, translation_targets;
    for(const auto& [v, k] : cone_curvature)
    {
      if(on_border[v]) throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is on the boundary");
      if(cut_edges_at[v].empty())
        throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is not on the cut graph");
      if(k % 2 == 0) continue; // a multiple of 2 pi: the transitions around it are translations
      int wedge = -1;
      for(std::size_t w = 0; w < nw && wedge < 0; ++w)
        if(cut.wedge_vertex[w] == v) wedge = int(w);
      // +pi: an edge midpoint; -pi: a cell centre or a grid vertex.
      cone_targets.push_back({2 * wedge, k > 0 ? 1 : 0, Eigen::Matrix2d::Identity()});
      ++report.cones;
    }
    for(int c = 0; c < chains; ++c)
    {
      Eigen::Matrix2d R;
      R.col(0) = internal::rotate_quarter_turns(chain_turns[c], Vec(1, 0));
      R.col(1) = internal::rotate_quarter_turns(chain_turns[c], Vec(0, 1));
      translation_targets.push_back({int(2 * nw) + 2 * c, -1, Eigen::Matrix2d::Identity() - R});
    }

    std::map<int, Eigen::VectorXd> response; // K^{-1} e_column
    auto response_of = [&](int column) -> const Eigen::VectorXd& {
      auto it = response.find(column);
      if(it == response.end())
      {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(size);
        e[column] = 1;
        it = response.emplace(column, solve(e)).first;
      }
      return it->second;
    };
    if(!cone_targets.empty())
    {
      // The responses to the cone coordinates, in one block.
      Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(size, Eigen::Index(2 * cone_targets.size()));
      for(std::size_t i = 0; i < 2 * cone_targets.size(); ++i) unit(cone_targets[i / 2].column + int(i % 2), Eigen::Index(i)) = 1;
      const Eigen::MatrixXd y = solve_block(unit);
      for(std::size_t i = 0; i < 2 * cone_targets.size(); ++i)
        response.emplace(cone_targets[i / 2].column + int(i % 2), y.col(Eigen::Index(i)));
    }
    // The fixed targets and, once solved, the multipliers and the translation.
    struct Fixed
    {
      std::vector<const Target*> targets;
      std::vector<Vec> values;
      Eigen::VectorXd multipliers;
      Vec shift = Vec::Zero();
    };
    auto columns_of = [](const std::vector<const Target*>& targets) {
      std::vector<int> c;
      for(const Target* t : targets)
      {
        c.push_back(t->column);
        c.push_back(t->column + 1);
      }
      return c;
    };
    // The energy increase and the solution of a set of fixed targets.
    auto settle = [&](Fixed& f) {
      const std::vector<int> c = columns_of(f.targets);
      const Eigen::Index m = Eigen::Index(c.size());
      Eigen::MatrixXd S(m, m), Gamma(m, 2);
      Eigen::VectorXd h0(m);
      for(Eigen::Index j = 0; j < m; ++j)
      {
        const Eigen::VectorXd& y = response_of(c[std::size_t(j)]);
        for(Eigen::Index i = 0; i < m; ++i) S(i, j) = y[c[std::size_t(i)]];
      }
      for(std::size_t k = 0; k < f.targets.size(); ++k)
      {
        Gamma.block<2, 2>(Eigen::Index(2 * k), 0) = f.targets[k]->gamma;
        h0.segment<2>(Eigen::Index(2 * k)) =
          Vec(base[c[2 * k]], base[c[2 * k + 1]]) - f.values[k];
      }
      const Eigen::MatrixXd S_inverse = S.completeOrthogonalDecomposition().pseudoInverse();
      const Eigen::Matrix2d normal = Gamma.transpose() * S_inverse * Gamma;
      f.shift = -normal.completeOrthogonalDecomposition().solve(Gamma.transpose() * S_inverse * h0);
      const Eigen::VectorXd h = h0 + Gamma * f.shift;
      f.multipliers = S_inverse * h;
      return 0.5 * h.dot(f.multipliers);
    };
    auto value_of = [&](const Fixed& f, int column) {
      double v = base[column];
      const std::vector<int> c = columns_of(f.targets);
      for(std::size_t j = 0; j < c.size(); ++j) v -= response_of(c[j])[column] * f.multipliers[Eigen::Index(j)];
      return v;
    };
    auto target_value = [&](const Fixed& f, const Target& t) -> Vec {
      return Vec(value_of(f, t.column), value_of(f, t.column + 1)) + t.gamma * f.shift;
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
        const Vec p(base[cone_targets[i].column], base[cone_targets[i].column + 1]);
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
      const std::vector<int> c = columns_of(all.targets);
      const Eigen::Index m = Eigen::Index(c.size());
      Eigen::MatrixXd S(m, m), Gamma(m, 2);
      Eigen::VectorXd current(m);
      for(Eigen::Index j = 0; j < m; ++j)
      {
        const Eigen::VectorXd& y = response_of(c[std::size_t(j)]);
        for(Eigen::Index i = 0; i < m; ++i) S(i, j) = y[c[std::size_t(i)]];
        current[j] = base[c[std::size_t(j)]];
      }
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
    corrected.assign(nw, Vec::Zero());
    for(std::size_t w = 0; w < nw; ++w)
      corrected[w] = Vec(value_of(fixed, int(2 * w)), value_of(fixed, int(2 * w + 1))) + fixed.shift;

    report.max_cone_offset = 0;
    for(const Target& t : cone_targets)
    {
      const Vec p = corrected[std::size_t(t.column / 2)];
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
