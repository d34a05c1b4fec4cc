// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The holonomy of a metric along the dual handle loops, the holonomy the curvature line
// field asks of them, and the Newton solve that meets both the angle sums and the loop
// holonomies.
//
// Walking a dual loop, the crossed edges turn, in the metric's development of the strip of
// faces, by the angle of the corner that the entry and exit edge of each face share: +angle
// when that corner is on the left, -angle on the right. The sum (the loop's turning) is the
// metric's holonomy; around a vertex it is the angle sum. For the grid to follow the
// field, the field must not wind against the development: across face i its line angle
// relative to the crossed edges changes by the edge angles alpha, so the development must
// turn by the nearest multiple of pi to (turning_i + alpha_exit - alpha_entry) in each
// face, in total by pi times the sum of these multiples. Around a vertex that is its cone
// angle; along a handle loop it is the constraint.
//
// With the cones fixed, the conformal metric is unique and its loop turnings are whatever
// they are: meeting them needs 2g more degrees of freedom, which only a change of the
// conformal class gives. The metric gets a deformation w of its log lengths besides the
// scale factors u, and every Newton step changes w along one direction per loop: the
// least-norm change of log lengths that turns that loop with u re-solved to keep the angle
// sums (the loop's turning gradient minus its response through u). The unknowns (u, one
// amplitude per loop) then meet the square system of n - 1 angle sums (the gauge vertex
// fixed) and 2g turnings; its Jacobian is the cotangent Laplacian bordered by 2g rows and
// columns, solved by the Schur complement with one factorization and 4g + 1 back
// substitutions per step. The loop targets are reached by continuation, in steps of at
// most 0.1 rad, because the turning is far from linear in w over a larger change. After
// every step the triangulation is flipped to the intrinsic Delaunay one of the metric,
// keeping the metric, and the loops are rerouted through the flipped quads.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HOLONOMY_CONSTRAINED_SOLVE_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HOLONOMY_CONSTRAINED_SOLVE_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>
#include <CGAL/Quasiisothermic_layout/internal/handle_loops.h>
#include <CGAL/Quasiisothermic_layout/internal/intrinsic_delaunay.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// One face of a dual loop: the corner its entry and exit edges share, and the sign with
/// which its angle turns the crossed edges (+1 when the corner is on the left of the walk).
struct Loop_turn
{
  int corner; // 3 f + k
  double sign;
};

/// The turns of `loop` on faces whose side k is `side_edge[f][k]`.
inline std::vector<Loop_turn> loop_turns(const std::vector<std::array<int, 3>>& side_edge, const Dual_loop& loop)
{
  const std::size_t m = loop.faces.size();
  std::vector<Loop_turn> turns(m);
  auto side_of = [&](int f, int e) {
    for(int k = 0; k < 3; ++k)
      if(side_edge[std::size_t(f)][std::size_t(k)] == e) return k;
    throw std::logic_error("a dual loop crosses an edge that is not a side of its face");
  };
  for(std::size_t i = 0; i < m; ++i)
  {
    const int f = loop.faces[i];
    const int entry = side_of(f, loop.edges[(i + m - 1) % m]), exit = side_of(f, loop.edges[i]);
    // Side k runs from corner k + 2 to corner k. Sides k and k + 2 share corner k + 2, which
    // is on the left when the walk enters through k: the face is counterclockwise.
    if(exit == (entry + 2) % 3) turns[i] = {3 * f + exit, 1.0};
    else turns[i] = {3 * f + entry, -1.0};
  }
  return turns;
}

/// The turning of a loop for the corner angles `corner_angle` (per corner id).
inline double loop_turning(const std::vector<Loop_turn>& turns, const std::vector<double>& corner_angle)
{
  double sum = 0;
  for(const Loop_turn& t : turns) sum += t.sign * corner_angle[std::size_t(t.corner)];
  return sum;
}

