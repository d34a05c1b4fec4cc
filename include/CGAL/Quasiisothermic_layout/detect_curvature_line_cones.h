// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_DETECT_CURVATURE_LINE_CONES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_DETECT_CURVATURE_LINE_CONES_H

#include <CGAL/Quasiisothermic_layout/Cone.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_singularities.h>
#include <CGAL/Quasiisothermic_layout/internal/Edge_path_distances.h>
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>
#include <CGAL/Quasiisothermic_layout/internal/line_field_connection.h>

#include <CGAL/Named_function_parameters.h>

#include <Eigen/Dense>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Where the umbilic of a cone was located: the zero of the linear least-squares fit of the
/// traceless curvature tensor around the cone's vertex (step 3 of
/// `detect_curvature_line_cones()`), a point in the vertex's tangent plane, in the
/// coordinates of the vertex point map. `place_cones_at_umbilics()` moves the cone there.
template <class VertexDescriptor>
struct Located_umbilic
{
  VertexDescriptor cone_vertex; ///< the vertex that carries the cone
  std::array<double, 3> point;  ///< the located umbilic
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The cones for a curvature-aligned layout, and how they were found.
template <class VertexDescriptor>
struct Curvature_line_cones
{
  std::vector<Cone<VertexDescriptor>> cones; ///< sorted by vertex index
  /// The umbilics located for the cones of lone singularities, in the order of `cones`.
  std::vector<Located_umbilic<VertexDescriptor>> umbilics;
  Curvature_line_field_singularities<VertexDescriptor> field; ///< before cancellation
  int required_curvature_over_pi = 0;   ///< the total asked for by the caller
  int cancelled = 0;        ///< singularities removed in clusters of zero net index
  int moved_inwards = 0;    ///< boundary singularities placed at an interior vertex
  int relocated = 0;        ///< cones moved to the vertex nearest the located umbilic
  /// \f$-\pi\f$ cones moved off a vertex of fewer than `Curvature_line_singularity_parameters::min_negative_cone_valence` triangles
  int moved_to_higher_valence = 0;
  /// Cones removed to reconcile the total with the required one (see detect_curvature_line_cones()).
  int removed = 0;
  int added = 0; ///< cones added for the same reason
  /// Cones moved away from a cone of the same sign (`Curvature_line_singularity_parameters::min_cone_separation`).
  int separated = 0;
  /// Pairs of a \f$+\pi\f$ and a \f$-\pi\f$ cone cancelled on a closed surface for an even number of \f$+\pi\f$ cones.
  int cancelled_pairs = 0;
};

namespace internal {

/// Least-squares fits of the traceless curvature tensor of the vertices `near` around the
/// vertex `v`, over polynomials in the coordinates of the tangent plane of v divided by
/// `radius` (for conditioning): degree 1 (monomials 1, x, y) or 2 (and x^2, xy, y^2), the
/// real and imaginary parts separately.
class Traceless_curvature_fit
{
public:
  Traceless_curvature_fit(const Face_connection& c, const Vertex_curvature_samples& samples, int v,
                          const std::vector<int>& near, double radius)
    : origin_(c.point(v)), radius_(radius)
  {
    const Eigen::Vector3d n = c.mesh.vertex_normal(v);
    if(!(n.squaredNorm() > 0)) return;
    b1_ = n.unitOrthogonal();
    b2_ = n.cross(b1_);
    for(int w : near)
    {
      const Eigen::Vector3d p = c.point(w) - origin_;
      at_.push_back(Eigen::Vector2d(p.dot(b1_), p.dot(b2_)) / radius_);
      q_.push_back(samples.traceless(w, b1_, b2_));
    }
  }

