// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Surfaces other than disks: with holes, closed, with handles. The cut graph's topology,
// Gauss-Bonnet per boundary loop, and the whole pipeline on reference surfaces with exact
// principal directions: a catenoid band, Enneper's surface with two holes, the roof with two
// openings and a closed triaxial ellipsoid. For handles: the tree-cotree loops, the loop
// turnings against the cone rule and known fields, the derivatives and the solve of the
// holonomy constraints, and the pipeline on a closed torus and a genus-2 surface.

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

TEST(Components, ComponentOfGenusOneIsLaidOut)
{
  // A disk and a closed torus: each component is laid out, the torus with its two handle loops.
  const Reference_mesh& disk = reference("paraboloid", 400);
  const Reference_mesh torus = Reference_surfaces::make_closed_torus_mesh(3, 1, 800);
  Mesh mesh;
  Reference_surfaces::copy_to_polygon_mesh(side_by_side({&disk, &torus}, 10.0), mesh);
  Component_layouts layouts(mesh);
  ASSERT_EQ(layouts.number_of_components(), 2u);
  EXPECT_EQ(layouts.topology(0).genus, 0);
  EXPECT_EQ(layouts.topology(1).genus, 1);
  layouts.compute();
  EXPECT_EQ(layouts.report(0).parameterization.handles.loops, 0u);
  EXPECT_EQ(layouts.report(1).parameterization.handles.loops, 2u);
  EXPECT_TRUE(CGAL::is_closed(layouts.layout(1).quad_mesh())) << "the torus's quad mesh is closed";
}

// ---------------------------------------------------------------------------------------
// Surfaces with handles.
// ---------------------------------------------------------------------------------------

namespace {

namespace QI = QL::internal;

const Reference_mesh& closed_torus()
{
  static const Reference_mesh m = Reference_surfaces::make_closed_torus_mesh(3, 1, 3000);
  return m;
}

const Reference_mesh& genus_two()
{
  static const Reference_mesh m = Reference_surfaces::make_genus_two_mesh(3000);
  return m;
}

// The mesh of a reference, its flat index (edges numbered by the edge index map, as the
// parameterization numbers them) and its input log lengths.
struct Indexed_reference
{
  Mesh mesh;
  QI::Indexed_triangle_mesh indexed;
  std::vector<double> length, log_length;

  explicit Indexed_reference(const Reference_mesh& ref)
  {
    Reference_surfaces::copy_to_polygon_mesh(ref, mesh);
    indexed = QI::make_indexed_triangle_mesh(mesh, CGAL::parameters::edge_index_map(get(CGAL::edge_index, mesh)));
    for(const auto& e : indexed.edge_vertices)
    {
      length.push_back((indexed.points[std::size_t(e[0])] - indexed.points[std::size_t(e[1])]).norm());
      log_length.push_back(std::log(length.back()));
    }
  }

  // The corner angles of the input metric.
  std::vector<double> corner_angles() const
  {
    std::vector<double> angle(3 * indexed.number_of_faces());
    for(std::size_t f = 0; f < indexed.number_of_faces(); ++f)
    {
      std::array<double, 3> l, a, cot;
      for(int k = 0; k < 3; ++k) l[std::size_t(k)] = length[std::size_t(indexed.edge_opposite(int(f), k))];
      QI::triangle_angles_from_lengths(l, a, cot);
      for(int k = 0; k < 3; ++k) angle[3 * f + std::size_t(k)] = a[std::size_t(k)];
    }
    return angle;
  }

