// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Surfaces of genus 0 other than disks: with holes and closed. The cut graph's topology,
// Gauss-Bonnet per boundary loop, and the whole pipeline on reference surfaces with exact
// principal directions: a catenoid band, Enneper's surface with two holes, the roof with two
// openings and a closed triaxial ellipsoid.

#include <CGAL/Quasiisothermic_layout.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include "reference_surfaces.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <map>
#include <set>
#include <memory>
#include <string>
#include <vector>

namespace QL = CGAL::Quasiisothermic_layout;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
using Cone = QL::Cone<vertex_descriptor>;
using Reference_surfaces::Reference_mesh;
using Reference_surfaces::Vec3;

namespace {

const Vec3 ellipsoid_axes(1.5, 1.2, 0.8);

const Reference_mesh& reference(const std::string& name, int vertices)
{
  static std::map<std::pair<std::string, int>, std::unique_ptr<Reference_mesh>> cache;
  auto& slot = cache[{name, vertices}];
  if(!slot)
    slot = std::make_unique<Reference_mesh>(name == "closed-ellipsoid"
                                              ? Reference_surfaces::make_closed_ellipsoid_mesh(ellipsoid_axes.x(), ellipsoid_axes.y(),
                                                                                             ellipsoid_axes.z(), vertices)
                                              : Reference_surfaces::make_reference_mesh(name, vertices));
  return *slot;
}

// The line angles of the exact principal directions: of the reference's vertices, or on the
// closed ellipsoid of any point (vertices the pipeline inserted too).
Mesh::Property_map<Mesh::Edge_index, double> exact_alpha(Mesh& mesh, const Reference_mesh& ref)
{
  auto dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:exact_dmax").first;
  for(auto v : mesh.vertices())
  {
    const auto& p = mesh.point(v);
    const Vec3 d = ref.name == "closed-ellipsoid"
                     ? Reference_surfaces::ellipsoid_frame(ellipsoid_axes, Vec3(p.x(), p.y(), p.z())).dmax
                     : ref.frames.at(std::size_t(v)).dmax;
    dmax[v] = Kernel::Vector_3(d.x(), d.y(), d.z());
  }
  auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:exact_alpha").first;
  QL::compute_curvature_line_angles(mesh, dmax, alpha);
  return alpha;
}

// The Euler characteristic of the mesh cut open along `seam` (1 for a disk): every vertex
// counts once per wedge (fan of faces between cut or border edges), every cut edge twice.
long long cut_mesh_euler_characteristic(const Mesh& mesh, Mesh::Property_map<Mesh::Edge_index, bool> seam)
{
  auto opens = [&](Mesh::Halfedge_index h) { return seam[mesh.edge(h)] || mesh.is_border(mesh.edge(h)); };
  long long wedges = 0, edges = 0;
  for(auto v : mesh.vertices())
  {
    long long openings = 0;
    for(auto h : CGAL::halfedges_around_target(v, mesh))
      if(opens(h)) ++openings;
    // A border vertex has one border fan end per border edge pair; an interior one a wedge
    // per cut edge, or one.
    bool border = mesh.is_border(v, false);
    wedges += border ? openings - 1 : std::max<long long>(1, openings);
  }
  for(auto e : mesh.edges()) edges += seam[e] ? 2 : 1;
  return wedges - edges + (long long)mesh.number_of_faces();
}

} // namespace

TEST(Topology, CutGraphOpensEverySurfaceOfGenusZeroIntoADisk)
{
  for(const std::string name : {"catenoid-band", "enneper-holes", "roof-openings", "closed-ellipsoid"})
  {
    const Reference_mesh& ref = reference(name, 3000);
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    std::vector<Cone> cones;
    for(const auto& u : ref.umbilics)
    {
      vertex_descriptor nearest;
      double best = 1e300;
      for(auto v : mesh.vertices())
        if(!mesh.is_border(v) && (ref.points[v] - u.position).norm() < best)
        {
          best = (ref.points[v] - u.position).norm();
          nearest = v;
        }
      cones.push_back({nearest, u.twice_index});
    }
    auto seam = mesh.add_property_map<Mesh::Edge_index, bool>("e:seam", false).first;
    const std::size_t cut = QL::compute_cut_graph(mesh, cones, seam);
    const long long chi = cut_mesh_euler_characteristic(mesh, seam);
    std::printf("%s: %zu cones, %zu cut edges, cut open chi %lld\n", name.c_str(), cones.size(), cut, chi);
    EXPECT_EQ(chi, 1) << name << ": the cut mesh is a disk";
  }
}

