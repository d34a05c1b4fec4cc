// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The seamless correction behind `make_seamless()`: the cut mesh and its transitions, the
// transitions and the gauge substituted into few reduced unknowns and linear rows, the
// distortion energy, and the rounding of the cones and the translations to the grid.
//
// Included by seamless_layout.h after the public types that the correction fills and
// throws: `Seamless_layout_parameters`, `Seamless_layout_report`, `Seamless_layout_error`.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_CORRECTION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_CORRECTION_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/grid_cells.h>
#include <CGAL/Quasiisothermic_layout/internal/seamless_system.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Dense>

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
namespace internal {

/// The cut mesh: every vertex split into wedges, the maximal fans of its corners not
/// separated by a cut edge. The wedges of a vertex are consecutive.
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

/// The centroid of the kernel of a star: of the points x strictly on the left of every
/// directed segment (a, b) of `opposite_sides`, for which every triangle (x, a, b) is
/// positively oriented. False when the kernel is empty or has no area.
inline bool star_kernel_centroid(const std::vector<std::array<Eigen::Vector2d, 2>>& opposite_sides,
                                 Eigen::Vector2d& centroid)
{
  Eigen::AlignedBox2d box;
  for(const auto& side : opposite_sides)
  {
    box.extend(side[0]);
    box.extend(side[1]);
  }
  if(box.isEmpty()) return false;
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(box.sizes().maxCoeff() + 1);
  const Eigen::Vector2d lo = box.min() - margin, hi = box.max() + margin;
  std::vector<Eigen::Vector2d> polygon{{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}}, clipped;
  for(const auto& side : opposite_sides) // Sutherland-Hodgman: the box clipped by each half-plane
  {
    const Eigen::Vector2d a = side[0], d = side[1] - side[0];
    auto left = [&](const Eigen::Vector2d& p) { return d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x()); };
    clipped.clear();
    for(std::size_t i = 0; i < polygon.size(); ++i)
    {
      const Eigen::Vector2d& p = polygon[i];
      const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
      const double lp = left(p), lq = left(q);
      if(lp > 0) clipped.push_back(p);
      if((lp > 0) != (lq > 0)) clipped.push_back(p + (lp / (lp - lq)) * (q - p));
    }
    polygon.swap(clipped);
    if(polygon.size() < 3) return false;
  }
  double twice_area = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for(std::size_t i = 1; i + 1 < polygon.size(); ++i) // a fan from the first corner
  {
    const Eigen::Vector2d p = polygon[i] - polygon[0], q = polygon[i + 1] - polygon[0];
    const double cross = p.x() * q.y() - p.y() * q.x();
    twice_area += cross;
    sum += cross * (p + q) / 3;
  }
  if(!(twice_area > 0)) return false;
  centroid = polygon[0] + sum / twice_area;
  return true;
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

/// An integer target of the correction: two consecutive target components, each a linear
/// function of the reduced unknowns. A cone's wedge goes on a half-integer point, the
/// translation of a transition on an integer vector. A translation of the whole layout by g
/// costs nothing and moves the target by `gamma` g: the identity for a cone, I - R for a
/// transition of rotation R.
struct Grid_target
{
  int component;  // the first of its two components
  int wedge;      // of a cone; -1 for a translation
  int parity;     // cone: the parity of 2c; -1: a translation
  Eigen::Matrix2d gamma;
};

/// Puts the integer targets on the grid at the least added energy, through the Schur
/// complement of the constrained system `Solver` (a `Constrained_quadratic_solver`).
///
/// Fixing targets \f$G z = \tau - \Gamma g\f$ (\f$g\f$ the free translation of the whole
/// layout), the solution is \f$z_0 - Y S^{-1} h\f$ with \f$Y = K^{-1} G^T\f$, \f$S = G Y\f$,
/// \f$h = G z_0 - \tau + \Gamma g\f$ (\f$K\f$ the constrained system, \f$z_0\f$ its
/// minimiser), and the energy grows by \f$h^T S^{-1} h / 2\f$, which \f$g\f$ minimises. The
/// response of the system to each target component (a column of \f$Y\f$) is solved once and
/// kept; those of the cones come with the minimiser, in one block solve.
template <class Solver>
class Grid_rounding
{
public:
  using Vec = Eigen::Vector2d;

  /// `component_point[k]` is the point whose coordinates are the components 2k and 2k+1.
  Grid_rounding(Solver& system, const std::vector<const Affine_point*>& component_point)
    : system_(system), component_point_(component_point), components_(2 * Eigen::Index(component_point.size()))
  {}

  /// The minimiser for the force `force` and the constraint values `row_value`, and the
  /// responses to the components of the cones. Returns the residual the solve reached.
  double solve_minimiser(const Eigen::VectorXd& force, const std::vector<double>& row_value,
                         const std::vector<Grid_target>& cones)
  {
    const Eigen::Index unknowns = system_.size();
    const Eigen::Index cone_columns = 2 * Eigen::Index(cones.size());
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(unknowns, 1 + cone_columns);
    Eigen::MatrixXd values = Eigen::MatrixXd::Zero(system_.number_of_constraints(), 1 + cone_columns);
    right.col(0) = force;
    values.col(0) = Eigen::Map<const Eigen::VectorXd>(row_value.data(), Eigen::Index(row_value.size()));
    for(Eigen::Index i = 0; i < cone_columns; ++i)
      component_force(cones[std::size_t(i / 2)].component + i % 2, right.col(1 + i));
    Eigen::MatrixXd solution;
    double residual = 0;
    if(!system_.solve(right, values, solution, residual))
      throw Seamless_layout_error("the seamless correction cannot be solved");
    right = Eigen::MatrixXd();
    values = Eigen::MatrixXd();
    base_ = solution.col(0);
    base_value_.resize(components_);
    for(Eigen::Index i = 0; i < components_; ++i) base_value_[i] = component_point_[std::size_t(i / 2)]->value(base_)[i % 2];
    for(Eigen::Index i = 0; i < cone_columns; ++i) store(cones[std::size_t(i / 2)].component + i % 2, solution.col(1 + i));
    return residual;
  }

  /// The cones on half-integer points: the combination of least energy among the admissible
  /// points nearest to every cone when there are at most `max_combinations`, else greedily,
  /// the cone nearest to an admissible point first.
  void round_cones(const std::vector<Grid_target>& cones, std::size_t max_combinations)
  {
    std::size_t combinations = cones.empty() ? 0 : 1;
    for(std::size_t i = 0; i < cones.size() && combinations <= max_combinations; ++i) combinations *= candidates_per_cone;
    if(!cones.empty() && combinations <= max_combinations) round_cones_jointly(cones, combinations);
    else round_cones_greedily(cones);
  }

  /// Then the translations that are not integers yet (those the cones do not determine),
  /// each at most once, the nearest to an integer vector first: a translation that the
  /// fixed ones already determine is integral up to the round-off `integral` of the solve.
  /// Returns the number rounded.
  std::size_t round_translations(const std::vector<Grid_target>& translations, double integral)
  {
    std::size_t count = 0;
    std::vector<char> rounded(translations.size(), 0);
    for(;;)
    {
      int best = -1;
      double best_distance = std::numeric_limits<double>::infinity();
      Vec best_point = Vec::Zero();
      for(std::size_t i = 0; i < translations.size(); ++i)
      {
        if(rounded[i]) continue;
        const Vec p = target_value(translations[i]);
        const Vec q(std::round(p.x()), std::round(p.y()));
        const double d = (p - q).lpNorm<Eigen::Infinity>();
        if(d > integral && d < best_distance)
        {
          best_distance = d;
          best = int(i);
          best_point = q;
        }
      }
      if(best < 0) return count;
      rounded[std::size_t(best)] = 1;
      add_fixed(translations[std::size_t(best)], best_point);
      settle();
      ++count;
    }
  }