  // The line angles of the field `dmax` (per vertex), per edge of the flat index.
  std::vector<double> edge_alpha(const std::vector<Vec3>& dmax)
  {
    auto d = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:field_dmax").first;
    for(auto v : mesh.vertices()) d[v] = Kernel::Vector_3(dmax[v].x(), dmax[v].y(), dmax[v].z());
    auto alpha = mesh.add_property_map<Mesh::Edge_index, double>("e:field_alpha").first;
    QL::compute_curvature_line_angles(mesh, d, alpha);
    std::vector<double> a;
    for(auto e : mesh.edges()) a.push_back(alpha[e]);
    mesh.remove_property_map(d);
    mesh.remove_property_map(alpha);
    return a;
  }
};

// The dual loop around interior vertex v, counterclockwise (v on its left).
QI::Dual_loop loop_around(const QI::Indexed_triangle_mesh& mesh, int v)
{
  QI::Dual_loop loop;
  const int begin = mesh.star_offsets[std::size_t(v)], end = mesh.star_offsets[std::size_t(v) + 1];
  for(int j = begin; j < end; ++j)
  {
    loop.faces.push_back(mesh.star_corners[std::size_t(j)] / 3);
    loop.edges.push_back(mesh.star_edges[std::size_t(j + 1 < end ? j + 1 : begin)]);
  }
  return loop;
}

std::vector<Vec3> exact_dmax(const Reference_mesh& ref)
{
  std::vector<Vec3> d;
  for(const auto& f : ref.frames) d.push_back(f.dmax);
  return d;
}

// The number of times a loop of faces winds around the z axis, from its face centroids.
int winding_around_axis(const QI::Indexed_triangle_mesh& mesh, const QI::Dual_loop& loop)
{
  double turn = 0;
  auto angle = [&](int f) {
    Vec3 c = Vec3::Zero();
    for(int v : mesh.corner_vertex[std::size_t(f)]) c += mesh.points[std::size_t(v)] / 3;
    return std::atan2(c.y(), c.x());
  };
  for(std::size_t i = 0; i < loop.faces.size(); ++i)
    turn += QI::wrap_to_pi(angle(loop.faces[(i + 1) % loop.faces.size()]) - angle(loop.faces[i]));
  return int(std::lround(turn / (2 * QI::pi)));
}

} // namespace

TEST(Handles, TreeCotreeCutsEverySurfaceIntoADisk)
{
  for(const Reference_mesh* ref : {&closed_torus(), &genus_two()})
  {
    Indexed_reference r(*ref);
    const long long genus = QI::surface_topology(r.indexed).genus;
    std::vector<char> cut(r.indexed.number_of_edges(), 0);
    const QI::Handle_loops loops = QI::compute_handle_loops(r.indexed, genus, cut, {}, r.length);
    ASSERT_EQ((long long)loops.dual_loops.size(), 2 * genus) << ref->name;
    auto seam = r.mesh.add_property_map<Mesh::Edge_index, bool>("e:seam", false).first;
    for(auto e : r.mesh.edges()) seam[e] = cut[std::size_t(e)] != 0;
    EXPECT_EQ(cut_mesh_euler_characteristic(r.mesh, seam), 1) << ref->name << ": the cut mesh is a disk";
    for(std::size_t l = 0; l < loops.dual_loops.size(); ++l)
    {
      const QI::Dual_loop& loop = loops.dual_loops[l];
      std::size_t crossings = 0;
      for(std::size_t i = 0; i < loop.faces.size(); ++i)
      {
        // Consecutive faces share the listed edge.
        const auto& sides = r.indexed.edge_sides[std::size_t(loop.edges[i])];
        const int a = loop.faces[i], b = loop.faces[(i + 1) % loop.faces.size()];
        EXPECT_TRUE((sides[0] / 3 == a && sides[1] / 3 == b) || (sides[0] / 3 == b && sides[1] / 3 == a)) << ref->name;
        if(cut[std::size_t(loop.edges[i])]) ++crossings;
      }
      EXPECT_EQ(crossings, 1u) << ref->name << ": dual loop " << l << " crosses the cut only at its generator";
      EXPECT_EQ(loop.edges.back(), loops.generator_edges[l]);
    }
  }
}