TEST(Topology, GaussBonnetPerBoundaryLoop)
{
  // With the exact directions: the catenoid band's parallels are curvature lines (each loop
  // turns by 0 in the layout, no cone); on the others the loops' turnings and the Euler
  // characteristic 2 - b ask for the curvature the umbilics inside have.
  for(const std::string name : {"catenoid-band", "enneper-holes", "roof-openings", "closed-ellipsoid"})
  {
    const Reference_mesh& ref = reference(name, 3000);
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    const auto alpha = exact_alpha(mesh, ref);
    auto theta = mesh.add_property_map<vertex_descriptor, double>("v:theta", 0).first;
    const QL::Boundary_angles_summary b = QL::compute_boundary_angles(mesh, alpha, theta);
    int umbilic_curvature = 0;
    for(const auto& u : ref.umbilics) umbilic_curvature += u.twice_index;
    std::size_t loop_vertices = 0;
    int loop_turning = 0;
    for(const auto& loop : b.loops)
    {
      loop_vertices += loop.vertices;
      loop_turning += loop.boundary_curvature_over_pi;
      EXPECT_NEAR(loop.boundary_curvature, QL::internal::pi * loop.boundary_curvature_over_pi, 1e-9) << name;
    }
    const std::size_t expected_loops = name == "catenoid-band" ? 2 : name == "closed-ellipsoid" ? 0 : 3;
    EXPECT_EQ(b.loops.size(), expected_loops) << name;
    EXPECT_EQ(b.euler_characteristic, 2 - int(expected_loops)) << name;
    EXPECT_EQ(loop_vertices, b.boundary_vertices) << name;
    EXPECT_EQ(loop_turning, b.boundary_curvature_over_pi) << name;
    EXPECT_EQ(b.required_cone_curvature_over_pi, umbilic_curvature) << name;
    if(name == "catenoid-band")
      for(const auto& loop : b.loops) EXPECT_EQ(loop.boundary_curvature_over_pi, 0) << "a parallel is a curvature line";
  }
}