  /// The reduced unknowns with the fixed targets.
  Eigen::VectorXd solution()
  {
    Eigen::VectorXd z = base_;
    const std::vector<Eigen::Index> c = components_of(fixed_.targets);
    for(std::size_t j = 0; j < c.size(); ++j) z -= fixed_.multipliers[Eigen::Index(j)] * response_of(c[j]).y;
    return z;
  }
  /// The translation of the whole layout that goes with `solution()`.
  const Vec& shift() const { return fixed_.shift; }

private:
  static constexpr std::size_t candidates_per_cone = 4;

  struct Response
  {
    Eigen::VectorXd y;  // K^{-1} applied to the target component
    Eigen::VectorXd at; // its values at all target components
  };
  // The fixed targets and, once settled, the multipliers and the translation.
  struct Fixed
  {
    std::vector<const Grid_target*> targets;
    std::vector<Vec> values;
    Eigen::VectorXd multipliers;
    Vec shift = Vec::Zero();
  };

  // The force whose response is component i of the targets.
  void component_force(Eigen::Index i, Eigen::Ref<Eigen::VectorXd> f) const
  {
    f.setZero();
    for(const auto& [block, matrix] : component_point_[std::size_t(i / 2)]->terms)
      f.segment<2>(2 * Eigen::Index(block)) = matrix.row(i % 2).transpose();
  }

  void store(Eigen::Index component, Eigen::VectorXd y)
  {
    Response x;
    x.at.resize(components_);
    for(Eigen::Index i = 0; i < components_; ++i) x.at[i] = component_point_[std::size_t(i / 2)]->linear(y)[i % 2];
    x.y = std::move(y);
    response_.emplace(component, std::move(x));
  }

  const Response& response_of(Eigen::Index component)
  {
    auto it = response_.find(component);
    if(it == response_.end())
    {
      Eigen::MatrixXd f(system_.size(), 1);
      component_force(component, f.col(0));
      const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(system_.number_of_constraints(), 1);
      Eigen::MatrixXd y;
      double residual = 0;
      if(!system_.solve(f, zero, y, residual)) throw Seamless_layout_error("the seamless correction cannot be solved");
      store(component, y.col(0));
      it = response_.find(component);
    }
    return it->second;
  }

  static std::vector<Eigen::Index> components_of(const std::vector<const Grid_target*>& targets)
  {
    std::vector<Eigen::Index> c;
    for(const Grid_target* t : targets)
    {
      c.push_back(t->component);
      c.push_back(t->component + 1);
    }
    return c;
  }

  // The Schur complement of the components c: the responses to them, at them.
  Eigen::MatrixXd schur_complement(const std::vector<Eigen::Index>& c)
  {
    const Eigen::Index m = Eigen::Index(c.size());
    Eigen::MatrixXd S(m, m);
    for(Eigen::Index j = 0; j < m; ++j)
    {
      const Response& y = response_of(c[std::size_t(j)]);
      for(Eigen::Index i = 0; i < m; ++i) S(i, j) = y.at[c[std::size_t(i)]];
    }
    return S;
  }

  void add_fixed(const Grid_target& t, const Vec& value)
  {
    fixed_.targets.push_back(&t);
    fixed_.values.push_back(value);
  }

  // The multipliers and the translation of the fixed targets.
  void settle()
  {
    const std::vector<Eigen::Index> c = components_of(fixed_.targets);
    const Eigen::Index m = Eigen::Index(c.size());
    const Eigen::MatrixXd S = schur_complement(c);
    Eigen::MatrixXd Gamma(m, 2);
    Eigen::VectorXd h0(m);
    for(std::size_t k = 0; k < fixed_.targets.size(); ++k)
    {
      Gamma.block<2, 2>(Eigen::Index(2 * k), 0) = fixed_.targets[k]->gamma;
      h0.segment<2>(Eigen::Index(2 * k)) = Vec(base_value_[c[2 * k]], base_value_[c[2 * k + 1]]) - fixed_.values[k];
    }
    const Eigen::MatrixXd S_inverse = pseudo_inverse(S);
    const Eigen::Matrix2d normal = Gamma.transpose() * S_inverse * Gamma;
    fixed_.shift = -normal.completeOrthogonalDecomposition().solve(Gamma.transpose() * S_inverse * h0);
    const Eigen::VectorXd h = h0 + Gamma * fixed_.shift;
    fixed_.multipliers = S_inverse * h;
  }