TEST(Handles, TurningAroundAVertexIsItsAngleSumAndTheFieldsConeAngle)
{
  // The loop turning generalises the angle sum and the cone rule: around a vertex, the
  // turning is the angle sum, and the field asks for 2 pi where it has no singularity:
  // everywhere on the closed torus with its exact principal directions, and away from the
  // umbilics on the genus-2 surface (the edge field's singularities lie in faces near them).
  for(const Reference_mesh* ref : {&closed_torus(), &genus_two()})
  {
    Indexed_reference r(*ref);
    const std::vector<double> angle = r.corner_angles(), alpha = r.edge_alpha(exact_dmax(*ref));
    const double away = 5 * ref->mean_edge_length();
    double worst = 0;
    std::size_t regular = 0, regular_at_2pi = 0;
    for(int v = 0; v < int(r.indexed.number_of_vertices()); ++v)
    {
      const QI::Dual_loop loop = loop_around(r.indexed, v);
      const std::vector<QI::Loop_turn> turns = QI::loop_turns(r.indexed.side_edge, loop);
      double sum = 0;
      for(int j = r.indexed.star_offsets[std::size_t(v)]; j < r.indexed.star_offsets[std::size_t(v) + 1]; ++j)
        sum += angle[std::size_t(r.indexed.star_corners[std::size_t(j)])];
      worst = std::max(worst, std::abs(QI::loop_turning(turns, angle) - sum));
      double nearest = 1e300;
      for(const auto& u : ref->umbilics) nearest = std::min(nearest, (r.indexed.points[std::size_t(v)] - u.position).norm());
      if(nearest < away) continue;
      ++regular;
      regular_at_2pi += QI::field_aligned_turning(turns, loop, angle, alpha) == 2 * QI::pi;
    }
    std::printf("%s: turning - angle sum up to %.2g; %zu of %zu vertices away from the umbilics ask for 2 pi\n",
                ref->name.c_str(), worst, regular_at_2pi, regular);
    EXPECT_LE(worst, 1e-12) << ref->name;
    EXPECT_EQ(regular_at_2pi, regular) << ref->name;
  }
}

TEST(Handles, HolonomyOfKnownFieldsOnTheTorus)
{
  // The principal field of a torus of revolution asks for no turning along any loop against
  // the flat metric (its holonomy is trivial); the field turned by half the angle about the
  // axis turns by pi once around the axis, so it asks for pi more along a loop that winds
  // once around it, and nothing more along a meridian.
  const Reference_mesh& ref = closed_torus();
  Indexed_reference r(ref);
  std::vector<char> cut(r.indexed.number_of_edges(), 0);
  const QI::Handle_loops loops = QI::compute_handle_loops(r.indexed, 1, cut, {}, r.length);
  std::vector<Vec3> twisted;
  for(std::size_t v = 0; v < ref.points.size(); ++v)
  {
    const double half = 0.5 * std::atan2(ref.points[v].y(), ref.points[v].x());
    twisted.push_back(std::cos(half) * ref.frames[v].dmax + std::sin(half) * ref.frames[v].dmin);
  }
  const std::vector<double> angle = r.corner_angles(), principal = r.edge_alpha(exact_dmax(ref)),
                            turned = r.edge_alpha(twisted);
  std::set<int> windings;
  for(const QI::Dual_loop& loop : loops.dual_loops)
  {
    const std::vector<QI::Loop_turn> turns = QI::loop_turns(r.indexed.side_edge, loop);
    const double a = QI::field_aligned_turning(turns, loop, angle, principal);
    const double b = QI::field_aligned_turning(turns, loop, angle, turned);
    const int winding = winding_around_axis(r.indexed, loop);
    windings.insert(std::abs(winding));
    EXPECT_NEAR(std::remainder(a, 2 * QI::pi), 0, 1e-12) << "a multiple of 2 pi";
    EXPECT_NEAR(std::remainder(b - a - QI::pi * winding, 2 * QI::pi), 0, 1e-12) << "winding " << winding;
  }
  EXPECT_TRUE(windings.count(1) || windings.size() == 2) << "the two loops make a basis: one winds around the axis";
}