/// The turning that the field with edge line angles `edge_alpha` asks of `loop`, from the
/// input corner angles: pi times the sum over its faces of the multiple of pi nearest to
/// the face's turning plus the change of alpha from its entry to its exit edge.
/// `margin`, when given, receives the smallest distance of those ratios to a half-integer
/// (near 0 the field turns by about pi/2 in a face, and the multiple is ambiguous).
inline double field_aligned_turning(const std::vector<Loop_turn>& turns, const Dual_loop& loop,
                                    const std::vector<double>& corner_angle, const std::vector<double>& edge_alpha,
                                    double* margin = nullptr)
{
  const std::size_t m = turns.size();
  long long half_turns = 0;
  double smallest = 0.5;
  for(std::size_t i = 0; i < m; ++i)
  {
    const double change = turns[i].sign * corner_angle[std::size_t(turns[i].corner)] +
                          edge_alpha[std::size_t(loop.edges[i])] - edge_alpha[std::size_t(loop.edges[(i + m - 1) % m])];
    const double ratio = change / pi;
    const double nearest = std::round(ratio);
    half_turns += (long long)nearest;
    smallest = std::min(smallest, 0.5 - std::abs(ratio - nearest));
  }
  if(margin) *margin = smallest;
  return pi * double(half_turns);
}

/// Reroutes `loop` after the flip of edge e of `tri` (its faces keep their ids): where it
/// passed the quad of the two faces, it enters and leaves through the same sides of the
/// quad, across the new diagonal when they lie in different new faces. The loop stays in
/// its homotopy class, crossing no vertex.
inline void reroute_after_flip(Dual_loop& loop, const Intrinsic_triangulation& tri, int e)
{
  const int f = tri.face_of(tri.edge_halfedges[std::size_t(e)][0]), g = tri.face_of(tri.edge_halfedges[std::size_t(e)][1]);
  auto in_quad = [&](int face) { return face == f || face == g; };
  const std::size_t m = loop.faces.size();
  std::size_t start = 0;
  while(start < m && in_quad(loop.faces[start])) ++start;
  if(start == m) throw std::logic_error("a dual loop lies in the two faces of one edge");
  bool touches = false;
  for(int face : loop.faces) touches = touches || in_quad(face);
  if(!touches) return;
  auto has_side = [&](int face, int edge) {
    for(int k = 0; k < 3; ++k)
      if(tri.halfedge_edge[std::size_t(face)][std::size_t(k)] == edge) return true;
    return false;
  };
  Dual_loop out;
  for(std::size_t step = 0; step < m;)
  {
    const std::size_t i = (start + step) % m;
    if(!in_quad(loop.faces[i]))
    {
      out.faces.push_back(loop.faces[i]);
      out.edges.push_back(loop.edges[i]);
      ++step;
      continue;
    }
    // A run through the quad, entered across the last edge kept and left across `exit`.
    std::size_t run = 0;
    while(step + run < m && in_quad(loop.faces[(start + step + run) % m])) ++run;
    const int entry = out.edges.back(), exit = loop.edges[(start + step + run - 1) % m];
    const int first = has_side(f, entry) ? f : g, last = has_side(f, exit) ? f : g;
    if(first == last)
    {
      out.faces.push_back(first);
      out.edges.push_back(exit);
    }
    else
    {
      out.faces.insert(out.faces.end(), {first, last});
      out.edges.insert(out.edges.end(), {e, exit});
    }
    step += run;
  }
  // A loop that enters and leaves a face through the same edge steps back: cut that out.
  for(bool changed = true; changed && out.faces.size() > 2;)
  {
    changed = false;
    const std::size_t k = out.faces.size();
    for(std::size_t i = 0; i < k && !changed; ++i)
      if(out.edges[i] == out.edges[(i + 1) % k])
      {
        // faces i -> i+1 -> i+2 = i across the same edge: drop faces i+1, i+2 and those edges.
        const std::size_t a = (i + 1) % k, b = (i + 2) % k;
        std::vector<char> drop(k, 0);
        drop[a] = drop[b] = 1;
        Dual_loop kept;
        for(std::size_t j = 0; j < k; ++j)
        {
          if(drop[j]) continue;
          kept.faces.push_back(out.faces[j]);
          kept.edges.push_back(j == i ? out.edges[b] : out.edges[j]);
        }
        out = std::move(kept);
        changed = true;
      }
  }
  loop = std::move(out);
}

/// What `Holonomy_constrained_system::solve()` did.
struct Holonomy_solve_result
{
  std::size_t iterations = 0, factorizations = 0, line_search_halvings = 0;
  std::size_t flips = 0; ///< intrinsic Delaunay flips
  std::vector<double> residual_before, residual_after; ///< per loop: turning minus target
  double max_deformation = 0;  ///< largest change of a log length by the deformation
  double rms_deformation = 0;  ///< its root mean square over the edges
  double max_angle_error = 0;  ///< of the angle sums at the end
};