TEST(Topology, WholePipelineOnSurfacesWithHolesAndClosed)
{
  // As a user runs it, with the estimated directions; the modulus against the exact ones.
  struct Case
  {
    std::string name;
    bool isothermic; // no umbilic: the S-isothermic mesh stays close
    double mean, max, movement;
  };
  for(const Case& c : {Case{"catenoid-band", true, 0.002, 0.03, 0.002}, Case{"enneper-holes", true, 0.002, 0.03, 0.002},
                       Case{"roof-openings", false, 0.15, 10, 1}, Case{"closed-ellipsoid", false, 0.01, 10, 0.01}})
  {
    const Reference_mesh& ref = reference(c.name, 3000);
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
    QL::Quasiisothermic_layout_options options;
    if(c.name != "closed-ellipsoid")
    {
      // The mesh stays the reference's, whose exact directions are known at its vertices.
      options.max_boundary_opposite_angle = QL::internal::pi;
      options.cone_placement = QL::Cone_placement::nearest_vertex;
    }
    const auto& r = layout.compute(options);
    const auto alpha = exact_alpha(mesh, ref);
    const QL::Modulus_statistics q = QL::compute_modulus(mesh, alpha, layout.uv());
    const Mesh& quads = layout.quad_mesh();
    const double diagonal = ref.bbox_diagonal();
    double off_surface = 0;
    {
      using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
      CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>> tree(faces(mesh).first, faces(mesh).second, mesh);
      for(auto v : quads.vertices())
        off_surface = std::max(off_surface, std::sqrt(tree.squared_distance(quads.point(v))) / diagonal);
    }
    const double residual = std::max({r.s_isothermic.after.planarity.max, r.s_isothermic.after.incircle.max,
                                      r.s_isothermic.after.touch.max});
    std::printf("%s: %zu boundary loops, %zu cones, Q mean %.3g max %.3g, flipped %zu, seam defect %.2g over %zu "
                "transitions, %zu of %zu faces quads, off the input %.2g, residual %.2g, movement %.2g%%\n",
                c.name.c_str(), r.topology.boundary_loops, r.cones.size(), q.mean, q.max,
                r.parameterization.flipped_triangles, r.seamless ? r.seamless->max_seam_defect : 0.0,
                r.seamless ? r.seamless->transitions : 0, r.s_isothermic.quads, r.s_isothermic.faces, off_surface,
                residual, 100 * r.s_isothermic.max_displacement);
    ASSERT_TRUE(r.ran(QL::Pipeline_stage::optimize)) << c.name;
    EXPECT_EQ(r.topology.genus, 0) << c.name;
    EXPECT_EQ(r.topology.boundary_loops, ref.name == "closed-ellipsoid" ? 0u : ref.name == "catenoid-band" ? 2u : 3u);
    EXPECT_LE(q.mean, c.mean) << c.name;
    EXPECT_LE(q.max, c.max) << c.name;
    EXPECT_EQ(r.parameterization.flipped_triangles, 0u) << c.name;
    ASSERT_TRUE(r.seamless) << c.name << ": every surface here has a cut";
    EXPECT_EQ(r.seamless->flipped_triangles, 0u) << c.name;
    EXPECT_LE(r.seamless->max_seam_defect, 1e-6) << c.name;
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(quads)) << c.name;
    EXPECT_GE(double(r.s_isothermic.quads), 0.85 * double(r.s_isothermic.faces)) << c.name;
    EXPECT_LE(off_surface, 1e-6) << c.name;
    // And the other way: the quad mesh covers the surface, every input vertex within a panel.
    EXPECT_GT(r.max_input_distance_to_quads, 0) << c.name;
    EXPECT_LT(r.max_input_distance_to_quads, 1) << c.name;
    EXPECT_LE(r.s_isothermic.max_displacement, c.movement) << c.name;
    if(c.isothermic || c.name == "closed-ellipsoid") EXPECT_LE(residual, 1e-6) << c.name;
    if(c.isothermic) EXPECT_TRUE(r.cones.empty()) << c.name;
    if(c.name == "closed-ellipsoid")
    {
      // Exactly the four +pi cones Gauss-Bonnet asks for, each near an exact umbilic.
      ASSERT_EQ(r.cones.size(), 4u);
      for(const auto& cone : r.cones)
      {
        EXPECT_EQ(cone.curvature_over_pi, 1);
        const auto& p = mesh.point(cone.vertex);
        double nearest = 1e300;
        for(const auto& u : ref.umbilics) nearest = std::min(nearest, (Vec3(p.x(), p.y(), p.z()) - u.position).norm());
        EXPECT_LE(nearest, 0.03 * diagonal) << "cone at vertex " << int(cone.vertex);
      }
      EXPECT_EQ(r.quad_mesh_euler_characteristic, 2) << "a closed quad mesh of the sphere";
      EXPECT_EQ(r.incircles, quads.number_of_faces()) << "every face has its incircle";
    }
    if(c.name == "roof-openings")
    {
      int positive = 0, negative = 0;
      for(const auto& cone : r.cones) (cone.curvature_over_pi > 0 ? positive : negative) += 1;
      EXPECT_EQ(positive, 2) << "the two lemons, as on the disk roof";
      EXPECT_EQ(negative, 2) << "the two stars";
    }
  }
}