TEST(Handles, ConstrainedSystemDerivativesMatchFiniteDifferences)
{
  for(const Reference_mesh* ref : {&closed_torus(), &genus_two()})
  {
    Indexed_reference r(*ref);
    const long long genus = QI::surface_topology(r.indexed).genus;
    std::vector<char> cut(r.indexed.number_of_edges(), 0);
    const QI::Handle_loops loops = QI::compute_handle_loops(r.indexed, genus, cut, {}, r.length);
    const std::vector<double> target(r.indexed.number_of_vertices(), 2 * QI::pi),
      loop_target(loops.dual_loops.size(), 0.0);
    const QI::Intrinsic_triangulation tri(r.indexed, r.log_length, cut);
    const QI::Holonomy_constrained_system system(tri, target, loops.dual_loops, loop_target);
    std::mt19937 rng(3);
    std::normal_distribution<double> normal;
    std::vector<double> u(target.size()), w(r.length.size()), du(u.size()), dw(w.size());
    for(double& x : u) x = 0.01 * normal(rng);
    for(double& x : w) x = 0.01 * normal(rng);
    for(double& x : du) x = normal(rng);
    for(double& x : dw) x = normal(rng);
    QI::Holonomy_constrained_system::State s, plus, minus;
    system.evaluate(u, w, s);
    ASSERT_EQ(s.degenerate, 0u);
    const auto [angle_derivative, turning_derivative] = system.jacobian_times(s, du, dw);
    const double h = 1e-6;
    std::vector<double> up(u), um(u), wp(w), wm(w);
    for(std::size_t i = 0; i < u.size(); ++i) up[i] += h * du[i], um[i] -= h * du[i];
    for(std::size_t e = 0; e < w.size(); ++e) wp[e] += h * dw[e], wm[e] -= h * dw[e];
    system.evaluate(up, wp, plus);
    system.evaluate(um, wm, minus);
    double angle_error = 0, turning_error = 0;
    for(std::size_t i = 0; i < u.size(); ++i)
      angle_error = std::max(angle_error, std::abs((plus.angle_error[i] - minus.angle_error[i]) / (2 * h) -
                                                   angle_derivative[Eigen::Index(i)]));
    for(Eigen::Index l = 0; l < turning_derivative.size(); ++l)
      turning_error = std::max(turning_error, std::abs((plus.turning_error[l] - minus.turning_error[l]) / (2 * h) -
                                                       turning_derivative[l]));
    std::printf("%s: angle sums' derivative off by %.2g (of %.3g), turnings' by %.2g (of %.3g)\n", ref->name.c_str(),
                angle_error, angle_derivative.cwiseAbs().maxCoeff(), turning_error, turning_derivative.cwiseAbs().maxCoeff());
    EXPECT_LE(angle_error, 1e-6 * std::max(1.0, angle_derivative.cwiseAbs().maxCoeff())) << ref->name;
    EXPECT_LE(turning_error, 1e-6 * std::max(1.0, turning_derivative.cwiseAbs().maxCoeff())) << ref->name;
  }
}

namespace {

// The genus-2 surface with a -pi cone at the vertex nearest each exact umbilic, its
// conformal metric, its handle loops and their turnings in that metric.
struct Genus_two_metric
{
  Indexed_reference r{genus_two()};
  std::vector<char> cut;
  QI::Handle_loops loops;
  std::vector<double> target, u, turning;