  /// The zero of index `sign` of the linear fit, refined by Newton's method on the
  /// quadratic fit, whose zero is accurate to higher order (the linear one is kept should
  /// Newton not settle); false when the linear fit has no zero of that index within the
  /// radius.
  bool zero(int sign, Eigen::Vector3d& point) const
  {
    Coefficients linear;
    if(!fit(1, linear)) return false;
    Eigen::Vector2d value, z = Eigen::Vector2d::Zero();
    Eigen::Matrix2d J;
    evaluate(linear, z, value, J);
    if(!(J.determinant() * sign > 0)) return false;
    z = -J.inverse() * value;
    Coefficients quadratic;
    if(z.norm() <= 1 && fit(2, quadratic))
    {
      Eigen::Vector2d refined = z;
      bool settled = false;
      for(int step = 0; step < 20 && !settled; ++step)
      {
        evaluate(quadratic, refined, value, J);
        if(!(J.determinant() * sign > 0)) break;
        const Eigen::Vector2d dz = -J.inverse() * value;
        refined += dz;
        settled = dz.norm() < 1e-12;
      }
      if(settled && refined.norm() <= 1) z = refined;
    }
    if(!(z.norm() <= 1)) return false;
    point = origin_ + radius_ * (z.x() * b1_ + z.y() * b2_);
    return true;
  }

private:
  struct Coefficients
  {
    Eigen::VectorXd re, im;
  };

  bool fit(int degree, Coefficients& c) const
  {
    const int terms = degree == 1 ? 3 : 6;
    if(int(at_.size()) < 2 * terms) return false;
    Eigen::MatrixXd A(at_.size(), terms);
    Eigen::VectorXd re(at_.size()), im(at_.size());
    for(std::size_t k = 0; k < at_.size(); ++k)
    {
      const double x = at_[k].x(), y = at_[k].y();
      const Eigen::Index row = Eigen::Index(k);
      A(row, 0) = 1;
      A(row, 1) = x;
      A(row, 2) = y;
      if(degree == 2)
      {
        A(row, 3) = x * x;
        A(row, 4) = x * y;
        A(row, 5) = y * y;
      }
      re[row] = q_[k].real();
      im[row] = q_[k].imag();
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if(qr.rank() < terms) return false;
    c.re = qr.solve(re);
    c.im = qr.solve(im);
    return true;
  }

  // The fitted field and its Jacobian at z.
  static void evaluate(const Coefficients& c, const Eigen::Vector2d& z, Eigen::Vector2d& value, Eigen::Matrix2d& J)
  {
    const Eigen::VectorXd &cr = c.re, &ci = c.im;
    const double x = z.x(), y = z.y();
    value = Eigen::Vector2d(cr[0] + cr[1] * x + cr[2] * y, ci[0] + ci[1] * x + ci[2] * y);
    J << cr[1], cr[2], ci[1], ci[2];
    if(cr.size() == 6)
    {
      value += Eigen::Vector2d(cr[3] * x * x + cr[4] * x * y + cr[5] * y * y, ci[3] * x * x + ci[4] * x * y + ci[5] * y * y);
      J += (Eigen::Matrix2d() << 2 * cr[3] * x + cr[4] * y, cr[4] * x + 2 * cr[5] * y, 2 * ci[3] * x + ci[4] * y,
            ci[4] * x + 2 * ci[5] * y)
             .finished();
    }
  }

  Eigen::Vector3d origin_, b1_ = Eigen::Vector3d::Zero(), b2_ = Eigen::Vector3d::Zero();
  double radius_;
  std::vector<Eigen::Vector2d> at_; // the samples' tangent coordinates, over the radius
  std::vector<std::complex<double>> q_;
};

/// The steps of `detect_curvature_line_cones()` on the singularities `analysis` of the
/// field: clusters, their cones, their localisation and the reconciliation with the total
/// the caller asks for. The cones are kept per vertex (`cone_sign`), with the located
/// umbilics.
class Curvature_line_cone_detection
{
public:
  std::vector<int> cone_sign;            ///< per vertex: +1, -1 or 0
  std::vector<char> has_umbilic;         ///< per vertex: whether its cone's umbilic was located
  std::vector<Eigen::Vector3d> umbilic;  ///< that umbilic
  int cancelled = 0, moved_inwards = 0, relocated = 0, moved_to_higher_valence = 0, removed = 0, added = 0,
      separated = 0, cancelled_pairs = 0;