  // The pseudo-inverse of a Schur complement (symmetric, positive semidefinite), whose null
  // space is that of the relations between the targets. Its rank is decided at a fixed
  // relative threshold, far above the round-off of the responses, so that the same
  // relations are found whatever the order of the sums in the factorization.
  static Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& S)
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (S + S.transpose()));
    const Eigen::VectorXd& lambda = eigen.eigenvalues();
    const double threshold = 1e-8 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
    Eigen::VectorXd inverse(lambda.size());
    for(Eigen::Index i = 0; i < lambda.size(); ++i) inverse[i] = lambda[i] > threshold ? 1 / lambda[i] : 0;
    return eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
  }

  // The value of a target component with the fixed targets, before the translation.
  double value_of(Eigen::Index component)
  {
    double v = base_value_[component];
    const std::vector<Eigen::Index> c = components_of(fixed_.targets);
    for(std::size_t j = 0; j < c.size(); ++j) v -= response_of(c[j]).at[component] * fixed_.multipliers[Eigen::Index(j)];
    return v;
  }

  Vec target_value(const Grid_target& t)
  {
    return Vec(value_of(t.component), value_of(t.component + 1)) + t.gamma * fixed_.shift;
  }

  // The admissible half-integer points nearest to the minimiser's position of a cone.
  std::vector<Vec> candidate_points(const Grid_target& cone) const
  {
    const Vec p(base_value_[cone.component], base_value_[cone.component + 1]);
    std::vector<Vec> points;
    for(int dx = -3; dx <= 3; ++dx)
      for(int dy = -3; dy <= 3; ++dy)
      {
        const double a = std::round(2 * p.x()) + dx, b = std::round(2 * p.y()) + dy;
        if((((long long)(a + b)) % 2 + 2) % 2 == cone.parity) points.push_back(0.5 * Vec(a, b));
      }
    std::sort(points.begin(), points.end(), [&](const Vec& u, const Vec& w) { return (u - p).norm() < (w - p).norm(); });
    points.resize(candidates_per_cone);
    return points;
  }

  // Every combination of candidate points, its energy from one pseudo-inverse of the Schur
  // complement of all the cones.
  void round_cones_jointly(const std::vector<Grid_target>& cones, std::size_t combinations)
  {
    const std::size_t nc = cones.size();
    std::vector<std::vector<Vec>> candidates(nc);
    for(std::size_t i = 0; i < nc; ++i) candidates[i] = candidate_points(cones[i]);
    std::vector<const Grid_target*> all;
    for(const Grid_target& t : cones) all.push_back(&t);
    const std::vector<Eigen::Index> c = components_of(all);
    const Eigen::Index m = Eigen::Index(c.size());
    const Eigen::MatrixXd S = schur_complement(c);
    Eigen::MatrixXd Gamma(m, 2);
    Eigen::VectorXd current(m);
    for(Eigen::Index j = 0; j < m; ++j) current[j] = base_value_[c[std::size_t(j)]];
    for(std::size_t k = 0; k < nc; ++k) Gamma.block<2, 2>(Eigen::Index(2 * k), 0) = cones[k].gamma;
    const Eigen::MatrixXd S_inverse = pseudo_inverse(S);
    const Eigen::Matrix2d normal = Gamma.transpose() * S_inverse * Gamma;
    const auto normal_solver = normal.completeOrthogonalDecomposition();
    // Where the cones are not independent (on a closed surface the transitions around all
    // of them compose to the identity, a linear relation between their positions), S is
    // singular and a combination off its range cannot be reached.
    const Eigen::MatrixXd off_range = Eigen::MatrixXd::Identity(m, m) - S * S_inverse;
    bool feasible = false;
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
      if((off_range * h).norm() > 1e-6 * std::max(1.0, h.norm())) continue;
      feasible = true;
      const double energy = h.dot(S_inverse * h);
      const double tie = 1e-9 * std::max(1.0, best_energy);
      if(energy < best_energy - tie || (energy <= best_energy + tie && distance < best_distance))
      {
        best_energy = std::min(best_energy, energy);
        best_distance = distance;
        best_choice = choice;
      }
    }
    if(!feasible) return round_cones_greedily(cones);
    for(std::size_t i = 0; i < nc; ++i) add_fixed(cones[i], candidates[i][best_choice[i]]);
    settle();
  }

  // One cone after the other, the one nearest to an admissible point first.
  void round_cones_greedily(const std::vector<Grid_target>& cones)
  {
    const std::size_t nc = cones.size();
    std::vector<char> done(nc, 0);
    for(std::size_t round = 0; round < nc; ++round)
    {
      std::size_t best = 0;
      double best_distance = std::numeric_limits<double>::infinity();
      Vec best_point = Vec::Zero();
      for(std::size_t i = 0; i < nc; ++i)
      {
        if(done[i]) continue;
        const Vec p = target_value(cones[i]);
        const Vec q = nearest_half_integer_point(p, cones[i].parity);
        if((p - q).norm() < best_distance)
        {
          best_distance = (p - q).norm();
          best = i;
          best_point = q;
        }
      }
      done[best] = 1;
      add_fixed(cones[best], best_point);
      settle();
    }
  }

  Solver& system_;
  const std::vector<const Affine_point*>& component_point_;
  const Eigen::Index components_;
  Eigen::VectorXd base_;       // the minimiser without fixed targets
  Eigen::VectorXd base_value_; // its target components
  std::map<Eigen::Index, Response> response_;
  Fixed fixed_;
};

