// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reading and checking qiso's input: OFF, OBJ or PLY through CGAL's readers, guarded
// against absurd header counts, then checked for everything the method needs (finite
// coordinates, valid indices, a manifold, connected, triangulated disk). Every refusal
// is an Input_error whose message names what was found and where.

#ifndef QISO_INPUT_MESH_H
#define QISO_INPUT_MESH_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point_3>;

/// Input that qiso cannot take: reported as one line, exit code 1, no output written.
struct Input_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// The checked input: a triangulated, manifold, connected disk. Vertex `i` of `mesh` is
/// vertex `i` of the file.
struct Input_mesh
{
  Mesh mesh;
  std::string path;
  std::string format;          // "off", "obj" or "ply"
  std::size_t file_vertices = 0;
  std::size_t file_faces = 0;  // polygons in the file
  std::size_t triangulated_faces = 0; // polygons with more than three sides, triangulated
};

namespace internal {

inline std::string lower_extension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  if(!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Refuses header counts that the file cannot hold, before a reader allocates for them:
// every vertex and every face needs at least two bytes of text (one for binary PLY).
inline void check_header_counts(const std::string& path, const std::string& format, std::uintmax_t bytes)
{
  std::ifstream in(path, std::ios::binary);
  auto refuse = [&](const std::string& what, unsigned long long count) {
    throw Input_error("'" + path + "' announces " + std::to_string(count) + " " + what + " but holds only " +
                      std::to_string(bytes) + " bytes: truncated or corrupt header");
  };
  if(format == "off")
  {
    std::string keyword;
    in >> keyword; // OFF, COFF, NOFF, STOFF, ...
    if(keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
    {
      // Some writers put the counts on the keyword line; anything else is not OFF.
      throw Input_error("'" + path + "' is not an OFF file (no OFF header)");
    }
    // Skip comment lines between the keyword and the counts.
    std::string token;
    std::vector<long double> counts;
    while(counts.size() < 3 && in >> token)
    {
      if(token[0] == '#')
      {
        std::getline(in, token);
        continue;
      }
      std::istringstream ss(token);
      long double v;
      if(!(ss >> v) || v < 0 || v != std::floor(v))
        throw Input_error("'" + path + "' has a malformed OFF header (counts expected, got '" + token + "')");
      counts.push_back(v);
    }
    if(counts.size() < 2) throw Input_error("'" + path + "' is truncated: its OFF header has no vertex and face counts");
    if(counts[0] * 2 > bytes) refuse("vertices", (unsigned long long)counts[0]);
    if(counts[1] * 2 > bytes) refuse("faces", (unsigned long long)counts[1]);
  }
  else if(format == "ply")
  {
    std::string line;
    bool binary = false;
    std::getline(in, line);
    if(line.rfind("ply", 0) != 0) throw Input_error("'" + path + "' is not a PLY file (no 'ply' magic)");
    while(std::getline(in, line))
    {
      std::istringstream ss(line);
      std::string word, name;
      ss >> word;
      if(word == "format") binary = line.find("binary") != std::string::npos;
      if(word == "element")
      {
        long double count = -1;
        ss >> name >> count;
        if(count < 0) throw Input_error("'" + path + "' has a malformed PLY element line: '" + line + "'");
        if(count * (binary ? 1 : 2) > bytes) refuse(name + " elements", (unsigned long long)count);
      }
      if(word == "end_header") break;
    }
  }
}

inline bool is_finite(const Point_3& p)
{
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

} // namespace internal

/// Reads `path` and checks it; throws Input_error with the reason when qiso cannot take it.
inline Input_mesh read_input_mesh(const std::string& path)
{
  namespace fs = std::filesystem;
  namespace PMP = CGAL::Polygon_mesh_processing;
  Input_mesh result;
  result.path = path;

  std::error_code ec;
  if(!fs::exists(path, ec)) throw Input_error("cannot read '" + path + "': no such file");
  if(!fs::is_regular_file(path, ec)) throw Input_error("cannot read '" + path + "': not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if(ec) throw Input_error("cannot read '" + path + "': " + ec.message());
  if(bytes == 0) throw Input_error("'" + path + "' is empty");
  {
    std::ifstream probe(path);
    if(!probe) throw Input_error("cannot open '" + path + "' for reading");
  }
  result.format = internal::lower_extension(path);
  if(result.format != "off" && result.format != "obj" && result.format != "ply")
    throw Input_error("'" + path + "': unsupported format '." + result.format + "' (OFF, OBJ or PLY)");
  internal::check_header_counts(path, result.format, bytes);

  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool read_ok = false;
  try
  {
    read_ok = CGAL::IO::read_polygon_soup(path, points, polygons);
  }
  catch(const std::exception& e)
  {
    throw Input_error("cannot parse '" + path + "': " + e.what());
  }
  if(!read_ok) throw Input_error("cannot parse '" + path + "' as " + result.format + ": truncated or malformed");
  result.file_vertices = points.size();
  result.file_faces = polygons.size();
  if(points.empty()) throw Input_error("'" + path + "' has no vertices");
  if(polygons.empty()) throw Input_error("'" + path + "' has no faces");

  for(std::size_t i = 0; i < points.size(); ++i)
    if(!internal::is_finite(points[i]))
      throw Input_error("'" + path + "': vertex " + std::to_string(i) + " has a non-finite coordinate");

  std::vector<char> used(points.size(), 0);
  for(std::size_t f = 0; f < polygons.size(); ++f)
  {
    const auto& poly = polygons[f];
    if(poly.size() < 3)
      throw Input_error("'" + path + "': face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                        " vertices (at least 3 needed)");
    for(std::size_t k = 0; k < poly.size(); ++k)
    {
      if(poly[k] >= points.size())
        throw Input_error("'" + path + "': face " + std::to_string(f) + " refers to vertex " +
                          std::to_string((long long)poly[k]) + " of " + std::to_string(points.size()));
      for(std::size_t l = k + 1; l < poly.size(); ++l)
        if(poly[k] == poly[l])
          throw Input_error("'" + path + "': face " + std::to_string(f) + " uses vertex " + std::to_string(poly[k]) +
                            " twice");
      used[poly[k]] = 1;
    }
  }
  for(std::size_t i = 0; i < used.size(); ++i)
    if(!used[i]) throw Input_error("'" + path + "': vertex " + std::to_string(i) + " belongs to no face");

  // Edge manifoldness and consistent orientation: each directed edge once, each edge at
  // most twice.
  {
    std::map<std::pair<std::size_t, std::size_t>, int> directed;
    for(std::size_t f = 0; f < polygons.size(); ++f)
      for(std::size_t k = 0; k < polygons[f].size(); ++k)
      {
        std::size_t a = polygons[f][k], b = polygons[f][(k + 1) % polygons[f].size()];
        if(++directed[{a, b}] > 1)
        {
          const bool reversed_twin = directed.count({b, a}) && directed[{b, a}] > 0;
          throw Input_error("'" + path + "': edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is " +
                            (reversed_twin ? "shared by more than two faces (non-manifold edge)"
                                           : "used twice in the same direction (inconsistent face orientation "
                                             "or non-manifold edge)") +
                            ", at face " + std::to_string(f));
        }
      }
  }
  // Vertex manifoldness: the corners at a vertex must chain into a single fan.
  {
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> corners(points.size());
    for(const auto& poly : polygons)
      for(std::size_t k = 0; k < poly.size(); ++k)
        corners[poly[k]].emplace_back(poly[(k + poly.size() - 1) % poly.size()], poly[(k + 1) % poly.size()]);
    for(std::size_t v = 0; v < points.size(); ++v)
    {
      // Fans = corners - links, a link being a corner whose next neighbour is another
      // corner's previous one; a closed umbrella has one extra link.
      std::map<std::size_t, int> previous;
      for(const auto& c : corners[v]) ++previous[c.first];
      std::size_t links = 0;
      for(const auto& c : corners[v]) links += previous.count(c.second) ? 1 : 0;
      const std::size_t fans = corners[v].size() - std::min(links, corners[v].size() - 1);
      if(fans > 1)
        throw Input_error("'" + path + "': vertex " + std::to_string(v) + " is non-manifold (its faces form " +
                          std::to_string(fans) + " separate fans)");
    }
  }
  if(!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw Input_error("'" + path + "': the faces do not form a manifold polygon mesh");

  PMP::polygon_soup_to_polygon_mesh(points, polygons, result.mesh);
  if(result.mesh.number_of_vertices() != points.size())
    throw Input_error("'" + path + "': could not build a polygon mesh from the faces");

  for(auto f : faces(result.mesh))
    if(result.mesh.degree(f) > 3) ++result.triangulated_faces;
  if(result.triangulated_faces > 0 && !PMP::triangulate_faces(result.mesh))
    throw Input_error("'" + path + "': a polygon face could not be triangulated");

  // Topology: one component, one boundary loop, genus 0.
  {
    std::vector<int> component(result.mesh.number_of_faces(), -1);
    int components = 0;
    for(auto f0 : faces(result.mesh))
    {
      if(component[f0] >= 0) continue;
      std::vector<Mesh::Face_index> stack{f0};
      component[f0] = components;
      while(!stack.empty())
      {
        auto f = stack.back();
        stack.pop_back();
        for(auto h : CGAL::halfedges_around_face(result.mesh.halfedge(f), result.mesh))
        {
          auto g = result.mesh.face(result.mesh.opposite(h));
          if(g != Mesh::null_face() && component[g] < 0)
          {
            component[g] = components;
            stack.push_back(g);
          }
        }
      }
      ++components;
    }
    std::size_t loops = 0;
    std::vector<char> seen(result.mesh.number_of_halfedges(), 0);
    for(auto h : halfedges(result.mesh))
    {
      if(!result.mesh.is_border(h) || seen[h]) continue;
      ++loops;
      for(auto g : CGAL::halfedges_around_face(h, result.mesh)) seen[g] = 1;
    }
    const long long chi = (long long)result.mesh.number_of_vertices() - (long long)result.mesh.number_of_edges() +
                          (long long)result.mesh.number_of_faces();
    if(components > 1)
      throw Input_error("'" + path + "' has " + std::to_string(components) +
                        " connected components; the method needs one disk");
    if(loops == 0)
      throw Input_error("'" + path + "' is a closed surface (no boundary, Euler characteristic " +
                        std::to_string(chi) + "); the method needs a disk");
    const long long genus = (2 - (long long)loops - chi) / 2;
    if(loops > 1 || genus != 0)
      throw Input_error("'" + path + "' is not a disk: " + std::to_string(loops) + " boundary loop" +
                        (loops > 1 ? "s" : "") + ", genus " + std::to_string(genus) +
                        "; the method needs one boundary loop and genus 0");
  }

  // Degenerate triangles (collinear corners, decided exactly).
  for(auto f : faces(result.mesh))
  {
    auto h = result.mesh.halfedge(f);
    const Point_3& a = result.mesh.point(result.mesh.source(h));
    const Point_3& b = result.mesh.point(result.mesh.target(h));
    const Point_3& c = result.mesh.point(result.mesh.target(result.mesh.next(h)));
    if(CGAL::collinear(a, b, c))
      throw Input_error("'" + path + "': face " + std::to_string(std::size_t(f)) + " is degenerate (zero area)");
  }
  return result;
}

} // namespace qiso

#endif // QISO_INPUT_MESH_H