  Genus_two_metric()
  {
    const std::size_t n = r.indexed.number_of_vertices();
    target.assign(n, 2 * QI::pi);
    for(const auto& umbilic : genus_two().umbilics)
    {
      int nearest = 0;
      for(int v = 0; v < int(n); ++v)
        if((r.indexed.points[std::size_t(v)] - umbilic.position).norm() <
           (r.indexed.points[std::size_t(nearest)] - umbilic.position).norm())
          nearest = v;
      target[std::size_t(nearest)] = 3 * QI::pi;
    }
    QL::Discrete_conformal_map_solver<Mesh> solver;
    auto length_map = r.mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
    for(auto e : r.mesh.edges()) length_map[e] = r.length[std::size_t(e)];
    auto target_map = r.mesh.add_property_map<vertex_descriptor, double>("v:target").first;
    auto u_map = r.mesh.add_property_map<vertex_descriptor, double>("v:u", 0).first;
    for(auto v : r.mesh.vertices()) target_map[v] = target[std::size_t(v)];
    solver.solve(r.mesh, length_map, target_map, u_map);
    for(auto v : r.mesh.vertices()) u.push_back(u_map[v]);
    cut.assign(r.indexed.number_of_edges(), 0);
    loops = QI::compute_handle_loops(r.indexed, 2, cut, {}, r.length);
    const QI::Intrinsic_triangulation tri(r.indexed, r.log_length, cut);
    const std::vector<double> zero_targets(4, 0.0), w(r.length.size(), 0.0);
    QI::Holonomy_constrained_system::State s;
    QI::Holonomy_constrained_system(tri, target, loops.dual_loops, zero_targets).evaluate(u, w, s);
    for(Eigen::Index l = 0; l < s.turning_error.size(); ++l) turning.push_back(s.turning_error[l]);
  }
};

} // namespace

TEST(Handles, ConstrainedSolveMeetsEveryLoop)
{
  // From the conformal metric, the loops are turned by 0.3 rad each, one way or the other:
  // the solve meets the angle sums and the turnings to 1e-10, flipping where the metric
  // needs it; shifting u by a constant (the gauge) changes nothing; a flat torus without
  // cones cannot turn, which the solve says.
  const Genus_two_metric g;
  ASSERT_EQ(g.loops.dual_loops.size(), 4u);
  for(double shift : {0.3, -0.3})
  {
    std::vector<double> loop_target;
    for(double t : g.turning) loop_target.push_back(t + shift);
    double deformation[2] = {0, 0};
    for(double gauge : {0.0, 2.5})
    {
      // No edge fixed: the solve may flip any (the pipeline keeps its cut).
      QI::Intrinsic_triangulation tri(g.r.indexed, g.r.log_length, std::vector<char>(g.cut.size(), 0));
      std::vector<double> u = g.u;
      for(double& x : u) x += gauge;
      QL::Default_sparse_cholesky_solver_traits traits;
      const QI::Holonomy_solve_result result =
        QI::solve_conformal_with_holonomy(traits, tri, g.target, g.loops.dual_loops, loop_target, u, 1e-10, 50);
      std::printf("shift %.1f, gauge %.1f: %zu Newton steps, residuals", shift, gauge, result.iterations);
      for(std::size_t l = 0; l < 4; ++l)
      {
        std::printf(" %.2g -> %.2g", result.residual_before[l], result.residual_after[l]);
        EXPECT_NEAR(result.residual_before[l], -shift, 1e-12);
        EXPECT_LE(std::abs(result.residual_after[l]), 1e-10);
      }
      std::printf(", angle error %.2g, deformation up to %.3g (rms %.3g), %zu flips\n", result.max_angle_error,
                  result.max_deformation, result.rms_deformation, result.flips);
      EXPECT_LE(result.max_angle_error, 1e-10);
      deformation[gauge == 0 ? 0 : 1] = result.rms_deformation;
    }
    // The flips of the line search follow round-off, so the metrics need not be the same
    // edge for edge; the size of the deformation is.
    EXPECT_NEAR(deformation[1], deformation[0], 0.1 * deformation[0]) << "the deformation does not depend on the gauge";
  }

  Indexed_reference torus(closed_torus());
  std::vector<char> cut(torus.indexed.number_of_edges(), 0);
  const QI::Handle_loops loops = QI::compute_handle_loops(torus.indexed, 1, cut, {}, torus.length);
  QI::Intrinsic_triangulation tri(torus.indexed, torus.log_length, cut);
  const std::vector<double> target(torus.indexed.number_of_vertices(), 2 * QI::pi), loop_target{0.2, 0.0};
  std::vector<double> u;
  {
    // From the flat metric, where the deformations' effect vanishes.
    auto length_map = torus.mesh.add_property_map<Mesh::Edge_index, double>("e:length").first;
    for(auto e : torus.mesh.edges()) length_map[e] = torus.length[std::size_t(e)];
    auto target_map = torus.mesh.add_property_map<vertex_descriptor, double>("v:target", 2 * QI::pi).first;
    auto u_map = torus.mesh.add_property_map<vertex_descriptor, double>("v:u", 0).first;
    QL::Discrete_conformal_map_solver<Mesh>().solve(torus.mesh, length_map, target_map, u_map);
    for(auto v : torus.mesh.vertices()) u.push_back(u_map[v]);
  }
  QL::Default_sparse_cholesky_solver_traits traits;
  try
  {
    QI::solve_conformal_with_holonomy(traits, tri, target, loops.dual_loops, loop_target, u, 1e-10, 50);
    ADD_FAILURE() << "a flat torus was given holonomy";
  }
  catch(const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no deformation changes"), std::string::npos) << e.what();
  }
}