  Curvature_line_cone_detection(const Face_connection& c, const Singularity_analysis& analysis,
                                const Vertex_curvature_samples& samples, const std::vector<double>& edge_alpha,
                                const Curvature_line_singularity_parameters& settings)
    : c_(c), mesh_(c.mesh), a_(analysis), samples_(samples), edge_alpha_(edge_alpha), settings_(settings),
      paths_(c.mesh, c.edge_length)
  {
    const std::size_t nv = mesh_.number_of_vertices();
    cone_sign.assign(nv, 0);
    has_umbilic.assign(nv, 0);
    umbilic.assign(nv, Eigen::Vector3d::Zero());
    is_cone_.assign(nv, 0);
    singular_position_.assign(nv, -1);
    for(std::size_t v = 0; v < nv; ++v)
      if(a_.twice_index[v] != 0)
      {
        singular_position_[v] = int(singular_.size());
        singular_.push_back(int(v));
      }
  }

  /// Step 2: the cones of every cluster.
  void place_cones_in_clusters()
  {
    for(const std::vector<int>& members : clusters())
      if(!members.empty()) place_cones_of_cluster(members);
  }

  /// Step 3: every lone cone to the vertex nearest its umbilic, then the -pi cones off
  /// vertices of too few faces.
  void localise_cones()
  {
    const double radius = settings_.localisation_radius * mesh_.mean_edge_length;
    if(radius > 0)
      for(int v : lone_cones_) move_to_umbilic(v, radius);
    move_to_higher_valence();
  }

  /// Step 4: removes or adds cones until they add up to `required_curvature_over_pi`.
  void reconcile(int required_curvature_over_pi)
  {
    int difference = required_curvature_over_pi;
    for(int s : cone_sign) difference -= s;
    if(difference == 0) return;
    const std::size_t nv = mesh_.number_of_vertices();
    std::vector<int> boundary;
    for(std::size_t v = 0; v < nv; ++v)
      if(mesh_.on_border[v]) boundary.push_back(int(v));
    if(boundary.empty()) throw std::invalid_argument("the mesh has no boundary");
    paths_.run(boundary);
    std::vector<double> to_boundary(nv);
    for(std::size_t v = 0; v < nv; ++v) to_boundary[v] = paths_.distance(int(v));
    const std::vector<int> by_ambiguity = boundary_vertices_by_ambiguity(boundary);
    for(; difference != 0; difference += difference < 0 ? 1 : -1)
    {
      const int sign_to_remove = difference < 0 ? 1 : -1;
      int nearest = -1;
      for(std::size_t v = 0; v < nv; ++v)
        if(cone_sign[v] == sign_to_remove && (nearest < 0 || to_boundary[v] < to_boundary[std::size_t(nearest)]))
          nearest = int(v);
      if(nearest >= 0)
      {
        cone_sign[std::size_t(nearest)] = 0;
        is_cone_[std::size_t(nearest)] = 0;
        ++removed;
      }
      else
      {
        const int chosen = free_interior_neighbour(by_ambiguity);
        if(chosen < 0) throw std::invalid_argument("no interior vertex is left for a cone the boundary requires");
        cone_sign[std::size_t(chosen)] = -sign_to_remove;
        is_cone_[std::size_t(chosen)] = 1;
        ++added;
      }
    }
  }

  /// Step 5: cones of the same sign at least `settings.min_cone_separation` apart: taken
  /// weakest field first, a cone too near one taken before moves to the nearest free
  /// interior vertex far enough from all of them, within three separations (its umbilic is
  /// then not where it is); with none there, it stays.
  void separate_cones()
  {
    const double separation = settings_.min_cone_separation * mesh_.mean_edge_length;
    if(!(separation > 0)) return;
    std::vector<int> order;
    for(std::size_t v = 0; v < mesh_.number_of_vertices(); ++v)
      if(cone_sign[v] != 0) order.push_back(int(v));
    std::sort(order.begin(), order.end(), [&](int u, int w) {
      const double au = a_.vertex_anisotropy[std::size_t(u)], aw = a_.vertex_anisotropy[std::size_t(w)];
      return au != aw ? au < aw : u < w;
    });
    std::vector<int> taken[2]; // by sign: the negative ones, the positive ones
    std::vector<char> too_near(mesh_.number_of_vertices(), 0);
    for(int v : order)
    {
      const int sign = cone_sign[std::size_t(v)];
      std::vector<int>& same = taken[sign > 0 ? 1 : 0];
      if(!same.empty())
      {
        const std::vector<int> near = paths_.run(same, separation); // a copy: the next run reuses the list
        if(paths_.distance(v) < separation)
        {
          for(int w : near) too_near[std::size_t(w)] = 1;
          int free = -1;
          for(int w : paths_.run({v}, 3 * separation)) // nearest first
            if(interior(w) && !is_cone_[std::size_t(w)] && !too_near[std::size_t(w)])
            {
              free = w;
              break;
            }
          for(int w : near) too_near[std::size_t(w)] = 0;
          if(free >= 0)
          {
            swap_cones(v, free);
            has_umbilic[std::size_t(free)] = 0;
            ++separated;
            v = free;
          }
        }
      }
      same.push_back(v);
    }
  }