TEST(Topology, SameLayoutAfterReindexing)
{
  // The closed ellipsoid with its vertices and faces in another order: the same cones (by
  // position), the same number of cells and the same modulus.
  const Reference_mesh& ref = reference("closed-ellipsoid", 2000);
  Reference_mesh shuffled = ref;
  std::vector<int> order(ref.points.size());
  for(std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::mt19937 rng(5);
  std::shuffle(order.begin(), order.end(), rng);
  for(std::size_t i = 0; i < order.size(); ++i) shuffled.points[std::size_t(order[i])] = ref.points[i];
  for(auto& t : shuffled.triangles)
  {
    for(int& v : t) v = order[std::size_t(v)];
    std::rotate(t.begin(), t.begin() + 1, t.end());
  }
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
  std::vector<std::vector<Vec3>> cones;
  std::vector<double> modulus;
  for(const Reference_mesh* m : {&ref, static_cast<const Reference_mesh*>(&shuffled)})
  {
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(*m, mesh);
    QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
    QL::Quasiisothermic_layout_options options;
    options.last_stage = QL::Pipeline_stage::layout;
    const auto& r = layout.compute(options);
    std::vector<Vec3> at;
    for(const auto& cone : r.cones)
    {
      const auto& p = mesh.point(cone.vertex);
      at.emplace_back(p.x(), p.y(), p.z());
    }
    std::sort(at.begin(), at.end(), [](const Vec3& a, const Vec3& b) { return a.x() != b.x() ? a.x() < b.x() : a.z() < b.z(); });
    cones.push_back(at);
    modulus.push_back(r.modulus.mean);
  }
  ASSERT_EQ(cones[0].size(), cones[1].size());
  for(std::size_t k = 0; k < cones[0].size(); ++k)
    EXPECT_LE((cones[0][k] - cones[1][k]).norm(), 0.02 * ref.bbox_diagonal()) << "cone " << k;
  EXPECT_NEAR(modulus[0], modulus[1], 0.25 * modulus[0] + 1e-4);
}

// ---------------------------------------------------------------------------------------
// A mesh of several connected components: each laid out on its own.

namespace {

// `parts` in one mesh, part k translated by `k * shift` along x, in the order given.
Reference_mesh side_by_side(const std::vector<const Reference_mesh*>& parts, double shift)
{
  Reference_mesh joined;
  joined.name = "side-by-side";
  for(std::size_t k = 0; k < parts.size(); ++k)
  {
    const int offset = int(joined.points.size());
    for(const Vec3& p : parts[k]->points) joined.points.push_back(p + Vec3(double(k) * shift, 0, 0));
    for(auto t : parts[k]->triangles)
    {
      for(int& v : t) v += offset;
      joined.triangles.push_back(t);
    }
  }
  return joined;
}

// The mesh of `ref` built as Connected_component_layouts builds a component's copy, so
// that the two runs see the same mesh.
Mesh soup_mesh(const Reference_mesh& ref)
{
  std::vector<Kernel::Point_3> points;
  for(const Vec3& p : ref.points) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> triangles;
  for(const auto& t : ref.triangles) triangles.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
  Mesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  return mesh;
}

// What a comparison of two layouts looks at: cone positions and curvatures, the modulus,
// the grid and the sizes of the quad and S-isothermic meshes.
struct Layout_figures
{
  std::vector<std::pair<Kernel::Point_3, int>> cones;
  double modulus_mean = 0, modulus_max = 0, grid_spacing = 0;
  std::size_t quads = 0, quad_vertices = 0, s_isothermic_faces = 0, incircles = 0;
};

template <class Layout>
Layout_figures figures_of(const Layout& layout)
{
  Layout_figures f;
  const auto& r = layout.report();
  for(const auto& k : r.cones) f.cones.emplace_back(layout.mesh().point(k.vertex), k.curvature_over_pi);
  f.modulus_mean = r.modulus.mean;
  f.modulus_max = r.modulus.max;
  f.grid_spacing = r.parameterization.grid_spacing;
  f.quads = num_faces(layout.quad_mesh());
  f.quad_vertices = num_vertices(layout.quad_mesh());
  f.s_isothermic_faces = num_faces(layout.s_isothermic_mesh());
  f.incircles = layout.incircles().size();
  return f;
}

// The same figures: exactly with `tolerance` 0, else up to that relative difference.
void expect_same_figures(const Layout_figures& a, const Layout_figures& b, const std::string& what, double tolerance = 0)
{
  auto near = [&](double x, double y) { return std::abs(x - y) <= tolerance * std::max(std::abs(x), std::abs(y)); };
  ASSERT_EQ(a.cones.size(), b.cones.size()) << what;
  for(std::size_t k = 0; k < a.cones.size(); ++k)
  {
    EXPECT_LE(std::sqrt(CGAL::squared_distance(a.cones[k].first, b.cones[k].first)), tolerance) << what << ": cone " << k;
    EXPECT_EQ(a.cones[k].second, b.cones[k].second) << what << ": cone " << k;
  }
  EXPECT_TRUE(near(a.modulus_mean, b.modulus_mean)) << what << ": " << a.modulus_mean << " " << b.modulus_mean;
  EXPECT_TRUE(near(a.modulus_max, b.modulus_max)) << what << ": " << a.modulus_max << " " << b.modulus_max;
  EXPECT_TRUE(near(a.grid_spacing, b.grid_spacing)) << what << ": " << a.grid_spacing << " " << b.grid_spacing;
  EXPECT_EQ(a.quads, b.quads) << what;
  EXPECT_EQ(a.quad_vertices, b.quad_vertices) << what;
  EXPECT_EQ(a.s_isothermic_faces, b.s_isothermic_faces) << what;
  EXPECT_EQ(a.incircles, b.incircles) << what;
}

using Component_layouts = QL::Connected_component_layouts<Mesh>;

// Every one of the `vertices` and `faces` of the input is in exactly one component and back.
void expect_bijective_maps(const Mesh& input, std::size_t vertices, std::size_t faces, const Component_layouts& layouts)
{
  std::size_t component_vertices = 0, component_faces = 0;
  for(std::size_t c = 0; c < layouts.number_of_components(); ++c)
  {
    for(auto v : layouts.component_mesh(c).vertices())
    {
      const auto w = layouts.input_vertex(c, v);
      if(w == Mesh::null_vertex()) continue; // inserted by the layout
      ++component_vertices;
      EXPECT_EQ(layouts.component_vertex(w), std::make_pair(c, v));
      EXPECT_EQ(input.point(w), layouts.component_mesh(c).point(v));
    }
    for(auto f : layouts.component_mesh(c).faces())
    {
      const auto g = layouts.input_face(c, f);
      if(g == Mesh::null_face()) continue;
      ++component_faces;
      EXPECT_EQ(layouts.component_face(g), std::make_pair(c, f));
    }
  }
  EXPECT_EQ(component_vertices, vertices);
  EXPECT_EQ(component_faces, faces);
}

} // namespace

TEST(Components, EachComponentIsLaidOutAsAlone)
{
  // A disk with two lemons and a closed ellipsoid with four umbilics, apart in one mesh.
  const Reference_mesh& disk = reference("paraboloid", 1200);
  const Reference_mesh& ellipsoid = reference("closed-ellipsoid", 1200);
  const Reference_mesh joined = side_by_side({&disk, &ellipsoid}, 5.0);
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(joined, mesh);
  Component_layouts layouts(mesh);
  ASSERT_EQ(layouts.number_of_components(), 2u);
  EXPECT_EQ(layouts.number_of_faces(0), disk.triangles.size());
  EXPECT_EQ(layouts.topology(0).boundary_loops, 1u);
  EXPECT_EQ(layouts.topology(1).boundary_loops, 0u);
  layouts.compute();
  EXPECT_EQ(mesh.number_of_vertices(), joined.points.size()) << "the input mesh is not changed";
  expect_bijective_maps(mesh, joined.points.size(), joined.triangles.size(), layouts);

  // Each alone, with the options the component had (the grid spacing of the whole mesh).
  std::size_t quads = 0, optimised = 0, incircles = 0;
  for(std::size_t c = 0; c < 2; ++c)
  {
    Reference_mesh alone = c == 0 ? disk : ellipsoid;
    for(Vec3& p : alone.points) p += Vec3(double(c) * 5.0, 0, 0);
    Mesh alone_mesh = soup_mesh(alone);
    QL::Quasiisothermic_mesh_layout<Mesh> layout(alone_mesh);
    layout.compute(layouts.options(c));
    expect_same_figures(figures_of(layouts.layout(c)), figures_of(layout), "component " + std::to_string(c));
    EXPECT_EQ(layouts.quad_faces(c).size(), num_faces(layout.quad_mesh()));
    quads += num_faces(layout.quad_mesh());
    optimised += num_faces(layout.s_isothermic_mesh());
    incircles += layout.incircles().size();
  }
  EXPECT_EQ(figures_of(layouts.layout(0)).cones.size(), 2u) << "the paraboloid's two lemons";
  EXPECT_EQ(figures_of(layouts.layout(1)).cones.size(), 4u) << "the ellipsoid's four umbilics";
  // The same up to the mean edge length the boundary sliver splits changed.
  EXPECT_NEAR(layouts.report(0).parameterization.grid_spacing, layouts.report(1).parameterization.grid_spacing,
              1e-3 * layouts.report(0).parameterization.grid_spacing)
    << "one grid on both components";
  EXPECT_EQ(num_faces(layouts.quad_mesh()), quads);
  EXPECT_EQ(num_faces(layouts.s_isothermic_mesh()), optimised);
  EXPECT_EQ(layouts.incircles().size(), incircles);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(layouts.s_isothermic_mesh()));
  // An incircle of the joined mesh is the component's, on the face it was copied to.
  const auto& circle = layouts.incircles().back();
  const auto& own = layouts.layout(1).incircles().back();
  EXPECT_EQ(circle.second.center, own.second.center);
  EXPECT_EQ(layouts.s_isothermic_faces(1).at(std::size_t(own.first)), circle.first);

  // The components in the other order: the same layouts, numbered the other way (up to the
  // round-off of the mean edge length summed in another order).
  Reference_mesh moved = side_by_side({&ellipsoid, &disk}, 0.0);
  for(std::size_t i = 0; i < ellipsoid.points.size(); ++i) moved.points[i] += Vec3(5.0, 0, 0);
  Mesh swapped_mesh;
  Reference_surfaces::copy_to_polygon_mesh(moved, swapped_mesh);
  Component_layouts swapped_layouts(swapped_mesh);
  swapped_layouts.compute();
  for(std::size_t c = 0; c < 2; ++c)
    expect_same_figures(figures_of(layouts.layout(c)), figures_of(swapped_layouts.layout(1 - c)),
                        "swapped component " + std::to_string(c), 1e-6);

  // Cones on input vertices, given back: each goes to its component.
  QL::Quasiisothermic_layout_options options;
  options.last_stage = QL::Pipeline_stage::layout;
  options.cone_placement = QL::Cone_placement::nearest_vertex;
  Mesh found_mesh;
  Reference_surfaces::copy_to_polygon_mesh(joined, found_mesh);
  Component_layouts found(found_mesh);
  found.compute(options);
  std::vector<QL::Cone<vertex_descriptor>> cones;
  for(std::size_t c = 0; c < 2; ++c)
    for(const auto& k : found.report(c).cones) cones.push_back({found.input_vertex(c, k.vertex), k.curvature_over_pi});
  ASSERT_EQ(cones.size(), 6u);
  Mesh given_mesh;
  Reference_surfaces::copy_to_polygon_mesh(joined, given_mesh);
  Component_layouts given(given_mesh);
  given.set_cones(cones);
  options.cones = QL::Cone_choice::given;
  given.compute(options);
  for(std::size_t c = 0; c < 2; ++c)
  {
    std::set<vertex_descriptor> expected, used;
    for(const auto& k : cones)
      if(given.component_vertex(k.vertex).first == c) expected.insert(k.vertex);
    for(const auto& k : given.report(c).cones) used.insert(given.input_vertex(c, k.vertex));
    EXPECT_EQ(used, expected) << "component " << c;
    EXPECT_EQ(expected.size(), c == 0 ? 2u : 4u);
  }
}

