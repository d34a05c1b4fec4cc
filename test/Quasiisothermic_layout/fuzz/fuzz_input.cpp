// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// libFuzzer target: qiso's reader and input checks, then the first stages of the package's
// pipeline.
//
// The first byte of an input selects the format (0: OFF, 1: OBJ, 2: PLY, 3: STL, modulo 4);
// the rest is the file's content. An input is fine when it is refused with an Input_error; an
// accepted input must be the checked disk qiso promises (triangulated, valid, one boundary
// loop, Euler characteristic 1, finite coordinates, no zero-area triangle, consistent maps
// between file and mesh vertices: file vertices of no face have no mesh vertex and keep
// their position, split copies of a vertex come after the others). Accepted meshes then go through the stages of
// Quasiisothermic_mesh_layout up to QISO_FUZZ_LAST_STAGE; it may refuse with a
// std::runtime_error or a std::invalid_argument (qiso's one-line errors), while any other
// exception, a sanitizer report, a crash or a timeout is a finding.

#include "../../../src/qiso/input_mesh.h"
#if QISO_FUZZ_STAGES
#include "../../../src/qiso/layout.h"
#endif

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#ifndef QISO_FUZZ_LAST_STAGE
#define QISO_FUZZ_LAST_STAGE 0 // curvature
#endif
#ifndef QISO_FUZZ_MAX_STAGE_VERTICES
#define QISO_FUZZ_MAX_STAGE_VERTICES 2000
#endif

namespace {

[[noreturn]] void finding(const char* what)
{
  std::fprintf(stderr, "qiso_fuzz_input: accepted input violates: %s\n", what);
  std::abort();
}

void check_accepted(const qiso::Input_mesh& input)
{
  const qiso::Mesh& m = input.mesh;
  if(!m.is_valid(false)) finding("valid halfedge structure");
  if(!CGAL::is_triangle_mesh(m)) finding("triangulated");
  if(m.has_garbage()) finding("no garbage");
  std::size_t loops = 0;
  std::vector<char> seen(m.number_of_halfedges(), 0);
  for(auto h : halfedges(m))
  {
    if(!m.is_border(h) || seen[h]) continue;
    ++loops;
    for(auto g : CGAL::halfedges_around_face(h, m)) seen[g] = 1;
  }
  // The connected components (across edges).
  std::vector<char> reached(m.number_of_faces(), 0);
  long long components = 0;
  for(auto start : faces(m))
  {
    if(reached[start]) continue;
    ++components;
    reached[start] = 1;
    std::vector<qiso::Mesh::Face_index> stack{start};
    while(!stack.empty())
    {
      const auto f = stack.back();
      stack.pop_back();
      for(auto h : CGAL::halfedges_around_face(m.halfedge(f), m))
      {
        const auto g = m.face(m.opposite(h));
        if(g == qiso::Mesh::null_face() || reached[g]) continue;
        reached[g] = 1;
        stack.push_back(g);
      }
    }
  }
  const long long chi = (long long)m.number_of_vertices() - (long long)m.number_of_edges() + (long long)m.number_of_faces();
  // Summed over the components, chi = 2 components - loops - 2 genus with the genus >= 0.
  const long long twice_genus = 2 * components - (long long)loops - chi;
  if(twice_genus < 0 || twice_genus % 2 != 0) finding("an orientable surface (2 components - boundary loops - chi even and >= 0)");
  for(auto v : vertices(m))
  {
    const auto& p = m.point(v);
    if(!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) finding("finite coordinates");
    if(m.is_isolated(v)) finding("no isolated vertex");
  }
  for(auto f : faces(m))
  {
    auto h = m.halfedge(f);
    if(CGAL::collinear(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h)))))
      finding("no zero-area triangle");
  }
  const qiso::Input_repairs& r = input.repairs;
  if(input.mesh_vertex_of_file_vertex.size() != input.file_vertices) finding("a mesh vertex entry per file vertex");
  if(input.file_vertex_of_mesh_vertex.size() != m.number_of_vertices()) finding("a file vertex per mesh vertex");
  std::size_t unreferenced = 0;
  std::vector<char> reached_vertex(m.number_of_vertices(), 0);
  for(std::size_t i = 0; i < input.file_vertices; ++i)
  {
    const std::size_t v = input.mesh_vertex_of_file_vertex[i];
    if(v == qiso::Input_mesh::no_mesh_vertex)
    {
      if(unreferenced >= input.unreferenced_points.size() || input.unreferenced_points[unreferenced].first != i)
        finding("the position of every file vertex of no face, in file order");
      ++unreferenced;
      continue;
    }
    if(v >= m.number_of_vertices()) finding("mesh vertex index in range");
    if(input.file_vertex_of_mesh_vertex[v] > i) finding("representative is the first duplicate");
    reached_vertex[v] = 1;
  }
  if(unreferenced != r.unreferenced_vertices || unreferenced != input.unreferenced_points.size())
    finding("unreferenced vertices counted");
  // The mesh vertices no file vertex maps to are the copies of split vertices, at the end.
  const std::size_t originals = m.number_of_vertices() - r.split_vertex_copies;
  if(r.split_vertex_copies > m.number_of_vertices() || (r.split_vertex_copies > 0) != (r.split_non_manifold_vertices > 0))
    finding("split vertices counted");
  for(std::size_t v = 0; v < m.number_of_vertices(); ++v)
  {
    if(bool(reached_vertex[v]) != (v < originals)) finding("the split copies after the other mesh vertices");
    if(v >= originals && input.mesh_vertex_count(input.file_vertex_of_mesh_vertex[v]) < 2)
      finding("a split copy stands for a split file vertex");
  }
  if(input.has_file_vertex_order())
    for(std::size_t i = 0; i < input.file_vertices; ++i)
      if(input.mesh_vertex_of_file_vertex[i] != i || m.number_of_vertices() != input.file_vertices)
        finding("file vertex order when nothing was merged, left out or split");
}

#if QISO_FUZZ_STAGES
void run_stages(qiso::Input_mesh& input)
{
  qiso::QL::Quasiisothermic_layout_options options;
  options.last_stage = qiso::QL::Pipeline_stage(QISO_FUZZ_LAST_STAGE);
  qiso::Layout layout(input.mesh);
  try
  {
    layout.compute(options);
  }
  catch(const std::runtime_error&)
  {
    // a refusal with a message, as qiso reports it
  }
  catch(const std::invalid_argument&)
  {
    // a mesh the method cannot take, named
  }
}
#endif

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if(size < 1) return 0;
  static const char* const formats[] = {"off", "obj", "ply", "stl"};
  const std::string format = formats[data[0] % 4];
  const std::string content(reinterpret_cast<const char*>(data + 1), size - 1);
  qiso::Input_mesh input;
  try
  {
    input = qiso::parse_input_mesh(content, format, "fuzz." + format);
  }
  catch(const qiso::Input_error&)
  {
    return 0;
  }
  check_accepted(input);
#if QISO_FUZZ_STAGES
  if(input.mesh.number_of_vertices() <= QISO_FUZZ_MAX_STAGE_VERTICES) run_stages(input);
#endif
  return 0;
}