  /// Step 6: on a closed surface an even number of +pi cones. The seamless layout puts +pi
  /// cones on grid edge midpoints and -pi cones on grid points or cell centres, and there
  /// the transitions around all the cones compose to the identity, which makes the sum of
  /// their doubled positions even: with an odd number of +pi cones no layout has them all
  /// where they must be. The +pi and -pi cones nearest each other then cancel.
  void pair_cones_on_closed_surface()
  {
    const std::size_t nv = mesh_.number_of_vertices();
    if(std::any_of(mesh_.on_border.begin(), mesh_.on_border.end(), [](char b) { return b != 0; })) return;
    std::vector<int> positive, negative;
    for(std::size_t v = 0; v < nv; ++v)
      if(cone_sign[v] != 0) (cone_sign[v] > 0 ? positive : negative).push_back(int(v));
    if(positive.size() % 2 == 0 || negative.empty()) return;
    paths_.run(negative);
    int plus = positive.front();
    for(int v : positive)
      if(paths_.distance(v) < paths_.distance(plus)) plus = v;
    int minus = -1;
    for(int w : paths_.run({plus})) // nearest first
      if(cone_sign[std::size_t(w)] < 0)
      {
        minus = w;
        break;
      }
    for(int v : {plus, minus})
    {
      cone_sign[std::size_t(v)] = 0;
      is_cone_[std::size_t(v)] = 0;
      has_umbilic[std::size_t(v)] = 0;
    }
    ++cancelled_pairs;
  }

private:
  bool interior(int v) const { return !mesh_.on_border[std::size_t(v)]; }

  int faces_around(int v) const
  {
    int faces = 0;
    for(int j = mesh_.star_offsets[std::size_t(v)]; j < mesh_.star_offsets[std::size_t(v) + 1]; ++j)
      faces += mesh_.star_corners[std::size_t(j)] >= 0;
    return faces;
  }

  void make_cone(int v, int sign)
  {
    is_cone_[std::size_t(v)] = 1;
    cone_sign[std::size_t(v)] = sign;
  }

  void swap_cones(int v, int w)
  {
    std::swap(is_cone_[std::size_t(v)], is_cone_[std::size_t(w)]);
    std::swap(cone_sign[std::size_t(v)], cone_sign[std::size_t(w)]);
    std::swap(has_umbilic[std::size_t(v)], has_umbilic[std::size_t(w)]);
    std::swap(umbilic[std::size_t(v)], umbilic[std::size_t(w)]);
  }

  // The singularities within the cancellation radius of each other, transitively (along
  // edges), grouped by union-find; empty groups for the non-representatives.
  std::vector<std::vector<int>> clusters()
  {
    Union_find clustering(singular_.size());
    const double radius = settings_.cancellation_radius * mesh_.mean_edge_length;
    if(radius > 0)
      for(std::size_t k = 0; k < singular_.size(); ++k)
        for(int w : paths_.run({singular_[k]}, radius))
          if(singular_position_[std::size_t(w)] >= 0) clustering.unite(singular_position_[std::size_t(w)], int(k));
    std::vector<std::vector<int>> groups(singular_.size());
    for(std::size_t k = 0; k < singular_.size(); ++k) groups[std::size_t(clustering.find(int(k)))].push_back(singular_[k]);
    return groups;
  }