/// The angle sums and loop turnings of the metric with log lengths x = x0 + w + (u_i + u_j) / 2
/// on a triangulation (x0 its log lengths, w a deformation per edge), their derivatives,
/// and Newton's method on them (the file comment says why). After every step the
/// deformation goes into x0 and the triangulation is flipped to the intrinsic Delaunay one
/// of the metric, which the flips keep, the loops rerouted: the metric that meets the
/// constraints may have no triangles on the input connectivity.
///
/// The unknowns are the log scale factors u (the gauge vertex n - 1 keeps its value) and
/// the deformation w, which every Newton step changes along one direction per loop; the
/// residuals are the angle errors (target minus angle sum, at every vertex but the gauge
/// one, whose error follows from Gauss-Bonnet) and the turning errors (turning minus loop
/// target).
class Holonomy_constrained_system
{
public:
  /// Everything one evaluation gives.
  struct State
  {
    std::vector<double> angle, cot; ///< per corner
    std::vector<double> angle_error; ///< per vertex: target minus angle sum
    Eigen::VectorXd turning_error;   ///< per loop: turning minus target
    std::size_t degenerate = 0;      ///< triangles that violate the triangle inequality
    double merit = 0;                ///< squared norm of the residuals
  };

  Holonomy_constrained_system(const Intrinsic_triangulation& tri, const std::vector<double>& target,
                              const std::vector<Dual_loop>& loops, const std::vector<double>& loop_target)
    : tri_(tri), target_(target), dual_loops_(loops), loop_target_(loop_target), n_(target.size())
  {
    update_turns();
  }

  std::size_t number_of_loops() const { return loops_.size(); }
  const Intrinsic_triangulation& triangulation() const { return tri_; }
  const std::vector<Dual_loop>& dual_loops() const { return dual_loops_; }

  /// Takes the deformation w into the log lengths; w becomes 0.
  void take_deformation(std::vector<double>& w)
  {
    deformation_.resize(w.size(), 0.0);
    for(std::size_t e = 0; e < w.size(); ++e)
    {
      tri_.log_length[e] += w[e];
      deformation_[e] += w[e];
      w[e] = 0;
    }
  }
  void set_loop_targets(const std::vector<double>& t) { loop_target_ = t; }

  /// Takes the deformation w into the log lengths (w becomes 0), then flips the
  /// triangulation to the intrinsic Delaunay one of the metric with u, keeping the metric
  /// (each new edge as long as in its flat quad; the fixed edges stay), rerouting the loops.
  /// Every triangle must satisfy the triangle inequality. Returns the number of flips.
  std::size_t flip_to_delaunay(const std::vector<double>& u, std::vector<double>& w)
  {
    take_deformation(w);
    const std::size_t flips = tri_.make_delaunay(
      u, [this](int e) {
        for(Dual_loop& loop : dual_loops_) reroute_after_flip(loop, tri_, e);
      },
      true);
    if(flips > 0) update_turns();
    return flips;
  }