TEST(Handles, WholePipelineOnTheClosedTorusAndTheGenusTwoSurface)
{
  for(const Reference_mesh* ref : {&closed_torus(), &genus_two()})
  {
    Mesh mesh;
    Reference_surfaces::copy_to_polygon_mesh(*ref, mesh);
    QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
    QL::Quasiisothermic_layout_options options;
    options.cone_placement = QL::Cone_placement::nearest_vertex; // the exact directions stay known at the vertices
    const auto& r = layout.compute(options);
    ASSERT_TRUE(r.ran(QL::Pipeline_stage::optimize)) << ref->name;
    const QL::Handle_holonomy_report& h = r.parameterization.handles;
    const auto alpha = exact_alpha(mesh, *ref);
    const QL::Modulus_statistics q = QL::compute_modulus(mesh, alpha, layout.uv());
    const double residual = std::max({r.s_isothermic.after.planarity.max, r.s_isothermic.after.incircle.max,
                                      r.s_isothermic.after.touch.max});
    double worst_before = 0, worst_after = 0;
    for(double x : h.residual_before) worst_before = std::max(worst_before, std::abs(x));
    for(double x : h.residual_after) worst_after = std::max(worst_after, std::abs(x));
    const Mesh& quads = layout.quad_mesh();
    std::printf("%s: genus %lld, %zu cones, %zu loops (holonomy residual %.2g -> %.2g, %zu Newton steps), Q mean "
                "%.3g max %.3g against the exact directions, seam defect %.2g, %zu of %zu faces quads, chi %ld, "
                "S-isothermic residual %.2g, movement %.3g%%\n",
                ref->name.c_str(), r.topology.genus, r.cones.size(), h.loops, worst_before, worst_after, h.iterations,
                q.mean, q.max, r.seamless ? r.seamless->max_seam_defect : -1.0, r.s_isothermic.quads,
                r.s_isothermic.faces, r.quad_mesh_euler_characteristic, residual, 100 * r.s_isothermic.max_displacement);
    EXPECT_EQ(h.genus, ref == &closed_torus() ? 1 : 2);
    EXPECT_EQ((long long)h.loops, 2 * h.genus);
    EXPECT_LE(worst_after, 1e-9) << ref->name;
    ASSERT_TRUE(r.seamless) << ref->name;
    EXPECT_LE(r.seamless->max_seam_defect, 1e-6) << ref->name;
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(quads)) << ref->name;
    EXPECT_TRUE(CGAL::is_closed(quads)) << ref->name;
    EXPECT_EQ(r.quad_mesh_euler_characteristic, 2 - 2 * h.genus) << ref->name;
    if(ref == &closed_torus())
    {
      EXPECT_TRUE(r.cones.empty()) << "a torus of revolution has no umbilic";
      EXPECT_LE(q.mean, 0.002);
      EXPECT_EQ(r.s_isothermic.quads, r.s_isothermic.faces) << "quads only";
      EXPECT_LE(residual, 1e-6);
      EXPECT_LE(r.s_isothermic.max_displacement, 0.002);
    }
    else
      EXPECT_GE(double(r.s_isothermic.quads), 0.85 * double(r.s_isothermic.faces));
  }
}