  // Where the cones of a cluster of net sign `sign` may go, in order of preference: its
  // interior members of that sign, its other interior members, then the interior
  // neighbours of all members; weakest field (nearest the umbilic) first in each group.
  std::array<std::vector<int>, 3> candidates(const std::vector<int>& members, int sign) const
  {
    std::array<std::vector<int>, 3> groups;
    for(int v : members)
      if(interior(v)) groups[a_.twice_index[std::size_t(v)] * sign > 0 ? 0 : 1].push_back(v);
    for(int v : members)
      for(int j = mesh_.star_offsets[std::size_t(v)]; j < mesh_.star_offsets[std::size_t(v) + 1]; ++j)
      {
        const int w = mesh_.star_vertices[std::size_t(j)];
        if(interior(w) && singular_position_[std::size_t(w)] < 0) groups[2].push_back(w);
      }
    auto weaker = [&](int u, int w) {
      const double au = a_.vertex_anisotropy[std::size_t(u)], aw = a_.vertex_anisotropy[std::size_t(w)];
      return au != aw ? au < aw : u < w;
    };
    for(std::vector<int>& group : groups)
    {
      std::sort(group.begin(), group.end(), weaker);
      group.erase(std::unique(group.begin(), group.end()), group.end());
    }
    return groups;
  }

  // A cluster keeps only its net index: |net| cones of its sign at the first free candidates,
  // or, when they are taken (a very noisy field), at the nearest free interior vertices.
  void place_cones_of_cluster(const std::vector<int>& members)
  {
    int net = 0, singular_members = 0;
    for(int v : members)
    {
      net += a_.twice_index[std::size_t(v)];
      singular_members += std::abs(a_.twice_index[std::size_t(v)]);
    }
    const int sign = net > 0 ? 1 : -1;
    int needed = std::abs(net);
    cancelled += singular_members - needed;
    if(needed == 0) return;
    const std::array<std::vector<int>, 3> groups = candidates(members, sign);
    bool moved = false;
    for(std::size_t g = 0; g < groups.size(); ++g)
      for(int v : groups[g])
      {
        if(needed == 0) break;
        if(is_cone_[std::size_t(v)]) continue;
        make_cone(v, sign);
        --needed;
        moved = moved || g == 2;
        if(std::abs(net) == 1) lone_cones_.push_back(v);
      }
    if(needed > 0)
      for(int v : paths_.run(members)) // nearest first
      {
        if(needed == 0) break;
        if(!interior(v) || is_cone_[std::size_t(v)]) continue;
        make_cone(v, sign);
        --needed;
        moved = true;
      }
    if(needed > 0)
      throw std::invalid_argument("no interior vertex is left for a cone near vertex " + std::to_string(members.front()));
    bool all_on_boundary = true;
    for(int v : members) all_on_boundary = all_on_boundary && !interior(v);
    if(moved || all_on_boundary) moved_inwards += std::abs(net);
  }

  // The zero of the fit of the input traceless curvature tensor within `radius` of the cone
  // at v, and the cone moved to the free interior vertex nearest it.
  void move_to_umbilic(int v, double radius)
  {
    const std::vector<int> near = paths_.run({v}, radius);
    Eigen::Vector3d point;
    if(!Traceless_curvature_fit(c_, samples_, v, near, radius).zero(cone_sign[std::size_t(v)], point)) return;
    int nearest = v;
    double best_distance = (c_.point(v) - point).norm();
    for(int w : near)
    {
      if(!interior(w) || is_cone_[std::size_t(w)]) continue;
      const double d = (c_.point(w) - point).norm();
      if(d < best_distance)
      {
        best_distance = d;
        nearest = w;
      }
    }
    has_umbilic[std::size_t(nearest)] = 1;
    umbilic[std::size_t(nearest)] = point;
    if(nearest == v) return;
    std::swap(is_cone_[std::size_t(v)], is_cone_[std::size_t(nearest)]);
    std::swap(cone_sign[std::size_t(v)], cone_sign[std::size_t(nearest)]);
    ++relocated;
  }

