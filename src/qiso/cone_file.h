// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The cone file of --cones FILE: one `vertex_index curvature_over_pi` per line, the index
// counted in the input file's vertex order; blank lines and lines starting with '#' are
// skipped.

#ifndef QISO_CONE_FILE_H
#define QISO_CONE_FILE_H

#include "input_mesh.h"

#include <CGAL/Quasiisothermic_layout/Cone.h>

#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

using Mesh_cone = CGAL::Quasiisothermic_layout::Cone<Mesh::Vertex_index>;

namespace internal {

inline bool is_integer_token(const std::string& t, bool allow_sign)
{
  std::size_t i = (allow_sign && !t.empty() && (t[0] == '-' || t[0] == '+')) ? 1 : 0;
  if(i == t.size() || t.size() > 12) return false;
  for(std::size_t k = i; k < t.size(); ++k)
    if(!std::isdigit((unsigned char)t[k])) return false;
  return true;
}

} // namespace internal

/// Reads the cone file at `path` for the mesh of `input`. Refuses, naming the line:
/// malformed lines, non-integer curvatures, vertices out of range, of no face, split at a
/// non-manifold point or on the boundary, a vertex given twice, curvature 0 (no cone) or
/// above 1 (a cone angle must stay positive).
inline std::vector<Mesh_cone> read_cone_file(const std::string& path, const Input_mesh& input)
{
  std::ifstream in(path);
  if(!in) throw Input_error("cannot read cone file '" + path + "'");
  std::vector<Mesh_cone> cones;
  std::map<std::size_t, std::size_t> line_of_vertex;
  std::string line;
  std::size_t number = 0;
  while(std::getline(in, line))
  {
    ++number;
    const std::string where = "cone file '" + path + "' line " + std::to_string(number) + ": ";
    std::istringstream ss(line);
    std::vector<std::string> tokens;
    for(std::string t; ss >> t;) tokens.push_back(t);
    if(tokens.empty() || tokens[0][0] == '#') continue;
    if(tokens.size() != 2) throw Input_error(where + "expected 'vertex_index curvature_over_pi', got '" + line + "'");
    if(!internal::is_integer_token(tokens[0], false))
      throw Input_error(where + "the vertex index must be a non-negative integer, got '" + tokens[0] + "'");
    if(!internal::is_integer_token(tokens[1], true))
      throw Input_error(where + "the curvature must be an integer multiple of pi (1 or -1 for the cones of "
                        "a curvature line field), got '" + tokens[1] + "'");
    const std::size_t file_vertex = std::stoull(tokens[0]);
    const int curvature = std::stoi(tokens[1]);
    if(file_vertex >= input.file_vertices)
      throw Input_error(where + "vertex " + tokens[0] + " is out of range (the mesh has " +
                        std::to_string(input.file_vertices) + " vertices)");
    if(!input.has_mesh_vertex(file_vertex))
      throw Input_error(where + "vertex " + tokens[0] + " belongs to no face of the mesh (it was left out)");
    if(const std::size_t copies = input.mesh_vertex_count(file_vertex); copies > 1)
      throw Input_error(where + "vertex " + tokens[0] + " is non-manifold and was split into " +
                        std::to_string(copies) + " vertices; a cone there is ambiguous");
    const Mesh::Vertex_index v = input.vertex_of_file_vertex(file_vertex);
    const std::size_t vertex = std::size_t(v);
    if(input.mesh.is_border(v, false))
      throw Input_error(where + "vertex " + tokens[0] + " is on the boundary; cones must be interior vertices");
    if(line_of_vertex.count(vertex))
      throw Input_error(where + "vertex " + tokens[0] + " is already a cone (line " +
                        std::to_string(line_of_vertex[vertex]) + ")");
    if(curvature == 0) throw Input_error(where + "curvature 0 is no cone");
    if(curvature > 1)
      throw Input_error(where + "curvature " + tokens[1] + " pi would make the cone angle " +
                        std::to_string(2 - curvature) + " pi; it must stay positive (curvature at most 1)");
    line_of_vertex[vertex] = number;
    cones.push_back({v, curvature});
  }
  return cones;
}

} // namespace qiso

#endif // QISO_CONE_FILE_H