  /// The state at (u, w).
  void evaluate(const std::vector<double>& u, const std::vector<double>& w, State& out) const
  {
    const std::size_t nf = tri_.number_of_faces(), nl = loops_.size();
    out.angle.assign(3 * nf, 0.0);
    out.cot.assign(3 * nf, 0.0);
    out.angle_error.assign(target_.begin(), target_.end());
    out.degenerate = 0;
    std::array<double, 3> x, angle, cot;
    for(std::size_t f = 0; f < nf; ++f)
    {
      const auto& cv = tri_.corner_vertex[f];
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t e = edge_opposite(f, k);
        x[std::size_t(k)] = tri_.log_length[e] + w[e] +
                            0.5 * (u[std::size_t(cv[std::size_t((k + 1) % 3)])] + u[std::size_t(cv[std::size_t((k + 2) % 3)])]);
      }
      const double m = std::max(x[0], std::max(x[1], x[2]));
      const std::array<double, 3> l{std::exp(x[0] - m), std::exp(x[1] - m), std::exp(x[2] - m)};
      if(!triangle_angles_from_lengths(l, angle, cot)) ++out.degenerate;
      for(int k = 0; k < 3; ++k)
      {
        out.angle[3 * f + std::size_t(k)] = angle[std::size_t(k)];
        out.cot[3 * f + std::size_t(k)] = cot[std::size_t(k)];
        out.angle_error[std::size_t(cv[std::size_t(k)])] -= angle[std::size_t(k)];
      }
    }
    out.turning_error.resize(Eigen::Index(nl));
    for(std::size_t l = 0; l < nl; ++l) out.turning_error[Eigen::Index(l)] = loop_turning(loops_[l], out.angle) - loop_target_[l];
    out.merit = out.turning_error.squaredNorm();
    for(std::size_t i = 0; i + 1 < n_; ++i) out.merit += out.angle_error[i] * out.angle_error[i];
  }

  /// The largest angle error (the gauge vertex left out).
  double max_angle_error(const State& s) const
  {
    double m = 0;
    for(std::size_t i = 0; i + 1 < n_; ++i) m = std::max(m, std::abs(s.angle_error[i]));
    return m;
  }
  static double max_turning_error(const State& s)
  {
    return s.turning_error.size() ? s.turning_error.cwiseAbs().maxCoeff() : 0.0;
  }

  /// The cotangent weights of the edges: the Hessian of the angle errors in u is their
  /// Laplacian.
  std::vector<double> edge_weights(const State& s) const
  {
    std::vector<double> w(tri_.number_of_edges(), 0.0);
    for(std::size_t f = 0; f < tri_.number_of_faces(); ++f)
      for(int k = 0; k < 3; ++k) w[edge_opposite(f, k)] += 0.5 * s.cot[3 * f + std::size_t(k)];
    return w;
  }

  /// The derivatives of the angle errors along a change `dx` of the log lengths (per edge).
  Eigen::VectorXd angle_errors_along(const State& s, const std::vector<double>& dx) const
  {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(Eigen::Index(n_));
    for(std::size_t f = 0; f < tri_.number_of_faces(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        double d = 0;
        for(int j = 0; j < 3; ++j) d += angle_derivative(s, f, k, j) * dx[edge_opposite(f, j)];
        r[Eigen::Index(tri_.corner_vertex[f][std::size_t(k)])] -= d;
      }
    return r;
  }

  /// The gradient of the turning of loop l in the log lengths (per edge).
  std::vector<double> turning_gradient(const State& s, std::size_t l) const
  {
    std::vector<double> g(tri_.number_of_edges(), 0.0);
    for(const Loop_turn& t : loops_[l])
    {
      const std::size_t f = std::size_t(t.corner / 3);
      for(int j = 0; j < 3; ++j) g[edge_opposite(f, j)] += t.sign * angle_derivative(s, f, t.corner % 3, j);
    }
    return g;
  }

  /// The gradient of the turning of loop l in u: each log length moves by half of the u of
  /// its ends.
  Eigen::VectorXd turning_gradient_in_u(const State& s, std::size_t l) const
  {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(Eigen::Index(n_));
    for(const Loop_turn& t : loops_[l])
    {
      const std::size_t f = std::size_t(t.corner / 3);
      for(int j = 0; j < 3; ++j)
      {
        // Side j joins corners j + 1 and j + 2.
        const double d = 0.5 * t.sign * angle_derivative(s, f, t.corner % 3, j);
        c[Eigen::Index(tri_.corner_vertex[f][std::size_t((j + 1) % 3)])] += d;
        c[Eigen::Index(tri_.corner_vertex[f][std::size_t((j + 2) % 3)])] += d;
      }
    }
    return c;
  }

  /// The Jacobian of the residuals applied to (du, dw): the derivatives of the angle errors
  /// (at every vertex) and of the turning errors.
  std::pair<Eigen::VectorXd, Eigen::VectorXd> jacobian_times(const State& s, const std::vector<double>& du,
                                                             const std::vector<double>& dw) const
  {
    std::vector<double> dx(dw);
    for(std::size_t e = 0; e < dx.size(); ++e)
      dx[e] += 0.5 * (du[std::size_t(tri_.edge_vertices[e][0])] + du[std::size_t(tri_.edge_vertices[e][1])]);
    Eigen::VectorXd turning(Eigen::Index(loops_.size()));
    for(std::size_t l = 0; l < loops_.size(); ++l)
    {
      const std::vector<double> g = turning_gradient(s, l);
      turning[Eigen::Index(l)] = std::inner_product(g.begin(), g.end(), dx.begin(), 0.0);
    }
    return {angle_errors_along(s, dx), turning};
  }

  /// The deformation directions of least norm at `s`, with `traits` holding the factorized
  /// Hessian: d_l is the gradient, in the log lengths, of the turning of loop l with u
  /// re-solved to keep the angle sums (the turning gradient minus its response through u,
  /// g_l - (dR/dx)^T H^-1 c_l). It spreads over the surface; the conformal part of a
  /// deformation, which u would undo, is left out. Returns false when a solve fails.
  template <class SolverTraits>
  bool least_norm_directions(SolverTraits& traits, const State& s, std::vector<std::vector<double>>& directions) const
  {
    const std::vector<double> weight = edge_weights(s);
    directions.resize(loops_.size());
    for(std::size_t l = 0; l < loops_.size(); ++l)
    {
      Eigen::VectorXd z;
      if(!solve_hessian(traits, turning_gradient_in_u(s, l), z)) return false;
      std::vector<double> d = turning_gradient(s, l);
      // -(dR/dx)^T z: the angle error at a corner's vertex falls by the corner's angle.
      for(std::size_t f = 0; f < tri_.number_of_faces(); ++f)
        for(int k = 0; k < 3; ++k)
          for(int j = 0; j < 3; ++j)
            d[edge_opposite(f, j)] += z[Eigen::Index(tri_.corner_vertex[f][std::size_t(k)])] * angle_derivative(s, f, k, j);
      // Least norm in the metric diag(1 + w_e^2): an edge whose angles move fast (a large
      // cotangent weight w_e, next to a sliver) changes less, where the turnings are least
      // linear.
      for(std::size_t e = 0; e < d.size(); ++e) d[e] /= 1 + weight[e] * weight[e];
      directions[l] = std::move(d);
    }
    return true;
  }

  /// Newton's method from (u, w): every step factorizes the Hessian, takes the least-norm
  /// directions there and solves for (du, the amplitudes of the directions) by the Schur
  /// complement, then backtracks on the merit. `u` and `w` are the result.
  /// \throws std::runtime_error with the reason when the tolerance is not reached
  template <class SolverTraits>
  Holonomy_solve_result solve(SolverTraits& traits, std::vector<double>& u, std::vector<double>& w, double tolerance,
                              std::size_t max_iterations)
  {
    const std::size_t nl = loops_.size(), ne = tri_.number_of_edges();
    Holonomy_solve_result result;
    State current, trial;
    evaluate(u, w, current);
    for(std::size_t l = 0; l < nl; ++l) result.residual_before.push_back(current.turning_error[Eigen::Index(l)]);
    if(current.degenerate == 0)
    {
      result.flips += flip_to_delaunay(u, w);
      evaluate(u, w, current);
    }
    std::vector<double> candidate_u(n_), candidate_w(ne);
    std::vector<std::vector<double>> directions;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error("the conformal solve with holonomy constraints " + why + " after " +
                               std::to_string(result.iterations) + " Newton steps (angle error " +
                               std::to_string(max_angle_error(current)) + " rad, holonomy error " +
                               std::to_string(max_turning_error(current)) + " rad)");
    };
    while(max_angle_error(current) > tolerance || max_turning_error(current) > tolerance)
    {
      if(result.iterations >= max_iterations) fail("did not converge");
      ++result.iterations;
      if(!factor_conformal_hessian(traits, tri_.edge_vertices, edge_weights(current), n_, result.factorizations))
        fail("could not factorize the Hessian");
      if(!least_norm_directions(traits, current, directions)) fail("could not solve with the Hessian");
      // H du + B a = -angle errors, C du + D a = -turning errors for the amplitudes a: B's
      // columns are the angle errors along each direction, C's rows the turning gradients in
      // u, D the turning gradients along the directions.
      Eigen::VectorXd y, column;
      if(!solve_hessian(traits, -Eigen::Map<const Eigen::VectorXd>(current.angle_error.data(), Eigen::Index(n_)), y))
        fail("could not solve with the Hessian");
      Eigen::MatrixXd X = Eigen::MatrixXd::Zero(Eigen::Index(n_), Eigen::Index(nl));
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(Eigen::Index(nl), Eigen::Index(n_));
      Eigen::MatrixXd D = Eigen::MatrixXd::Zero(Eigen::Index(nl), Eigen::Index(nl));
      for(std::size_t l = 0; l < nl; ++l)
      {
        if(!solve_hessian(traits, angle_errors_along(current, directions[l]), column)) fail("could not solve with the Hessian");
        X.col(Eigen::Index(l)) = column;
        C.row(Eigen::Index(l)) = turning_gradient_in_u(current, l).transpose();
        const std::vector<double> g = turning_gradient(current, l);
        for(std::size_t m = 0; m < nl; ++m)
          D(Eigen::Index(l), Eigen::Index(m)) = std::inner_product(g.begin(), g.end(), directions[m].begin(), 0.0);
      }
      Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(Eigen::Index(nl));
      if(nl > 0)
      {
        // The deformations' effect on the turnings is the difference of two terms; where it
        // cancels down to their round-off (a flat torus has no holonomy to change), no
        // deformation can meet the targets.
        const Eigen::MatrixXd response = C * X, schur = D - response;
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(schur);
        if(svd.singularValues().minCoeff() <= 1e-9 * (D.norm() + response.norm()))
          fail("found loop holonomies that no deformation changes");
        amplitude = schur.fullPivLu().solve(-current.turning_error - C * y);
      }
      const Eigen::VectorXd du = y - X * amplitude;
      if(!amplitude.allFinite() || !du.allFinite()) fail("found a singular holonomy system");

      // Backtracking on the merit, for which the Newton step is a descent direction.
      double t = 1;
      bool accepted = false;
      std::size_t degenerate_trials = 0;
      for(int halving = 0; halving < 40 && !accepted; ++halving)
      {
        for(std::size_t i = 0; i < n_; ++i) candidate_u[i] = u[i] + t * du[Eigen::Index(i)];
        for(std::size_t e = 0; e < ne; ++e)
        {
          candidate_w[e] = w[e];
          for(std::size_t l = 0; l < nl; ++l) candidate_w[e] += t * amplitude[Eigen::Index(l)] * directions[l][e];
        }
        evaluate(candidate_u, candidate_w, trial);
        accepted = trial.degenerate == 0 && std::isfinite(trial.merit) && trial.merit <= (1 - 1e-4 * t) * current.merit;
        if(trial.degenerate > 0) ++degenerate_trials;
        if(!accepted)
        {
          t *= 0.5;
          ++result.line_search_halvings;
        }
      }
      if(!accepted)
      {
        // At round-off the merit no longer decreases: accept near the tolerance.
        if(max_angle_error(current) <= 100 * tolerance && max_turning_error(current) <= 100 * tolerance) break;
        fail(degenerate_trials > 0 ? "found no decrease of the residual: " + std::to_string(degenerate_trials) +
                                       " of its trial steps leave triangles that violate the triangle inequality "
                                       "next to edges that may not flip"
                                   : "found no decrease of the residual");
      }
      u.swap(candidate_u);
      w.swap(candidate_w);
      // The Delaunay triangulation of the new metric: the next step's triangles are the best
      // shaped this metric has, and fewer of them degenerate along it.
      result.flips += flip_to_delaunay(u, w);
      evaluate(u, w, current);
    }
    for(std::size_t l = 0; l < nl; ++l) result.residual_after.push_back(current.turning_error[Eigen::Index(l)]);
    double squares = 0;
    deformation_.resize(ne, 0.0);
    for(std::size_t e = 0; e < ne; ++e)
    {
      const double x = deformation_[e] + w[e];
      result.max_deformation = std::max(result.max_deformation, std::abs(x));
      squares += x * x;
    }
    result.rms_deformation = ne ? std::sqrt(squares / double(ne)) : 0.0;
    result.max_angle_error = max_angle_error(current);
    return result;
  }