  // A -pi cone has the angle 3 pi: on a vertex of few faces they open to nearly pi each in
  // the layout and fold. Such a cone moves to the nearest interior vertex with enough.
  void move_to_higher_valence()
  {
    const int enough = int(settings_.min_negative_cone_valence);
    for(std::size_t v = 0; v < mesh_.number_of_vertices(); ++v)
    {
      if(cone_sign[v] >= 0 || faces_around(int(v)) >= enough) continue;
      for(int w : paths_.run({int(v)}, 4 * mesh_.mean_edge_length)) // nearest first
        if(interior(w) && !is_cone_[std::size_t(w)] && faces_around(w) >= enough)
        {
          swap_cones(int(v), w);
          ++moved_to_higher_valence;
          break;
        }
    }
  }

  // The border vertices, the one whose interior angle was the most ambiguous choice (the
  // farthest from the surface angle sum) first.
  std::vector<int> boundary_vertices_by_ambiguity(const std::vector<int>& boundary) const
  {
    std::vector<std::pair<double, int>> ambiguity;
    for(int v : boundary)
    {
      const int e_out = mesh_.star_edges[std::size_t(mesh_.star_offsets[std::size_t(v)])];
      const int e_in = mesh_.star_edges[std::size_t(mesh_.star_offsets[std::size_t(v) + 1] - 1)];
      const double surface = c_.angle_sum[std::size_t(v)];
      const double theta = boundary_interior_angle(edge_alpha_[std::size_t(e_in)], edge_alpha_[std::size_t(e_out)], surface);
      ambiguity.push_back({-std::abs(theta - surface), v});
    }
    std::sort(ambiguity.begin(), ambiguity.end());
    std::vector<int> order;
    for(const auto& item : ambiguity) order.push_back(item.second);
    return order;
  }

  // The first free interior neighbour, counterclockwise from the outgoing border edge, of
  // the first of `boundary` that has one; -1 when none has.
  int free_interior_neighbour(const std::vector<int>& boundary) const
  {
    for(int b : boundary)
      for(int j = mesh_.star_offsets[std::size_t(b)]; j < mesh_.star_offsets[std::size_t(b) + 1]; ++j)
      {
        const int w = mesh_.star_vertices[std::size_t(j)];
        if(interior(w) && !is_cone_[std::size_t(w)]) return w;
      }
    return -1;
  }