/// The seamless correction of `make_seamless()`, one member per step: the wedges' input
/// coordinates and their check; the cut edges with their rotations, the chains and their
/// crossings; the reduction (the transitions and the gauge substituted: reduced unknowns
/// and linear rows); the integer targets; the distortion energy; the solve with the
/// targets rounded (`Grid_rounding`), repeated while triangles fold; the measures of the
/// report; the writing back.
///
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d`
template <class TriangleMesh, class HalfedgeUVMap, class EdgeSeamMap, class SolverTraits>
class Seamless_correction
{
public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using Cone_type = Cone<vertex_descriptor>;

  Seamless_correction(const TriangleMesh& tm, HalfedgeUVMap uv, EdgeSeamMap seam,
                      const Seamless_layout_parameters& parameters, const SolverTraits& traits)
    : tm_(tm), uv_(uv), seam_(seam), parameters_(parameters), traits_(traits),
      vim_(CGAL::get_initialized_vertex_index_map(tm)), him_(CGAL::get_initialized_halfedge_index_map(tm)), cut_(tm, seam)
  {}

  /// Corrects the layout in place with the cones `cones` (see `make_seamless()`).
  Seamless_layout_report operator()(const std::vector<Cone_type>& cones)
  {
    read_corners();
    find_cut_edges();
    collect_cones(cones);
    find_chains();
    report_.max_seam_defect_before = seam_defect(old_);
    collect_faces();
    if(cut_edges_.empty() && cone_curvature_.empty())
    {
      report_.flipped_triangles = report_.flipped_triangles_before;
      return report_; // already seamless: nothing to move
    }
    reduce();
    add_boundary_rows();
    collect_targets();
    solve();
    measure();
    write_back();
    return report_;
  }

private:
  using Vec = Eigen::Vector2d;
  using Point_2 = typename boost::property_traits<HalfedgeUVMap>::value_type;
  using Solver = Constrained_quadratic_solver<SolverTraits>;
  using Row = std::vector<std::pair<int, double>>;

  // A cut edge with its wedges: side 1 is face(h), side 2 face(opposite(h)).
  struct Cut_edge
  {
    int a, b;               // vertex indices: source, target of h
    int first_a, first_b;   // wedges on side 1
    int second_a, second_b; // wedges on side 2
    int quarter_turns = 0;
    int chain = -1;
  };
  // A face: its corner wedges and its input triangle.
  struct Face_data
  {
    std::array<int, 3> wedge;
    std::array<Vec, 3> gradient; // of the barycentric coordinates, in input coordinates
    double area;
  };
  // A boundary edge, kept at its input direction: cross(to - from, direction) = 0.
  struct Boundary_edge
  {
    int from, to;
    Vec direction;
  };

  Vec corner_uv(halfedge_descriptor h) const
  {
    const auto& p = get(uv_, h);
    return Vec(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
  }
  int wedge_of(halfedge_descriptor h) const { return cut_.corner_wedge[get(him_, h)]; }

  // The input coordinates of every wedge; the corners of a wedge must agree.
  void read_corners()
  {
    const std::size_t nw = cut_.number_of_wedges();
    old_.assign(nw, Vec::Zero());
    for(std::size_t w = 0; w < nw; ++w) old_[w] = corner_uv(cut_.wedge_corner[w]);
    for(std::size_t w = 0; w < nw; ++w) extent_ = std::max(extent_, old_[w].lpNorm<Eigen::Infinity>());
    const double agreement = 1e-7 * std::max(1.0, extent_);
    for(auto h : halfedges(tm_))
    {
      if(is_border(h, tm_)) continue;
      const double difference = (corner_uv(h) - old_[std::size_t(wedge_of(h))]).norm();
      if(!(difference <= agreement))
        throw std::invalid_argument("the texture coordinates of vertex " + std::to_string(get(vim_, target(h, tm_))) +
                                    " differ by " + std::to_string(difference) +
                                    " between faces that no cut edge separates");
    }
  }

  // The interior edges of the cut graph with their wedges, and the rotation of the
  // transition across each, from the edge vectors of its two sides.
  void find_cut_edges()
  {
    cut_edges_at_.assign(num_vertices(tm_), {});
    on_border_.assign(num_vertices(tm_), 0);
    for(auto h : halfedges(tm_))
      if(is_border(h, tm_)) on_border_[get(vim_, target(h, tm_))] = 1;
    for(auto e : edges(tm_))
    {
      const halfedge_descriptor h = halfedge(e, tm_), o = opposite(h, tm_);
      if(!get(seam_, e) || is_border(h, tm_) || is_border(o, tm_)) continue;
      Cut_edge c;
      c.a = int(get(vim_, source(h, tm_)));
      c.b = int(get(vim_, target(h, tm_)));
      c.first_b = wedge_of(h);
      c.first_a = wedge_of(prev(h, tm_));
      c.second_a = wedge_of(o);
      c.second_b = wedge_of(prev(o, tm_));
      cut_edges_at_[std::size_t(c.a)].push_back(int(cut_edges_.size()));
      cut_edges_at_[std::size_t(c.b)].push_back(int(cut_edges_.size()));
      cut_edges_.push_back(c);
    }
    report_.seam_edges = cut_edges_.size();

    for(Cut_edge& c : cut_edges_)
    {
      const Vec d1 = old_[c.first_b] - old_[c.first_a], d2 = old_[c.second_b] - old_[c.second_a];
      const double angle = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));
      c.quarter_turns = int(std::lround(angle / (pi / 2)));
      report_.max_rotation_defect_before =
        std::max(report_.max_rotation_defect_before, std::abs(angle - c.quarter_turns * pi / 2));
      c.quarter_turns = ((c.quarter_turns % 4) + 4) % 4;
    }
    if(report_.max_rotation_defect_before > 0.1)
      throw std::invalid_argument("a transition across the cut is not a rotation by a multiple of pi/2 (off by " +
                                  std::to_string(report_.max_rotation_defect_before) + " rad): the layout has a cone whose "
                                  "curvature is not a multiple of pi/2");
  }

  // The cones by vertex index: interior vertices on the cut graph.
  void collect_cones(const std::vector<Cone_type>& cones)
  {
    for(const Cone_type& c : cones)
    {
      const std::size_t v = std::size_t(get(vim_, c.vertex));
      CGAL_precondition(v < num_vertices(tm_));
      CGAL_precondition(cone_curvature_.count(int(v)) == 0);
      if(on_border_[v]) throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is on the boundary");
      if(cut_edges_at_[v].empty())
        throw std::invalid_argument("cone at vertex " + std::to_string(v) + " is not on the cut graph");
      cone_curvature_[int(v)] = c.curvature_over_pi;
    }
  }

  // Chains: cut edges through interior non-cone vertices where the cut does not branch
  // share their transition; they are oriented so that side 1 and side 2 agree along the
  // chain. Then one crossing per (chain, first wedge, second wedge).
  void find_chains()
  {
    auto passes_through = [&](int v) {
      return !on_border_[std::size_t(v)] && cut_edges_at_[std::size_t(v)].size() == 2 && cone_curvature_.count(v) == 0;
    };
    int chains = 0;
    for(std::size_t start = 0; start < cut_edges_.size(); ++start)
    {
      if(cut_edges_[start].chain >= 0) continue;
      const int chain = chains++;
      cut_edges_[start].chain = chain;
      std::vector<int> stack{int(start)};
      while(!stack.empty())
      {
        const Cut_edge c = cut_edges_[std::size_t(stack.back())];
        stack.pop_back();
        for(int v : {c.a, c.b})
        {
          if(!passes_through(v)) continue;
          for(int other : cut_edges_at_[std::size_t(v)])
          {
            Cut_edge& d = cut_edges_[std::size_t(other)];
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
    report_.transitions = std::size_t(chains);
    chain_turns_.assign(std::size_t(chains), 0);
    for(const Cut_edge& c : cut_edges_) chain_turns_[std::size_t(c.chain)] = c.quarter_turns;

    std::map<std::array<int, 3>, int> seen;
    for(const Cut_edge& c : cut_edges_)
      for(const auto& pair : {std::make_pair(c.first_a, c.second_a), std::make_pair(c.first_b, c.second_b)})
        if(seen.emplace(std::array<int, 3>{c.chain, pair.first, pair.second}, 1).second)
          crossings_.push_back({c.chain, pair.first, pair.second});
  }

  // The seam defect of a set of wedge coordinates.
  double seam_defect(const std::vector<Vec>& x) const
  {
    double worst = 0;
    for(const Cut_edge& c : cut_edges_)
    {
      const Vec ta = x[c.second_a] - rotate_quarter_turns(c.quarter_turns, x[c.first_a]);
      const Vec tb = x[c.second_b] - rotate_quarter_turns(c.quarter_turns, x[c.first_b]);
      const Vec mean = 0.5 * (ta + tb);
      const Vec t(std::round(mean.x()), std::round(mean.y()));
      worst = std::max({worst, (ta - t).norm(), (tb - t).norm()});
    }
    return worst;
  }

  // The faces: corner wedges and the input triangles.
  void collect_faces()
  {
    faces_.reserve(num_faces(tm_));
    for(auto f : faces(tm_))
    {
      Face_data d;
      const halfedge_descriptor h0 = halfedge(f, tm_), h1 = next(h0, tm_), h2 = next(h1, tm_);
      d.wedge = {wedge_of(h0), wedge_of(h1), wedge_of(h2)};
      std::array<Vec, 3> shape{{old_[d.wedge[0]], old_[d.wedge[1]], old_[d.wedge[2]]}};
      double twice_area = signed_twice_area(shape);
      if(twice_area == 0) throw std::invalid_argument("the layout has a triangle of zero area");
      if(twice_area < 0)
      {
        ++report_.flipped_triangles_before;
        unfold(shape);
        twice_area = -twice_area;
      }
      d.area = 0.5 * twice_area;
      // Gradient of the barycentric coordinate of corner k: perpendicular of the opposite side.
      for(int k = 0; k < 3; ++k)
      {
        const Vec& a = shape[std::size_t((k + 1) % 3)];
        const Vec& b = shape[std::size_t((k + 2) % 3)];
        d.gradient[k] = Vec(a.y() - b.y(), b.x() - a.x()) / twice_area;
      }
      faces_.push_back(d);
    }
  }

  static double signed_twice_area(const std::array<Vec, 3>& p)
  {
    return (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
  }

  // A triangle folded in the input layout (a sliver that the conformal map turned over) is
  // fitted to its mirror image across its longest side instead: the same side lengths, the
  // right orientation, its corner opposite that side on the other side of it.
  static void unfold(std::array<Vec, 3>& p)
  {
    std::size_t k = 0; // the corner opposite the longest side
    for(std::size_t i = 1; i < 3; ++i)
      if((p[(i + 1) % 3] - p[(i + 2) % 3]).squaredNorm() > (p[(k + 1) % 3] - p[(k + 2) % 3]).squaredNorm()) k = i;
    const Vec a = p[(k + 1) % 3], side = (p[(k + 2) % 3] - a).normalized();
    const Vec r = p[k] - a;
    p[k] = a + 2 * r.dot(side) * side - r;
  }

  // The row `coefficient^T p = 0` of an affine point p; false when it has no unknowns left
  // and does not hold.
  bool add_row(const Affine_point& p, const Vec& coefficient)
  {
    Row row;
    for(const auto& [block, matrix] : p.terms)
    {
      const Eigen::RowVector2d c = coefficient.transpose() * matrix;
      for(int i = 0; i < 2; ++i)
        if(c[i] != 0) row.emplace_back(2 * block + i, c[i]);
    }
    const double value = -coefficient.dot(p.constant);
    if(row.empty()) return std::abs(value) <= 1e-9 * std::max(1.0, extent_);
    rows_.push_back(std::move(row));
    row_value_.push_back(value);
    return true;
  }
  void add_rows(const Affine_point& p)
  {
    if(!add_row(p, Vec(1, 0)) || !add_row(p, Vec(0, 1)))
      throw Seamless_layout_error("the seamless correction cannot be solved: its constraints are inconsistent");
  }

  // The reduced unknowns, in blocks of two coordinates: the transitions and the gauge are
  // substituted. Around every vertex a walk over its crossings expresses each wedge by the
  // first wedge of the vertex and the translations of the crossings walked (one wedge stays
  // where it is: the gauge). A translation first met where the crossings around a vertex
  // close up (at a cone or a branching of the cut graph) is defined by that crossing; a
  // crossing that closes up with its translation known already stays a linear row.
  void reduce()
  {
    const std::size_t nw = cut_.number_of_wedges();
    const std::size_t gauge = gauge_wedge();
    wedge_point_.assign(nw, Affine_point());
    translation_point_.assign(chain_turns_.size(), Affine_point());
    std::vector<char> known(nw, 0), translation_known(chain_turns_.size(), 0);
    auto translation = [&](int chain) -> const Affine_point& {
      if(!translation_known[std::size_t(chain)])
      {
        translation_point_[std::size_t(chain)] = Affine_point::variable(blocks_++);
        translation_known[std::size_t(chain)] = 1;
      }
      return translation_point_[std::size_t(chain)];
    };
    // The crossings by vertex (the wedges of a vertex are consecutive).
    std::vector<int> order(crossings_.size());
    for(std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return crossings_[std::size_t(i)].first < crossings_[std::size_t(j)].first; });
    std::size_t next_crossing = 0;
    std::vector<int> pending;
    for(std::size_t begin = 0, end = 0; begin < nw; begin = end)
    {
      while(end < nw && cut_.wedge_vertex[end] == cut_.wedge_vertex[begin]) ++end;
      pending.clear();
      while(next_crossing < order.size() && std::size_t(crossings_[std::size_t(order[next_crossing])].first) < end)
        pending.push_back(order[next_crossing++]);
      wedge_point_[begin] = begin == gauge ? Affine_point::fixed(old_[gauge]) : Affine_point::variable(blocks_++);
      known[begin] = 1;
      while(!pending.empty())
      {
        bool progress = false;
        for(std::size_t i = 0; i < pending.size();)
        {
          const Seam_crossing& s = crossings_[std::size_t(pending[i])];
          const std::size_t first = std::size_t(s.first), second = std::size_t(s.second), chain = std::size_t(s.chain);
          const Eigen::Matrix2d R = quarter_turn_matrix(chain_turns_[chain]);
          if(known[first] && known[second])
          {
            // second - R first - t = 0 closes up.
            Affine_point closing = wedge_point_[second];
            closing.add(-R, wedge_point_[first]);
            if(!translation_known[chain])
            {
              translation_point_[chain] = closing;
              translation_known[chain] = 1;
            }
            else
            {
              closing.add(-Eigen::Matrix2d::Identity(), translation_point_[chain]);
              add_rows(closing);
            }
          }
          else if(known[first])
          {
            Affine_point p = translation(s.chain);
            wedge_point_[second] = p.add(R, wedge_point_[first]);
            known[second] = 1;
          }
          else if(known[second])
          {
            Affine_point p;
            p.add(R.transpose(), wedge_point_[second]).add(-R.transpose(), translation(s.chain));
            wedge_point_[first] = p;
            known[first] = 1;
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
          const std::size_t first = std::size_t(crossings_[std::size_t(pending.front())].first);
          wedge_point_[first] = Affine_point::variable(blocks_++);
          known[first] = 1;
        }
      }
      for(std::size_t w = begin; w < end; ++w)
        if(!known[w])
        {
          wedge_point_[w] = Affine_point::variable(blocks_++);
          known[w] = 1;
        }
    }
  }

  // The gauge: a wedge off the cut graph. A cone held there could reach its half-integer
  // point only by the free translation of the whole layout, which the other cones need too.
  std::size_t gauge_wedge() const
  {
    for(std::size_t w = 0; w < cut_.number_of_wedges(); ++w)
    {
      const int v = cut_.wedge_vertex[w];
      if(cut_edges_at_[std::size_t(v)].empty() && cone_curvature_.count(v) == 0) return w;
    }
    return 0;
  }

  // Every boundary edge keeps its input direction.
  void add_boundary_rows()
  {
    for(auto h : halfedges(tm_))
    {
      if(is_border(h, tm_) || !is_border(opposite(h, tm_), tm_)) continue;
      Boundary_edge b{wedge_of(prev(h, tm_)), wedge_of(h), Vec::Zero()};
      b.direction = (old_[b.to] - old_[b.from]).normalized();
      boundary_edges_.push_back(b);
      Affine_point difference = wedge_point_[b.to];
      difference.add(-Eigen::Matrix2d::Identity(), wedge_point_[b.from]);
      if(!add_row(difference, Vec(b.direction.y(), -b.direction.x())))
        throw Seamless_layout_error("the seamless correction cannot be solved: its constraints are inconsistent");
    }
  }

  // The integer targets: the cones of odd curvature (+pi on an edge midpoint, -pi on a cell
  // centre or a grid vertex) and the translation of every chain. A cone of curvature a
  // multiple of 2 pi needs none: the transitions around it are translations.
  void collect_targets()
  {
    std::vector<int> first_wedge(num_vertices(tm_), -1);
    for(std::size_t w = cut_.number_of_wedges(); w-- > 0;) first_wedge[std::size_t(cut_.wedge_vertex[w])] = int(w);
    for(const auto& [v, k] : cone_curvature_)
    {
      if(k % 2 == 0) continue;
      const int wedge = first_wedge[std::size_t(v)];
      cone_targets_.push_back({int(2 * component_point_.size()), wedge, k > 0 ? 1 : 0, Eigen::Matrix2d::Identity()});
      component_point_.push_back(&wedge_point_[std::size_t(wedge)]);
    }
    for(std::size_t c = 0; c < chain_turns_.size(); ++c)
    {
      translation_targets_.push_back(
        {int(2 * component_point_.size()), -1, -1, Eigen::Matrix2d::Identity() - quarter_turn_matrix(chain_turns_[c])});
      component_point_.push_back(&translation_point_[c]);
    }
    report_.cones = cone_targets_.size();
  }

  // The blocks that the coordinates of a set of wedges depend on.
  void gather(const int* wedges, int count)
  {
    local_blocks_.clear();
    for(int k = 0; k < count; ++k)
      for(const auto& term : wedge_point_[std::size_t(wedges[k])].terms)
        if(std::find(local_blocks_.begin(), local_blocks_.end(), term.first) == local_blocks_.end())
          local_blocks_.push_back(term.first);
  }

  // The constrained system on the pattern of the energy and the rows.
  Solver make_system()
  {
    auto pairs_of = [&](auto couple) {
      for(const Face_data& d : faces_)
      {
        gather(d.wedge.data(), 3);
        for(std::size_t i = 0; i < local_blocks_.size(); ++i)
          for(std::size_t j = 0; j <= i; ++j) couple(local_blocks_[i], local_blocks_[j]);
      }
    };
    return Solver(blocks_, pairs_of, rows_, traits_);
  }

  // Adds the energy 1/2 x^T H x - r^T x of the coordinates x of `count` wedges.
  void add_energy(Solver& system, const int* wedges, int count, const Eigen::MatrixXd& H, const Eigen::VectorXd& r)
  {
    // Most wedges are unknowns of their own: then the energy goes in as it is.
    int direct[3];
    bool plain = true;
    for(int k = 0; k < count && plain; ++k)
    {
      const Affine_point& p = wedge_point_[std::size_t(wedges[k])];
      plain = p.terms.size() == 1 && p.constant.isZero(0) && p.terms.front().second.isIdentity(0);
      direct[k] = plain ? p.terms.front().first : -1;
      for(int l = 0; l < k && plain; ++l) plain = direct[l] != direct[k];
    }
    if(plain)
    {
      for(int i = 0; i < 2 * count; ++i)
      {
        const int gi = 2 * direct[i / 2] + i % 2;
        force_[gi] += r[i];
        for(int j = 0; j < 2 * count; ++j)
        {
          const int gj = 2 * direct[j / 2] + j % 2;
          if(gi >= gj) system.add(gi, gj, H(i, j));
        }
      }
      return;
    }
    gather(wedges, count);
    const Eigen::Index m = 2 * Eigen::Index(local_blocks_.size());
    local_map_.setZero(2 * count, m);
    local_constant_.resize(2 * count);
    for(int k = 0; k < count; ++k)
    {
      const Affine_point& p = wedge_point_[std::size_t(wedges[k])];
      local_constant_.segment<2>(2 * k) = p.constant;
      for(const auto& [block, matrix] : p.terms)
      {
        const auto at = std::find(local_blocks_.begin(), local_blocks_.end(), block);
        const Eigen::Index b = Eigen::Index(at - local_blocks_.begin());
        local_map_.block<2, 2>(2 * k, 2 * b) = matrix;
      }
    }
    local_matrix_.noalias() = local_map_.transpose() * H * local_map_;
    local_force_.noalias() = local_map_.transpose() * (r - H * local_constant_);
    for(Eigen::Index i = 0; i < m; ++i)
    {
      const int gi = 2 * local_blocks_[std::size_t(i / 2)] + int(i % 2);
      force_[gi] += local_force_[i];
      for(Eigen::Index j = 0; j < m; ++j)
      {
        const int gj = 2 * local_blocks_[std::size_t(j / 2)] + int(j % 2);
        if(gi >= gj) system.add(gi, gj, local_matrix_(i, j));
      }
    }
  }

  // The distortion energy with the current face weights: per face,
  // area * (|anti|^2 + w_r rot^2 + w_s (scale - 1)^2), with the Jacobian
  // J = sum_k w_k grad_k^T; anti = ((a-d)/2, (b+c)/2), rot = (c-b)/2, scale = (a+d)/2.
  void assemble_energy(Solver& system)
  {
    system.clear();
    force_.setZero(system.size());
    Eigen::MatrixXd H(6, 6);
    Eigen::VectorXd r(6);
    double diagonal_scale = 0;
    const double weights[4] = {1.0, 1.0, parameters_.rotation_weight, parameters_.scale_weight};
    const double targets[4] = {0, 0, 0, 1};
    for(std::size_t f = 0; f < faces_.size(); ++f)
    {
      const Face_data& d = faces_[f];
      const double A = d.area * face_weight_[f];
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
      add_energy(system, d.wedge.data(), 3, H, r);
    }
    // The energy does not see translations; the gauge fixes them, and a tiny pull towards
    // the input keeps the system regular should the cut disconnect the mesh.
    if(!(diagonal_scale > 0)) diagonal_scale = 1;
    const Eigen::MatrixXd pull = 1e-12 * diagonal_scale * Eigen::MatrixXd::Identity(2, 2);
    for(std::size_t w = 0; w < cut_.number_of_wedges(); ++w)
    {
      const int wedge = int(w);
      add_energy(system, &wedge, 1, pull, pull * old_[w]);
    }
  }

  // The minimiser of the energy with the integer targets rounded, as wedge coordinates.
  void solve_rounded(Solver& system)
  {
    if(!system.factorize(1e4)) throw Seamless_layout_error("the seamless correction cannot be solved");
    Grid_rounding<Solver> rounding(system, component_point_);
    const double residual = rounding.solve_minimiser(force_, row_value_, cone_targets_);
    // Not down to round-off: the boundary rows are nearly dependent, and kept by the penalty.
    report_.boundary_directions_exact = residual <= 1e-10;
    rounding.round_cones(cone_targets_, parameters_.max_rounding_combinations);
    report_.rounded_translations = rounding.round_translations(translation_targets_, 1e-9 * std::max(1.0, extent_));
    solution_ = rounding.solution();
    shift_ = rounding.shift();
    set_corrected();
  }

  void set_corrected()
  {
    corrected_.assign(cut_.number_of_wedges(), Vec::Zero());
    for(std::size_t w = 0; w < corrected_.size(); ++w) corrected_[w] = wedge_point_[w].value(solution_) + shift_;
  }

  // The rounding decides through the Schur complement of the targets, whose conditioning
  // the unfolding rounds degrade (they stiffen the energy between nearby cones): targets
  // that the others determine then come out near their integers, not at them, and the grid
  // tears. So the solution is solved once more with every target held at its rounded value
  // by a row of the sparse system, exact up to its round-off when the values are consistent.
  void hold_rounded_targets()
  {
    const std::size_t rows = rows_.size();
    auto hold = [&](const Grid_target& t, const Vec& value) {
      Affine_point p = *component_point_[std::size_t(t.component / 2)];
      p.constant -= value - t.gamma * shift_;
      if(!add_row(p, Vec(1, 0)) || !add_row(p, Vec(0, 1)))
        throw Seamless_layout_error("the seamless correction cannot be solved: its integer constraints are inconsistent");
    };
    for(const Grid_target& t : cone_targets_)
      hold(t, nearest_half_integer_point(corrected_[std::size_t(t.wedge)], t.parity));
    for(const Grid_target& t : translation_targets_)
    {
      const Vec value = component_point_[std::size_t(t.component / 2)]->value(solution_) + t.gamma * shift_;
      hold(t, Vec(std::round(value.x()), std::round(value.y())));
    }
    Solver system = make_system();
    assemble_energy(system);
    if(!system.factorize(1e4)) throw Seamless_layout_error("the seamless correction cannot be solved");
    Eigen::MatrixXd z;
    double residual = 0;
    const Eigen::MatrixXd values = Eigen::Map<const Eigen::VectorXd>(row_value_.data(), Eigen::Index(row_value_.size()));
    if(!system.solve(force_, values, z, residual)) throw Seamless_layout_error("the seamless correction cannot be solved");
    solution_ = z.col(0);
    set_corrected();
    rows_.resize(rows);
    row_value_.resize(rows);
  }

  // Where the correction folds triangles, the weights of those triangles and of their
  // neighbours grow tenfold, up to `max_face_weight`: beyond it the stiffness of the system,
  // not the weights, decides its solve, which loses the accuracy the rounding of the targets
  // needs (the grid tore). Returns false when nothing folds or no weight can grow.
  bool raise_weights_at_folds()
  {
    constexpr double max_face_weight = 1e4;
    std::vector<char> at_fold(corrected_.size(), 0);
    bool folded = false;
    for(std::size_t f = 0; f < faces_.size(); ++f)
    {
      if(!is_folded(f)) continue;
      folded = true;
      for(int w : faces_[f].wedge) at_fold[std::size_t(w)] = 1;
    }
    if(!folded) return false;
    bool raised = false;
    for(std::size_t f = 0; f < faces_.size(); ++f)
      for(int w : faces_[f].wedge)
        if(at_fold[std::size_t(w)])
        {
          raised = raised || face_weight_[f] < max_face_weight;
          face_weight_[f] = std::min(10 * face_weight_[f], max_face_weight);
          break;
        }
    return raised;
  }

  // The unfolding rounds. The correction minimises a quadratic distortion, which does not
  // prevent folds: typically the small triangles around a -pi cone, whose layout scale goes
  // to zero at the cone, fold when the cone moves to its half-integer point. Their weights
  // grow and the correction is solved again, at most `max_unfolding_rounds` times.
  void solve()
  {
    face_weight_.assign(faces_.size(), 1.0);
    {
      Solver system = make_system();
      for(std::size_t round = 0;; ++round)
      {
        assemble_energy(system);
        solve_rounded(system);
        report_.unfolding_rounds = round;
        if(round == parameters_.max_unfolding_rounds || !raise_weights_at_folds()) break;
      }
    }
    if(!(seam_defect(corrected_) <= 1e-10 * std::max(1.0, extent_))) hold_rounded_targets();
    rows_ = std::vector<Row>(); // release
    untangle_folds();
  }

  // The stars of the wedges, and the wedges of each vertex that may move, for the untangling.
  struct Untangling_stars
  {
    std::vector<std::vector<int>> of_wedge; // the faces around each
    std::vector<std::vector<std::pair<int, int>>> wedges_of_vertex; // from `wedge_turns()`
  };

  bool is_folded(std::size_t f) const
  {
    const auto& w = faces_[f].wedge;
    return !(signed_twice_area({{corrected_[std::size_t(w[0])], corrected_[std::size_t(w[1])], corrected_[std::size_t(w[2])]}}) > 0);
  }

  // The folds that the unfolding rounds leave (next to the cones, typically, or where the
  // conformal scale is small) are untangled locally, vertex by vertex. Vertices off the
  // boundary and the cones move; the wedges of a vertex on the cut move together, each by the
  // move of the first turned by the transitions between them, so the layout stays seamless
  // and the targets stay where they are.
  void untangle_folds()
  {
    std::size_t first_fold = 0;
    while(first_fold < faces_.size() && !is_folded(first_fold)) ++first_fold;
    if(first_fold == faces_.size()) return;
    Untangling_stars stars;
    stars.of_wedge.resize(corrected_.size());
    for(std::size_t f = 0; f < faces_.size(); ++f)
      for(int w : faces_[f].wedge) stars.of_wedge[std::size_t(w)].push_back(int(f));
    stars.wedges_of_vertex = wedge_turns();
    move_into_kernels(stars, first_fold);
  }

  // Up to `max_untangling_sweeps` sweeps: a vertex of a folded triangle moves to the centroid
  // of the kernel of its star, from where none of its triangles folds; when that kernel is
  // empty, towards the centroid of its neighbours, or part of the way, if that leaves fewer of
  // its triangles folded.
  void move_into_kernels(const Untangling_stars& stars, std::size_t first_fold)
  {
    auto folds_at = [&](const std::vector<std::pair<int, int>>& wedges) {
      std::size_t n = 0;
      for(const auto& wt : wedges)
        for(int f : stars.of_wedge[std::size_t(wt.first)]) n += is_folded(std::size_t(f)) ? 1 : 0;
      return n;
    };
    std::vector<Vec> before;
    std::vector<std::array<Vec, 2>> opposite_sides;
    for(std::size_t sweep = 0; sweep < parameters_.max_untangling_sweeps; ++sweep)
    {
      bool moved = false, any_fold = false;
      for(std::size_t f = first_fold; f < faces_.size(); ++f)
      {
        if(!is_folded(f)) continue;
        any_fold = true;
        for(int corner : faces_[f].wedge)
        {
          const auto& wedges = stars.wedges_of_vertex[std::size_t(cut_.wedge_vertex[std::size_t(corner)])];
          if(wedges.empty()) continue; // on the boundary or a cone
          const Vec move = untangling_move(wedges, stars.of_wedge, opposite_sides);
          before.clear();
          for(const auto& wt : wedges) before.push_back(corrected_[std::size_t(wt.first)]);
          const std::size_t folds_before = folds_at(wedges);
          bool better = false;
          for(double step = 1; step > 0.1 && !better; step /= 2)
          {
            move_vertex(wedges, before, step * move);
            better = folds_at(wedges) < folds_before;
          }
          if(better)
          {
            moved = true;
            ++report_.untangled_vertices;
          }
          else
            move_vertex(wedges, before, Vec::Zero());
        }
      }
      if(!any_fold || !moved) break;
      first_fold = 0;
    }
  }

  // The wedges of a vertex to `from` (their positions) plus `move` given in the chart of the
  // first, turned into the chart of each.
  void move_vertex(const std::vector<std::pair<int, int>>& wedges, const std::vector<Vec>& from, const Vec& move)
  {
    for(std::size_t i = 0; i < wedges.size(); ++i)
      corrected_[std::size_t(wedges[i].first)] = from[i] + rotate_quarter_turns(wedges[i].second, move);
  }

  // The move of a vertex with `wedges` (from `wedge_turns()`), in the chart of its first
  // wedge: to the centroid of the kernel of its star, or when the kernel is empty to the
  // centroid of its neighbours.
  Vec untangling_move(const std::vector<std::pair<int, int>>& wedges, const std::vector<std::vector<int>>& star,
                      std::vector<std::array<Vec, 2>>& opposite_sides) const
  {
    opposite_sides.clear();
    Vec neighbour_sum = Vec::Zero();
    for(const auto& [w, turns] : wedges)
      for(int g : star[std::size_t(w)])
      {
        const auto& corners = faces_[std::size_t(g)].wedge;
        const int k = int(std::find(corners.begin(), corners.end(), w) - corners.begin());
        std::array<Vec, 2> side;
        for(int i = 0; i < 2; ++i)
          side[std::size_t(i)] = rotate_quarter_turns(-turns, corrected_[std::size_t(corners[std::size_t((k + 1 + i) % 3)])] -
                                                                  corrected_[std::size_t(w)]);
        neighbour_sum += side[0] + side[1];
        opposite_sides.push_back(side);
      }
    Vec move;
    if(star_kernel_centroid(opposite_sides, move)) return move;
    return neighbour_sum / double(2 * opposite_sides.size());
  }

  // Per vertex off the boundary and the cones, its wedges with the quarter turns of the
  // transition from its first wedge to each (found through the crossings at the vertex);
  // none for the others.
  std::vector<std::vector<std::pair<int, int>>> wedge_turns() const
  {
    std::vector<std::vector<std::pair<int, int>>> wedges(num_vertices(tm_));
    std::vector<int> turns(cut_.number_of_wedges(), 0);
    std::vector<char> reached(cut_.number_of_wedges(), 0);
    std::vector<std::vector<const Seam_crossing*>> crossings_at(num_vertices(tm_));
    for(const Seam_crossing& c : crossings_) crossings_at[std::size_t(cut_.wedge_vertex[std::size_t(c.first)])].push_back(&c);
    std::vector<std::size_t> wedge_count(num_vertices(tm_), 0);
    for(int v : cut_.wedge_vertex) ++wedge_count[std::size_t(v)];
    for(std::size_t w = 0; w < cut_.number_of_wedges(); ++w)
    {
      const std::size_t v = std::size_t(cut_.wedge_vertex[w]);
      if(on_border_[v] || cone_curvature_.count(int(v)) || !wedges[v].empty()) continue;
      reached[w] = 1;
      std::vector<std::pair<int, int>>& list = wedges[v];
      list.emplace_back(int(w), 0);
      for(bool grew = true; grew;) // the crossings at v join its wedges, in any order
      {
        grew = false;
        for(const Seam_crossing* c : crossings_at[v])
        {
          const int a = c->first, b = c->second, k = chain_turns_[std::size_t(c->chain)];
          if(reached[std::size_t(a)] == reached[std::size_t(b)]) continue;
          if(reached[std::size_t(a)]) turns[std::size_t(b)] = turns[std::size_t(a)] + k;
          else turns[std::size_t(a)] = turns[std::size_t(b)] - k;
          const int fresh = reached[std::size_t(a)] ? b : a;
          reached[std::size_t(fresh)] = 1;
          list.emplace_back(fresh, turns[std::size_t(fresh)]);
          grew = true;
        }
      }
      if(list.size() != wedge_count[v]) list.clear(); // wedges the crossings do not join: it stays
    }
    return wedges;
  }

  // The measures of the report.
  void measure()
  {
    report_.max_seam_defect = seam_defect(corrected_);
    if(!(report_.max_seam_defect <= 1e-6 * std::max(1.0, extent_)))
      throw Seamless_layout_error("the seamless correction leaves the grid discontinuous across the cut (seam defect " +
                                  std::to_string(report_.max_seam_defect) +
                                  " grid units): its integer constraints are inconsistent");
    for(const Grid_target& t : cone_targets_)
    {
      const Vec p = corrected_[std::size_t(t.wedge)];
      report_.max_cone_offset = std::max(report_.max_cone_offset, (p - nearest_half_integer_point(p, t.parity)).norm());
    }
    for(const Boundary_edge& e : boundary_edges_)
    {
      const Vec d = corrected_[e.to] - corrected_[e.from];
      const double change = std::abs(std::atan2(d.x() * e.direction.y() - d.y() * e.direction.x(), d.dot(e.direction)));
      report_.max_boundary_direction_change = std::max(report_.max_boundary_direction_change, change);
    }
    for(std::size_t w = 0; w < corrected_.size(); ++w)
      report_.max_displacement = std::max(report_.max_displacement, (corrected_[w] - old_[w]).norm());
    double weighted = 0, total_area = 0;
    for(const Face_data& d : faces_) total_area += d.area;
    report_.min_scale = faces_.empty() ? 1 : std::numeric_limits<double>::infinity();
    report_.max_scale = 0;
    for(const Face_data& d : faces_)
    {
      Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
      for(int k = 0; k < 3; ++k) J += corrected_[d.wedge[k]] * d.gradient[k].transpose();
      const double a = J(0, 0), b = J(0, 1), c = J(1, 0), e = J(1, 1);
      const double anti = std::hypot(0.5 * (a - e), 0.5 * (b + c)), similar = std::hypot(0.5 * (a + e), 0.5 * (c - b));
      const double mu = similar > 0 ? anti / similar : std::numeric_limits<double>::infinity();
      weighted += d.area * mu;
      report_.max_conformal_distortion = std::max(report_.max_conformal_distortion, mu);
      report_.max_rotation = std::max(report_.max_rotation, std::abs(std::atan2(0.5 * (c - b), 0.5 * (a + e))));
      report_.min_scale = std::min(report_.min_scale, similar);
      report_.max_scale = std::max(report_.max_scale, similar);
      const std::array<Vec, 3> corners{{corrected_[d.wedge[0]], corrected_[d.wedge[1]], corrected_[d.wedge[2]]}};
      if(signed_twice_area(corners) > 0) continue;
      ++report_.flipped_triangles;
      if(!inside_one_grid_cell(corners)) ++report_.flipped_triangles_meeting_grid_lines;
    }
    report_.mean_conformal_distortion = total_area > 0 ? weighted / total_area : 0;
  }

  // The corrected coordinates to every corner.
  void write_back()
  {
    for(auto h : halfedges(tm_))
    {
      if(is_border(h, tm_)) continue;
      const Vec& p = corrected_[std::size_t(wedge_of(h))];
      put(uv_, h, Point_2(p.x(), p.y()));
    }
  }

  const TriangleMesh& tm_;
  HalfedgeUVMap uv_;
  EdgeSeamMap seam_;
  const Seamless_layout_parameters& parameters_;
  const SolverTraits& traits_;
  const typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type vim_;
  const typename CGAL::GetInitializedHalfedgeIndexMap<TriangleMesh>::const_type him_;
  const Cut_mesh_wedges<TriangleMesh> cut_;
  Seamless_layout_report report_;

  std::vector<Vec> old_; // the input coordinates per wedge
  double extent_ = 0;    // their largest coordinate
  std::map<int, int> cone_curvature_; // by vertex index
  std::vector<Cut_edge> cut_edges_;
  std::vector<std::vector<int>> cut_edges_at_; // per vertex
  std::vector<char> on_border_;                // per vertex
  std::vector<int> chain_turns_;               // per chain: the quarter turns of its transition
  std::vector<Seam_crossing> crossings_;
  std::vector<Face_data> faces_;
  std::vector<Boundary_edge> boundary_edges_;

  // The reduction: per wedge and per chain the point as a function of the reduced
  // unknowns, in `blocks_` blocks of two; the linear rows C z = row_value.
  std::vector<Affine_point> wedge_point_, translation_point_;
  int blocks_ = 0;
  std::vector<Row> rows_;
  std::vector<double> row_value_;
  Eigen::VectorXd solution_; // the reduced unknowns of the corrected layout
  Vec shift_ = Vec::Zero();  // and its translation
  std::vector<Grid_target> cone_targets_, translation_targets_;
  std::vector<const Affine_point*> component_point_; // per pair of target components

  std::vector<double> face_weight_;
  Eigen::VectorXd force_;
  std::vector<Vec> corrected_; // the output coordinates per wedge
  // Work arrays of add_energy().
  std::vector<int> local_blocks_;
  Eigen::MatrixXd local_map_, local_matrix_;
  Eigen::VectorXd local_constant_, local_force_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_SEAMLESS_CORRECTION_H