TEST(Components, OneComponentIsThePipeline)
{
  const Reference_mesh& ellipsoid = reference("closed-ellipsoid", 800);
  Mesh mesh, alone;
  Reference_surfaces::copy_to_polygon_mesh(ellipsoid, mesh);
  Reference_surfaces::copy_to_polygon_mesh(ellipsoid, alone);
  Component_layouts layouts(mesh);
  ASSERT_EQ(layouts.number_of_components(), 1u);
  const std::size_t vertices = mesh.number_of_vertices(), faces = mesh.number_of_faces();
  layouts.compute();
  QL::Quasiisothermic_mesh_layout<Mesh> layout(alone);
  layout.compute();
  expect_same_figures(figures_of(layouts.layout(0)), figures_of(layout), "one component");
  EXPECT_EQ(&layouts.component_mesh(0), &mesh) << "laid out in place";
  EXPECT_EQ(mesh.number_of_vertices(), alone.number_of_vertices()) << "the same vertices inserted";
  EXPECT_EQ(num_faces(layouts.quad_mesh()), num_faces(layout.quad_mesh()));
  EXPECT_EQ(layouts.incircles().size(), layout.incircles().size());
  expect_bijective_maps(mesh, vertices, faces, layouts);
}

TEST(Components, ComponentOfGenusOneIsNamed)
{
  // A disk and a closed torus (8 x 8 quads, each split): the torus is refused by its number.
  const Reference_mesh& disk = reference("paraboloid", 400);
  Reference_mesh torus;
  const int n = 8;
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      const double u = 2 * QL::internal::pi * i / n, v = 2 * QL::internal::pi * j / n;
      torus.points.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      const int a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % n) * n + (i + 1) % n, d = ((j + 1) % n) * n + i;
      torus.triangles.push_back({a, b, c});
      torus.triangles.push_back({a, c, d});
    }
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(side_by_side({&disk, &torus}, 10.0), mesh);
  Component_layouts layouts(mesh);
  ASSERT_EQ(layouts.number_of_components(), 2u);
  EXPECT_EQ(layouts.topology(1).genus, 1);
  try
  {
    layouts.compute();
    ADD_FAILURE() << "a torus was laid out";
  }
  catch(const std::invalid_argument& e)
  {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("component 2 of 2 (128 faces): ", 0), 0u) << message;
    EXPECT_NE(message.find("genus 1"), std::string::npos) << message;
  }
}