private:
  // d angle(corner k of f) / d log length(side opposite corner j of f).
  static double angle_derivative(const State& s, std::size_t f, int k, int j)
  {
    const double* c = &s.cot[3 * f];
    if(j == k) return c[(k + 1) % 3] + c[(k + 2) % 3];
    return -c[3 - k - j];
  }
  std::size_t edge_opposite(std::size_t f, int k) const { return std::size_t(tri_.halfedge_edge[f][std::size_t((k + 2) % 3)]); }

  // Solves with the factorized Hessian (the gauge vertex's row and column left out).
  template <class SolverTraits>
  bool solve_hessian(SolverTraits& traits, const Eigen::VectorXd& rhs_full, Eigen::VectorXd& x_full) const
  {
    typename SolverTraits::Vector rhs(static_cast<int>(n_ - 1)), x(static_cast<int>(n_ - 1));
    for(std::size_t i = 0; i + 1 < n_; ++i) rhs[int(i)] = rhs_full[Eigen::Index(i)];
    if(!traits.linear_solver(rhs, x)) return false;
    x_full = Eigen::VectorXd::Zero(Eigen::Index(n_));
    for(std::size_t i = 0; i + 1 < n_; ++i) x_full[Eigen::Index(i)] = double(x[int(i)]);
    return x_full.allFinite();
  }

  void update_turns()
  {
    loops_.clear();
    for(const Dual_loop& loop : dual_loops_) loops_.push_back(loop_turns(tri_.halfedge_edge, loop));
  }

  Intrinsic_triangulation tri_;
  std::vector<double> target_;
  std::vector<Dual_loop> dual_loops_;
  std::vector<std::vector<Loop_turn>> loops_; // the turns of the dual loops
  std::vector<double> loop_target_;
  std::size_t n_;
  std::vector<double> deformation_; // per edge: the deformation taken into the log lengths so far
};

