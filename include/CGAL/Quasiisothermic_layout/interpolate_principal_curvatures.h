// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERPOLATE_PRINCIPAL_CURVATURES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERPOLATE_PRINCIPAL_CURVATURES_H

#include <CGAL/Quasiisothermic_layout/Inserted_vertex.h>

#include <CGAL/number_utils.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <boost/property_map/property_map.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

namespace internal {

/// The unit line that best represents the lines of `directions` weighted by `weights`: the
/// principal eigenvector of \f$\sum_k w_k d_k d_k^T\f$. It does not depend on the signs of
/// the \f$d_k\f$, nor on any plane they are projected to.
template <class Vector_3>
Eigen::Vector3d to_eigen(const Vector_3& v)
{
  return Eigen::Vector3d(CGAL::to_double(v.x()), CGAL::to_double(v.y()), CGAL::to_double(v.z()));
}

template <class Vector_3>
Eigen::Vector3d mean_line(const std::array<Vector_3, 3>& directions, const std::array<double, 3>& weights)
{
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  for(std::size_t k = 0; k < 3; ++k)
  {
    const Eigen::Vector3d d = to_eigen(directions[k]);
    const double length = d.norm();
    if(length > 0) tensor += weights[k] * (d / length) * (d / length).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(tensor);
  return eigen.eigenvectors().col(2); // eigenvalues in increasing order
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Gives the vertices that a step inserted into the mesh (`split_boundary_slivers()`,
/// `place_cones_at_umbilics()`) principal curvatures and directions from the corners of the
/// triangle they lie in: the curvatures by their barycentric combination; the normal as the
/// combination of the corners' normals \f$d_{min} \times d_{max}\f$ (the estimated tangent
/// planes, not the triangle's plane, which says nothing of the surface when it is a sliver);
/// `dmax` as the weighted mean of the corners' lines (the principal eigenvector of
/// \f$\sum_k w_k d_k d_k^T\f$, independent of the directions' signs) made tangent; and
/// `dmin` = `dmax` \f$\times\f$ normal, as the estimators give it. The whole pipeline
/// (`Quasiisothermic_mesh_layout`) uses this one rule for every vertex it inserts.
///
/// \tparam VertexDescriptor the vertex type of the mesh
/// \tparam KMap a read-write property map from vertices to `double`
/// \tparam DirectionMap a read-write property map from vertices to a 3D vector type
///         constructible from three `double`
///
/// \param inserted the inserted vertices
/// \param kmax, kmin principal curvatures, written at the inserted vertices
/// \param dmax, dmin unit principal directions, written at the inserted vertices
///
/// \pre the corners of every inserted vertex have their curvatures and directions
template <class VertexDescriptor, class KMap, class DirectionMap>
void interpolate_principal_curvatures(const std::vector<Inserted_vertex<VertexDescriptor>>& inserted, KMap kmax,
                                      KMap kmin, DirectionMap dmax, DirectionMap dmin)
{
  using Vector_3 = typename boost::property_traits<DirectionMap>::value_type;
  for(const Inserted_vertex<VertexDescriptor>& i : inserted)
  {
    double k1 = 0, k2 = 0;
    std::array<Vector_3, 3> corner_dmax;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for(std::size_t k = 0; k < 3; ++k)
    {
      k1 += i.weights[k] * get(kmax, i.corners[k]);
      k2 += i.weights[k] * get(kmin, i.corners[k]);
      corner_dmax[k] = get(dmax, i.corners[k]);
      normal += i.weights[k] * internal::to_eigen(get(dmin, i.corners[k])).cross(internal::to_eigen(corner_dmax[k]));
    }
    Eigen::Vector3d line = internal::mean_line(corner_dmax, i.weights);
    if(normal.norm() > 0)
    {
      normal.normalize();
      const Eigen::Vector3d tangent = line - line.dot(normal) * normal;
      line = tangent.norm() > 0 ? Eigen::Vector3d(tangent.normalized()) : normal.unitOrthogonal();
    }
    else
      normal = line.unitOrthogonal();
    const Eigen::Vector3d other = line.cross(normal);
    put(kmax, i.vertex, k1);
    put(kmin, i.vertex, k2);
    put(dmax, i.vertex, Vector_3(line.x(), line.y(), line.z()));
    put(dmin, i.vertex, Vector_3(other.x(), other.y(), other.z()));
  }
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERPOLATE_PRINCIPAL_CURVATURES_H