  const Face_connection& c_;
  const Indexed_triangle_mesh& mesh_;
  const Singularity_analysis& a_;
  const Vertex_curvature_samples& samples_;
  const std::vector<double>& edge_alpha_;
  const Curvature_line_singularity_parameters& settings_;
  Edge_path_distances paths_;
  std::vector<int> singular_;          // the vertices of nonzero index
  std::vector<int> singular_position_; // per vertex: its position in singular_, or -1
  std::vector<char> is_cone_;
  std::vector<int> lone_cones_; // the cones of clusters of net index +-1
};

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Chooses the cones of a curvature-aligned layout: one cone of curvature \f$\pm\pi\f$ at an
/// interior vertex per singularity of index \f$\pm1/2\f$ of the maximal curvature line
/// field, with a total of `required_curvature_over_pi` (the Gauss-Bonnet requirement of the
/// boundary angles, `Boundary_angles_summary::required_cone_curvature_over_pi`).
///
/// The steps:
/// 1. The singularities of `compute_curvature_line_singularities()`.
/// 2. Clusters: singularities closer than `settings.cancellation_radius` to each other
///    (along edges, transitively) form a cluster, which keeps only its net index: a
///    spurious \f$+/-\f$ pair from noise cancels. A cluster of net index \f$n\f$ gets \f$|n|\f$ cones
///    at its interior vertices of that sign where the smoothed field is weakest (nearest the
///    umbilic); a cluster at the boundary has them at the interior neighbours of its members.
/// 3. Localisation: the cone of a cluster of net index \f$\pm1\f$ moves to the interior vertex
///    nearest the zero of a least-squares fit of the input traceless curvature tensor around
///    it (`settings.localisation_radius`; the zero is kept in `Curvature_line_cones::umbilics`):
///    the smoothing that makes the detection robust also shifts the zeros a little, and a
///    cone off its umbilic costs modulus far away. A \f$-\pi\f$ cone on a vertex of fewer than
///    `settings.min_negative_cone_valence` triangles moves to the nearest one with enough.
/// 4. Reconciliation. The cones now add up to the boundary's requirement computed from
///    `alpha` with the rule of `compute_boundary_angles()`. Should the caller's total differ
///    (other boundary angles), the least significant cones go first, those nearest the
///    boundary, where a small change of the field pushes a singularity out; only when no
///    cone of the sign to remove is left is a cone added, at the interior vertex next to the
///    boundary vertex whose interior angle was the most ambiguous choice.
/// 5. Separation: cones of the same sign closer than `settings.min_cone_separation` are
///    moved apart, the one with the stronger field to the nearest free interior vertex far
///    enough from the others of its sign.
/// 6. Parity: on a closed surface the \f$+\pi\f$ cones must be even in number (the seamless
///    layout puts them on grid edge midpoints, the \f$-\pi\f$ ones on grid points or cell
///    centres, and the transitions around all the cones compose to the identity); when they
///    are odd, the \f$+\pi\f$ and \f$-\pi\f$ cones nearest each other cancel.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): with `Cone_choice::automatic`, after the
/// boundary slivers are split, with the total of `compute_boundary_angles()`; the positive
/// cones then go to their umbilics (`place_cones_at_umbilics()`), and when the seamless
/// correction folds triangles the detection runs again with a larger cancellation radius
/// and smoothing length.
///
/// \tparam TriangleMesh, VertexCurvatureMap, VertexDirectionMap, EdgeAngleMap, NamedParameters
///         as for `compute_curvature_line_singularities()`
///
/// \returns the cones (sorted by vertex index), and the counts of what each step did.
/// \throws std::invalid_argument when no interior vertex is left for a cone, or the mesh has
///         no boundary while the totals differ
template <class TriangleMesh, class VertexCurvatureMap, class VertexDirectionMap, class EdgeAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
Curvature_line_cones<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>
detect_curvature_line_cones(const TriangleMesh& tm, VertexCurvatureMap kmax, VertexCurvatureMap kmin,
                            VertexDirectionMap dmax, EdgeAngleMap alpha, int required_curvature_over_pi,
                            const Curvature_line_singularity_parameters& settings = {},
                            const NamedParameters& np = parameters::default_values())
{
  const internal::Indexed_triangle_mesh mesh = internal::make_indexed_triangle_mesh(tm, np);
  const internal::Indexed_triangle_mesh_descriptors<TriangleMesh> handles(tm, mesh, np);
  const internal::Face_connection c(mesh);
  const internal::Vertex_curvature_samples samples(handles.vertex_handles, kmax, kmin, dmax);
  const std::vector<double> edge_alpha = internal::edge_values(handles.edge_handles, alpha);
  const internal::Singularity_analysis analysis = internal::analyse_singularities(c, samples, edge_alpha, settings);

  internal::Curvature_line_cone_detection detection(c, analysis, samples, edge_alpha, settings);
  detection.place_cones_in_clusters();
  detection.localise_cones();
  detection.reconcile(required_curvature_over_pi);
  detection.separate_cones();
  detection.pair_cones_on_closed_surface();

  Curvature_line_cones<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> result;
  result.field = internal::to_singularities(mesh, handles.vertex_handles, analysis);
  result.required_curvature_over_pi = required_curvature_over_pi;
  result.cancelled = detection.cancelled;
  result.moved_inwards = detection.moved_inwards;
  result.relocated = detection.relocated;
  result.moved_to_higher_valence = detection.moved_to_higher_valence;
  result.removed = detection.removed;
  result.added = detection.added;
  result.separated = detection.separated;
  result.cancelled_pairs = detection.cancelled_pairs;
  for(std::size_t v = 0; v < mesh.number_of_vertices(); ++v)
    if(detection.cone_sign[v] != 0)
    {
      result.cones.push_back({handles.vertex_handles[v], detection.cone_sign[v]});
      const Eigen::Vector3d& u = detection.umbilic[v];
      if(detection.has_umbilic[v]) result.umbilics.push_back({handles.vertex_handles[v], {u.x(), u.y(), u.z()}});
    }
  return result;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_DETECT_CURVATURE_LINE_CONES_H