/// The solve of the pipeline, from the metric of `tri` with `u` (the conformal one), along
/// the dual loops `loops`. On return `tri` is the triangulation of the metric, flipped where
/// needed, with the deformation in its log lengths, so that `tri` with `u` is the metric.
/// \throws std::runtime_error with the reason when the tolerance is not reached
template <class SolverTraits>
Holonomy_solve_result solve_conformal_with_holonomy(SolverTraits& traits, Intrinsic_triangulation& tri,
                                                    const std::vector<double>& target, const std::vector<Dual_loop>& loops,
                                                    const std::vector<double>& loop_target, std::vector<double>& u,
                                                    double tolerance, std::size_t max_iterations)
{
  // Continuation: the loop targets move from the turnings of the initial metric to theirs in
  // steps of at most `max_step` radians, each solved by Newton's method from the last.
  const double max_step = 0.1;
  Holonomy_constrained_system system(tri, target, loops, loop_target);
  std::vector<double> w(tri.number_of_edges(), 0.0), start_turning(loops.size()), stage_target(loops.size());
  {
    Holonomy_constrained_system::State s;
    system.evaluate(u, w, s);
    for(std::size_t l = 0; l < loops.size(); ++l) start_turning[l] = s.turning_error[Eigen::Index(l)] + loop_target[l];
  }
  double largest = 0;
  for(std::size_t l = 0; l < loops.size(); ++l) largest = std::max(largest, std::abs(loop_target[l] - start_turning[l]));
  const std::size_t stages = std::max<std::size_t>(1, std::size_t(std::ceil(largest / max_step)));
  Holonomy_solve_result result;
  for(std::size_t stage = 1; stage <= stages; ++stage)
  {
    const double f = double(stage) / double(stages);
    for(std::size_t l = 0; l < loops.size(); ++l) stage_target[l] = start_turning[l] + f * (loop_target[l] - start_turning[l]);
    system.set_loop_targets(stage_target);
    const Holonomy_solve_result r = system.solve(traits, u, w, tolerance, max_iterations);
    result.iterations += r.iterations;
    result.factorizations += r.factorizations;
    result.line_search_halvings += r.line_search_halvings;
    result.flips += r.flips;
    result.residual_after = r.residual_after;
    result.max_deformation = r.max_deformation;
    result.rms_deformation = r.rms_deformation;
    result.max_angle_error = r.max_angle_error;
  }
  for(std::size_t l = 0; l < loops.size(); ++l) result.residual_before.push_back(start_turning[l] - loop_target[l]);
  // A Ptolemy flip changes the metric unless the two triangles are inscribed in one circle:
  // none after the solve.
  system.take_deformation(w);
  tri = system.triangulation();
  return result;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_HOLONOMY_CONSTRAINED_SOLVE_H
