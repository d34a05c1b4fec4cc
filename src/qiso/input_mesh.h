// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reading and checking qiso's input. Plain ASCII OFF (one record per line, nothing else)
// is parsed in one pass; every other OFF, OBJ and PLY is read by CGAL's readers after a
// pre-scan of the file that mirrors their record structure and bounds every count they
// allocate from (header counts, per-face vertex counts, PLY list lengths) by what the
// file can hold. The polygon soup is then repaired where the repair is unambiguous and
// checked for everything the method needs (finite coordinates, valid indices, a
// manifold, orientable, connected disk). Every refusal is an Input_error whose message
// names what was found and where.
//
// Accepted repairs, each counted in Input_repairs:
// - exact duplicate vertices (bitwise equal coordinates) are merged into the first of
//   them; faces that collapse to fewer than three vertices by the merge are dropped;
// - inconsistently oriented faces are flipped (CGAL::Polygon_mesh_processing::
//   orient_polygon_soup), keeping the orientation of the majority of the faces;
// - polygons with more than three sides are triangulated;
// - zero-area triangles are repaired by CGAL's degenerate-face removal (edge flips,
//   removal of boundary caps) when that keeps every vertex and the disk topology.
// Vertices that belong to no face are refused: the outputs list the file's vertices in
// file order, and such a vertex would have no values there.

#ifndef QISO_INPUT_MESH_H
#define QISO_INPUT_MESH_H

#include <CGAL/Quasiisothermic_layout/internal/Union_find.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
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

/// Limits of what qiso reads. Coordinates are bounded so that squared lengths, areas and
/// the quantities of the later stages stay far from overflow and underflow.
struct Input_limits
{
  std::uintmax_t max_file_bytes = std::uintmax_t(1) << 30;
  double max_abs_coordinate = 1e100;
  double min_extent = 1e-100; // bounding box diagonal
};

/// What read_input_mesh() repaired.
struct Input_repairs
{
  std::size_t merged_vertices = 0;        // file vertices merged into an earlier exact duplicate
  std::size_t collapsed_faces = 0;        // faces dropped because the merge left fewer than 3 vertices
  std::size_t reoriented_faces = 0;       // faces flipped to agree with their neighbours
  std::size_t triangulated_polygons = 0;  // faces with more than three sides
  std::size_t repaired_degenerate_faces = 0; // zero-area triangles removed by flips or boundary cuts
};

/// The checked input: a triangulated, manifold, connected, oriented disk.
///
/// When no vertex was merged, vertex `i` of `mesh` is vertex `i` of the file. Otherwise the
/// mesh has one vertex per class of exact duplicates, in the file order of their first
/// members: `mesh_vertex_of_file_vertex[i]` is the mesh vertex of file vertex `i`, and a
/// per-vertex output "in input order" has one line per file vertex, duplicates repeating
/// the values of their mesh vertex.
struct Input_mesh
{
  Mesh mesh;
  std::string path;
  std::string format;          // "off", "obj" or "ply"
  std::size_t file_vertices = 0;
  std::size_t file_faces = 0;  // polygons in the file
  std::size_t triangulated_faces = 0; // polygons with more than three sides, triangulated
  Input_repairs repairs;
  std::vector<std::size_t> mesh_vertex_of_file_vertex; // size file_vertices
  std::vector<std::size_t> file_vertex_of_mesh_vertex; // the first file vertex of each class

  /// The mesh vertex that file vertex `i` became.
  Mesh::Vertex_index vertex_of_file_vertex(std::size_t i) const
  {
    return Mesh::Vertex_index(Mesh::size_type(mesh_vertex_of_file_vertex.at(i)));
  }
  /// True when vertex `i` of the mesh is vertex `i` of the file for every `i`.
  bool has_file_vertex_order() const { return repairs.merged_vertices == 0; }
};

namespace internal {

inline std::string lower_extension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  if(!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// A short printable excerpt of `text` for messages.
inline std::string excerpt(const std::string& text)
{
  std::string out;
  for(char c : text.substr(0, 40)) out += (std::isprint((unsigned char)c) ? c : '?');
  if(text.size() > 40) out += "...";
  return out;
}

/// A number read from a file, for messages: integers without exponent.
inline std::string format_number(double v)
{
  if(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e18) return std::to_string((long long)v);
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Integer in decimal notation, optionally signed; nothing else.
inline bool parse_integer_token(const std::string& token, long long& value)
{
  if(token.empty() || token.size() > 18) return false;
  std::size_t i = (token[0] == '-' || token[0] == '+') ? 1 : 0;
  if(i == token.size()) return false;
  for(std::size_t k = i; k < token.size(); ++k)
    if(!std::isdigit((unsigned char)token[k])) return false;
  value = std::stoll(token);
  return true;
}

// A number as CGAL's ASCII readers consume it whole: [+-]digits[.digits][(e|E)[+-]digits].
inline bool is_number_token(const std::string& t)
{
  std::size_t i = 0, n = t.size();
  if(i < n && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t digits = 0;
  while(i < n && std::isdigit((unsigned char)t[i])) ++i, ++digits;
  if(i < n && t[i] == '.')
  {
    ++i;
    while(i < n && std::isdigit((unsigned char)t[i])) ++i, ++digits;
  }
  if(digits == 0) return false;
  if(i < n && (t[i] == 'e' || t[i] == 'E'))
  {
    ++i;
    if(i < n && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while(i < n && std::isdigit((unsigned char)t[i])) ++i, ++exponent_digits;
    if(exponent_digits == 0) return false;
  }
  return i == n;
}

// ---------------------------------------------------------------------------------------
// OFF: CGAL's File_scanner_OFF reads the header; the body is walked exactly as the reader
// walks it (one line per vertex and per face after skipping comments), and each face line
// is checked before the reader resizes a polygon to the count at its start.
inline void prescan_off(std::istream& in, const std::string& name, std::size_t bytes)
{
  // CGAL's header parser adds the vertex and face counts in int arithmetic: bound every
  // number of the header by the file size before it reads them. The header is the keyword
  // (which may be missing), the dimension for "nOFF", and the three counts; the numbers
  // after them are coordinates, which may be large integers.
  {
    const std::streampos start = in.tellg();
    std::string line, token;
    int numbers = 0, header_numbers = 3;
    bool first = true;
    while(numbers < header_numbers && std::getline(in, line))
    {
      std::istringstream ss(line.substr(0, line.find('#')));
      while(numbers < header_numbers && ss >> token)
      {
        // CGAL's header parser reads a binary header's counts unchecked (and doubles one in int
        // arithmetic): qiso reads ASCII only, so the keyword is refused before it parses. Its
        // keywords end at any character that is not alphanumeric, so BINARY may also follow
        // OFF within one token here ("OFF\x0eBINARY").
        if(token.find("BINARY") != std::string::npos)
          throw Input_error("'" + name + "' is a binary OFF file; qiso reads ASCII OFF, OBJ or PLY");
        const bool keyword = first && token.find("OFF") != std::string::npos;
        first = false;
        if(keyword)
        {
          if(token.find('n') != std::string::npos) header_numbers = 4;
          continue;
        }
        ++numbers;
        const std::size_t sign = (token[0] == '-' || token[0] == '+') ? 1 : 0;
        std::size_t digits = sign;
        while(digits < token.size() && std::isdigit((unsigned char)token[digits])) ++digits;
        if(digits == sign) continue;
        if(token[0] == '-' && token.find_first_not_of("0", 1) < digits)
          throw Input_error("'" + name + "' has a negative count (" + excerpt(token.substr(0, digits)) +
                            ") in its OFF header");
        token = token.substr(sign, digits - sign);
        digits -= sign;
        if(digits > 12 || std::stoull(token.substr(0, digits)) > bytes)
          throw Input_error("'" + name + "' announces " + excerpt(token.substr(0, digits)) +
                            " elements in its OFF header but holds only " + std::to_string(bytes) +
                            " bytes: truncated or corrupt header");
      }
    }
    in.clear();
    in.seekg(start);
  }
  CGAL::File_scanner_OFF scanner(in, false);
  if(in.fail()) throw Input_error("'" + name + "' is not an OFF file (malformed or missing OFF header)");
  if(scanner.binary()) throw Input_error("'" + name + "' is a binary OFF file; qiso reads ASCII OFF, OBJ or PLY");
  if(scanner.skel()) throw Input_error("'" + name + "' is a SKEL file, not an OFF surface");
  if(scanner.n_dimensional() && scanner.dimension() != 3)
    throw Input_error("'" + name + "' has " + std::to_string(scanner.dimension()) +
                      "-dimensional vertices; qiso needs 3D");
  if(scanner.has_textures())
    throw Input_error("'" + name + "' is an OFF file with texture coordinates (ST prefix), which qiso does not read");
  const std::size_t nv = scanner.size_of_vertices(), nf = scanner.size_of_facets();
  // A vertex line has at least 6 bytes ("0 0 0\n"), a face line at least 8 ("3 0 1 2\n").
  if(nv > bytes / 6 || nf > bytes / 8 || nv * 6 + nf * 8 > bytes)
    throw Input_error("'" + name + "' announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                      " faces but holds only " + std::to_string(bytes) + " bytes: truncated or corrupt header");
  // Entries of a vertex line: coordinates, then normals (N), then colors (C). CGAL's scanner
  // indexes colors without bounds checks and keeps reading colors once one line had them,
  // and reads one color entry as an index into a fixed color map: so with C, every vertex
  // line, and every face line, must carry the same number of color entries, 0, 3 or 4.
  const std::size_t coordinates = scanner.is_homogeneous() ? 4 : 3;
  const std::size_t min_entries = coordinates + (scanner.has_normals() ? coordinates : 0);
  const bool colors = scanner.has_colors();
  long vertex_colors = -1, face_colors = -1;
  auto check_colors = [&](long& expected, std::size_t count, const char* what, std::size_t index) {
    if(!colors) return;
    if(count != 0 && count != 3 && count != 4)
      throw Input_error("'" + name + "': " + what + " " + std::to_string(index) + " has " + std::to_string(count) +
                        " color entries (0, 3 or 4 expected)");
    if(expected >= 0 && long(count) != expected)
      throw Input_error("'" + name + "': " + what + " " + std::to_string(index) + " has " + std::to_string(count) +
                        " color entries, but the first " + what + " has " + std::to_string(expected));
    expected = long(count);
  };
  std::string line;
  std::vector<double> entries;
  std::istringstream ss; // one stream for all lines: constructing one per line costs more than the parsing
  // CGAL converts the first three color entries to bytes unchecked: as they are when all
  // three are integers, else times 255.
  auto check_color_range = [&](std::size_t first, std::size_t count, const char* what, std::size_t index) {
    if(!colors || count < 3) return;
    bool fractional = false;
    for(std::size_t k = first; k < first + 3; ++k) fractional = fractional || entries[k] != std::floor(entries[k]);
    const double top = fractional ? 1.0 : 255.0;
    for(std::size_t k = first; k < first + 3; ++k)
      if(!(entries[k] >= 0 && entries[k] <= top))
        throw Input_error("'" + name + "': " + what + " " + std::to_string(index) + " has the color entry " +
                          format_number(entries[k]) + ", outside " + (fractional ? "0 to 1" : "0 to 255"));
  };
  auto read_line = [&]() -> bool {
    in >> CGAL::skip_comment_OFF;
    in.clear(in.rdstate() & ~std::ios::failbit);
    line.clear();
    if(!std::getline(in, line)) return false;
    const std::size_t hash = line.find('#');
    if(hash != std::string::npos) line.erase(hash);
    ss.clear();
    ss.str(line);
    entries.clear();
    double d;
    while(ss >> CGAL::IO::iformat(d)) entries.push_back(d);
    return true;
  };
  auto truncated = [&](const char* what, std::size_t i, std::size_t n) {
    return Input_error("'" + name + "' is truncated: it ends at " + what + " " + std::to_string(i) + " of the " +
                       std::to_string(n) + " " + (std::strcmp(what, "vertex") == 0 ? "vertices" : "faces") +
                       " its header announces");
  };
  for(std::size_t i = 0; i < nv; ++i)
  {
    if(!read_line() || (entries.empty() && line.find_first_not_of(" \t\r") == std::string::npos))
      throw truncated("vertex", i, nv);
    if(entries.size() < min_entries && in.eof()) throw truncated("vertex", i, nv);
    if(entries.size() < min_entries)
      throw Input_error("'" + name + "': vertex " + std::to_string(i) + " has " + std::to_string(entries.size()) +
                        " readable numbers, " + std::to_string(min_entries) + " needed ('" + excerpt(line) + "')");
    check_colors(vertex_colors, entries.size() - min_entries, "vertex", i);
    check_color_range(min_entries, entries.size() - min_entries, "vertex", i);
  }
  for(std::size_t f = 0; f < nf; ++f)
  {
    if(!read_line() || (entries.empty() && line.find_first_not_of(" \t\r") == std::string::npos))
      throw truncated("face", f, nf);
    if(entries.empty())
      throw Input_error("'" + name + "': face " + std::to_string(f) + " is not a list of numbers ('" + excerpt(line) + "')");
    const double count = entries[0];
    if(count >= 0 && count == std::floor(count) && count > double(entries.size() - 1) && in.eof() && count < 1e6)
      throw truncated("face", f, nf);
    if(!(count >= 0) || count != std::floor(count) || count > double(entries.size() - 1))
      throw Input_error("'" + name + "': face " + std::to_string(f) + " announces " + format_number(count) +
                        " vertices but its line holds " + std::to_string(entries.size() - 1) + " indices");
    const std::size_t n = std::size_t(count);
    if(n < 3)
      throw Input_error("'" + name + "': face " + std::to_string(f) + " has " + std::to_string(n) +
                        " vertices (at least 3 needed)");
    check_colors(face_colors, entries.size() - 1 - n, "face", f);
    check_color_range(1 + n, entries.size() - 1 - n, "face", f);
    for(std::size_t k = 1; k <= n; ++k)
      if(!(entries[k] >= 0) || entries[k] != std::floor(entries[k]) || entries[k] >= double(nv))
        throw Input_error("'" + name + "': face " + std::to_string(f) + " refers to vertex " +
                          format_number(entries[k]) + ", but the vertices are numbered 0 to " +
                          std::to_string(nv) + " - 1");
  }
}

// ---------------------------------------------------------------------------------------
// PLY: the header is parsed as CGAL's PLY_reader parses it, then the body is walked
// property by property. ASCII tokens must be plain numbers (so that CGAL's stream reads
// consume exactly one token each); list lengths are bounded by the bytes left.
struct Ply_property
{
  bool list = false;
  int size_bytes = 0; // bytes of the list length (lists only)
  bool size_signed = false;
  int bytes = 0;      // bytes of a value
  bool integral = false;
  bool is_signed = false;
  std::string name;
};

struct Ply_element
{
  std::string name;
  unsigned long long count = 0;
  std::vector<Ply_property> properties;
};

inline bool ply_scalar_type(const std::string& t, int& bytes, bool& integral, bool& is_signed)
{
  static const std::array<std::tuple<const char*, const char*, int, bool, bool>, 8> types = {{
    {"char", "int8", 1, true, true},     {"uchar", "uint8", 1, true, false},
    {"short", "int16", 2, true, true},   {"ushort", "uint16", 2, true, false},
    {"int", "int32", 4, true, true},     {"uint", "uint32", 4, true, false},
    {"float", "float32", 4, false, true}, {"double", "float64", 8, false, true}}};
  for(const auto& [a, b, n, i, s] : types)
    if(t == a || t == b)
    {
      bytes = n;
      integral = i;
      is_signed = s;
      return true;
    }
  return false;
}

inline void prescan_ply(std::istream& in, const std::string& name, std::size_t bytes)
{
  auto refuse = [&](const std::string& what) { throw Input_error("'" + name + "': " + what); };
  std::vector<Ply_element> elements;
  int format = -1; // 0 ascii, 1 little endian, 2 big endian
  std::string line;
  std::size_t line_number = 0;
  bool ended = false;
  while(std::getline(in, line))
  {
    ++line_number;
    std::istringstream ss(line);
    if(line_number == 1)
    {
      std::string magic;
      if(!(ss >> magic) || magic != "ply") throw Input_error("'" + name + "' is not a PLY file (no 'ply' magic)");
      continue;
    }
    if(line_number == 2)
    {
      std::string tag, kind, version;
      if(!(ss >> tag >> kind >> version) || tag != "format")
        refuse("malformed PLY format line '" + excerpt(line) + "'");
      if(kind == "ascii") format = 0;
      else if(kind == "binary_little_endian") format = 1;
      else if(kind == "binary_big_endian") format = 2;
      else refuse("unknown PLY format '" + excerpt(kind) + "'");
      continue;
    }
    std::string keyword;
    if(!(ss >> keyword)) refuse("empty line " + std::to_string(line_number) + " in the PLY header");
    if(keyword == "element")
    {
      Ply_element e;
      std::string count;
      long long value = -1;
      if(!(ss >> e.name >> count) || !parse_integer_token(count, value) || value < 0)
        refuse("malformed PLY element line '" + excerpt(line) + "'");
      e.count = (unsigned long long)value;
      if(e.count > bytes) // every element takes at least one byte
        refuse("announces " + std::to_string(e.count) + " " + excerpt(e.name) + " elements but holds only " +
               std::to_string(bytes) + " bytes: truncated or corrupt header");
      elements.push_back(e);
    }
    else if(keyword == "property")
    {
      if(elements.empty()) refuse("PLY property line before any element: '" + excerpt(line) + "'");
      Ply_property p;
      std::string type;
      if(!(ss >> type)) refuse("malformed PLY property line '" + excerpt(line) + "'");
      if(type == "list")
      {
        std::string size_type, value_type;
        bool size_integral = false;
        if(!(ss >> size_type >> value_type >> p.name)) refuse("malformed PLY property line '" + excerpt(line) + "'");
        if(!ply_scalar_type(size_type, p.size_bytes, size_integral, p.size_signed) || !size_integral)
          refuse("unsupported PLY list length type '" + excerpt(size_type) + "'");
        if(!ply_scalar_type(value_type, p.bytes, p.integral, p.is_signed))
          refuse("unsupported PLY property type '" + excerpt(value_type) + "'");
        p.list = true;
      }
      else
      {
        if(!(ss >> p.name)) refuse("malformed PLY property line '" + excerpt(line) + "'");
        if(!ply_scalar_type(type, p.bytes, p.integral, p.is_signed))
          refuse("unsupported PLY property type '" + excerpt(type) + "'");
      }
      elements.back().properties.push_back(p);
    }
    else if(keyword == "end_header")
    {
      ended = true;
      break;
    }
    else if(keyword != "comment" && keyword != "obj_info")
      refuse("unknown PLY header keyword '" + excerpt(keyword) + "'");
  }
  if(!ended) throw Input_error("'" + name + "' is truncated: its PLY header has no end_header line");
  if(format < 0) refuse("the PLY header has no format line");

  bool have_vertices = false, have_faces = false;
  for(const Ply_element& e : elements)
  {
    if(e.name == "vertex" || e.name == "vertices")
    {
      for(const char* axis : {"x", "y", "z"})
      {
        auto it = std::find_if(e.properties.begin(), e.properties.end(),
                               [&](const Ply_property& p) { return p.name == axis; });
        if(it == e.properties.end() || it->list || it->integral)
          refuse(std::string("the PLY vertices have no floating-point '") + axis + "' property");
      }
      have_vertices = true;
    }
    if(e.name == "face" || e.name == "faces")
    {
      auto it = std::find_if(e.properties.begin(), e.properties.end(), [&](const Ply_property& p) {
        return p.name == "vertex_indices" || p.name == "vertex_index";
      });
      if(it == e.properties.end() || !it->list || it->bytes != 4 || !it->integral)
        refuse("the PLY faces have no 'vertex_indices' list of int or uint");
      have_faces = true;
    }
  }
  if(!have_vertices) refuse("the PLY file has no vertex element");
  if(!have_faces) refuse("the PLY file has no face element");

  if(format == 0)
  {
    std::string token;
    auto next = [&](const Ply_element& e, unsigned long long item) -> const std::string& {
      if(!(in >> token))
        throw Input_error("'" + name + "' is truncated: it ends in " + excerpt(e.name) + " " + std::to_string(item) +
                          " of the " + std::to_string(e.count) + " its header announces");
      if(!is_number_token(token))
        refuse(excerpt(e.name) + " " + std::to_string(item) + " holds '" + excerpt(token) + "', not a number");
      return token;
    };
    for(const Ply_element& e : elements)
      for(unsigned long long item = 0; item < e.count; ++item)
        for(const Ply_property& p : e.properties)
        {
          std::size_t values = 1;
          if(p.list)
          {
            // Within the range of the length type, so that CGAL's read gives the same value.
            long long n = -1;
            const long long type_max = p.size_signed ? (1ll << (8 * p.size_bytes - 1)) - 1 : (1ll << (8 * p.size_bytes)) - 1;
            if(!parse_integer_token(next(e, item), n) || n < 0 || n > type_max || (unsigned long long)n > bytes / 2)
              refuse(excerpt(e.name) + " " + std::to_string(item) + " has an invalid list length '" + excerpt(token) + "'");
            values = std::size_t(n);
          }
          for(std::size_t k = 0; k < values; ++k)
          {
            long long v;
            if(p.integral && !parse_integer_token(next(e, item), v))
              refuse(excerpt(e.name) + " " + std::to_string(item) + " holds '" + excerpt(token) + "' for the integer property '" +
                     excerpt(p.name) + "'");
            if(!p.integral) next(e, item);
          }
        }
  }
  else
  {
    const std::streamoff start = in.tellg();
    if(start < 0) throw Input_error("'" + name + "' is truncated: nothing after the PLY header");
    std::size_t left = bytes - std::size_t(start);
    const bool big_endian = format == 2;
    char buffer[8];
    auto skip = [&](std::size_t n, const Ply_element& e, unsigned long long item) {
      if(n > left)
        throw Input_error("'" + name + "' is truncated: it ends in " + excerpt(e.name) + " " + std::to_string(item) +
                          " of the " + std::to_string(e.count) + " its header announces");
      left -= n;
    };
    for(const Ply_element& e : elements)
      for(unsigned long long item = 0; item < e.count; ++item)
        for(const Ply_property& p : e.properties)
        {
          if(!p.list)
          {
            skip(std::size_t(p.bytes), e, item);
            in.seekg(p.bytes, std::ios::cur);
            continue;
          }
          skip(std::size_t(p.size_bytes), e, item);
          in.read(buffer, p.size_bytes);
          if(big_endian) std::reverse(buffer, buffer + p.size_bytes);
          long long n = 0;
          switch(p.size_bytes)
          {
          case 1: n = p.size_signed ? (long long)(std::int8_t)buffer[0] : (long long)(std::uint8_t)buffer[0]; break;
          case 2: { std::int16_t s; std::uint16_t u; std::memcpy(&s, buffer, 2); std::memcpy(&u, buffer, 2);
                    n = p.size_signed ? (long long)s : (long long)u; break; }
          default: { std::int32_t s; std::uint32_t u; std::memcpy(&s, buffer, 4); std::memcpy(&u, buffer, 4);
                     n = p.size_signed ? (long long)s : (long long)u; break; }
          }
          if(n < 0)
            refuse(excerpt(e.name) + " " + std::to_string(item) + " has an invalid list length " + std::to_string(n));
          if((unsigned long long)n * (unsigned long long)p.bytes > left)
            refuse(excerpt(e.name) + " " + std::to_string(item) + " has the list length " + std::to_string(n) +
                   " but only " + std::to_string(left) + " bytes are left: truncated or corrupt");
          skip(std::size_t(n) * std::size_t(p.bytes), e, item);
          in.seekg(std::streamoff(n) * p.bytes, std::ios::cur);
        }
  }
}

// ---------------------------------------------------------------------------------------
// OBJ: no counts to bound, but CGAL's reader stops a face at the first token it cannot read
// as an integer and fails on any statement it does not know, without saying where. The
// pre-scan names the line, and returns the number of indices of each face so that a face
// the reader shortened is caught.
inline std::vector<std::size_t> prescan_obj(std::istream& in, const std::string& name)
{
  // The statements CGAL's OBJ reader skips; any other but v, f and comments makes it fail.
  static const std::array<const char*, 45> ignored = {
    "vt", "vn", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp", "mtllib",
    "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv", "curv2", "surf",
    "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2", "q0_2", "q1_2",
    "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res"};
  auto refuse = [&](std::size_t line_number, const std::string& what) {
    throw Input_error("'" + name + "', line " + std::to_string(line_number) + ": " + what);
  };
  std::vector<std::size_t> face_sizes;
  std::size_t vertices = 0, line_number = 0;
  std::string line, keyword, token;
  std::istringstream ss;
  while(std::getline(in, line))
  {
    ++line_number;
    ss.clear();
    ss.str(line);
    if(!(ss >> keyword)) continue;
    if(keyword[0] == '#') continue;
    if(keyword == "v")
    {
      for(int c = 0; c < 3; ++c)
        if(!(ss >> token) || !is_number_token(token) || !std::isfinite(std::strtod(token.c_str(), nullptr)))
          refuse(line_number, "vertex " + std::to_string(vertices) + " has no three finite coordinates ('" +
                                  excerpt(line) + "')");
      ++vertices;
    }
    else if(keyword == "f")
    {
      std::size_t n = 0;
      while(ss >> token)
      {
        const std::string index = token.substr(0, token.find('/'));
        long long i = 0;
        if(!parse_integer_token(index, i) || i > 2147483647 || i < -2147483647)
          refuse(line_number, "'" + excerpt(token) + "' is not a vertex index");
        if(i < 0 && (unsigned long long)(-i) > vertices)
          refuse(line_number, "the relative index " + std::to_string(i) + " points before the first vertex");
        if(i == 0) refuse(line_number, "vertex index 0 (OBJ numbers vertices from 1)");
        ++n;
      }
      face_sizes.push_back(n);
    }
    else if(keyword == "l")
      refuse(line_number, "OBJ polylines ('l') are not supported; qiso reads surfaces");
    else if(std::find_if(ignored.begin(), ignored.end(), [&](const char* k) { return keyword == k; }) == ignored.end())
      refuse(line_number, "unknown OBJ statement '" + excerpt(keyword) + "'");
  }
  return face_sizes;
}

inline bool is_finite(const Point_3& p)
{
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

using Polygon = std::vector<std::size_t>;

/// The plain ASCII OFF of large meshes, parsed in one pass without streams: the keyword
/// `OFF` alone on the first line, the three counts, then one record per line, a vertex as
/// exactly three coordinates, a face as its vertex count (3 to 64) and as many indices, and
/// nothing after the last face but white space. Anything else (comments, colors, normals,
/// a leading `+`, `nan`, several records on one line, counts the file cannot hold) returns
/// false with `points` and `polygons` empty, and the file goes through the pre-scan and
/// CGAL's reader, which take every OFF variant and name what is wrong. Both parse a number
/// to the nearest double, so the two readers give the same soup.
inline bool read_plain_off(const std::string& content, std::vector<Point_3>& points, std::vector<Polygon>& polygons)
{
  const char* at = content.data();
  const char* const end = at + content.size();
  auto fail = [&] {
    points.clear();
    polygons.clear();
    return false;
  };
  auto skip_blanks = [&] { // within the line
    while(at < end && (*at == ' ' || *at == '\t')) ++at;
  };
  auto end_of_line = [&] { // blanks, an optional '\r', then '\n' or the end of the file
    skip_blanks();
    if(at < end && *at == '\r') ++at;
    if(at == end) return true;
    if(*at != '\n') return false;
    ++at;
    return true;
  };
  auto is_separator = [&](const char* p) { return p == end || *p == ' ' || *p == '\t' || *p == '\r' || *p == '\n'; };
  auto read_index = [&](std::size_t& value) {
    skip_blanks();
    const char* first = at;
    while(at < end && *at >= '0' && *at <= '9' && at - first < 12) ++at;
    if(at == first || !is_separator(at)) return false;
    value = 0;
    for(const char* p = first; p < at; ++p) value = 10 * value + std::size_t(*p - '0');
    return true;
  };
  auto read_coordinate = [&](double& value) {
    skip_blanks();
    const char* first = at;
    while(at < end && ((*at >= '0' && *at <= '9') || *at == '-' || *at == '+' || *at == '.' || *at == 'e' || *at == 'E'))
      ++at;
    if(at == first || !is_separator(at)) return false;
    const auto parsed = std::from_chars(first, at, value, std::chars_format::general);
    return parsed.ec == std::errc() && parsed.ptr == at;
  };

  points.clear();
  polygons.clear();
  if(content.compare(0, 3, "OFF") != 0) return false;
  at += 3;
  std::size_t nv = 0, nf = 0, ne = 0;
  if(!end_of_line() || !read_index(nv) || !read_index(nf) || !read_index(ne) || !end_of_line()) return fail();
  // The bounds of the pre-scan: a vertex line has at least 6 bytes, a face line at least 8.
  if(nv == 0 || nf == 0 || nv > content.size() / 6 || nf > content.size() / 8) return fail();
  points.reserve(nv);
  for(std::size_t i = 0; i < nv; ++i)
  {
    double x, y, z;
    if(!read_coordinate(x) || !read_coordinate(y) || !read_coordinate(z) || !end_of_line()) return fail();
    points.emplace_back(x, y, z);
  }
  polygons.resize(nf);
  for(Polygon& polygon : polygons)
  {
    std::size_t n = 0;
    if(!read_index(n) || n < 3 || n > 64) return fail();
    polygon.resize(n);
    for(std::size_t& v : polygon)
      if(!read_index(v) || v >= nv) return fail();
    if(!end_of_line()) return fail();
  }
  while(at < end && std::isspace((unsigned char)*at)) ++at;
  return at == end ? true : fail();
}

// Reads the polygon soup: plain ASCII OFF in one pass, else with CGAL's reader for `format`,
// after the pre-scan.
inline void read_soup(const std::string& content, const std::string& format, const std::string& name,
                      std::vector<Point_3>& points, std::vector<Polygon>& polygons)
{
  bool ok = false;
  try
  {
    if(format == "off")
    {
      if(read_plain_off(content, points, polygons)) return;
      {
        std::istringstream scan(content);
        prescan_off(scan, name, content.size());
      }
      std::istringstream in(content);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    }
    else if(format == "ply")
    {
      {
        std::istringstream scan(content, std::ios::in | std::ios::binary);
        prescan_ply(scan, name, content.size());
      }
      std::istringstream in(content, std::ios::in | std::ios::binary);
      ok = CGAL::IO::read_PLY(in, points, polygons);
    }
    else if(format == "obj")
    {
      // OBJ has no counts: polygons grow one index at a time, bounded by the file size.
      std::vector<std::size_t> face_sizes;
      {
        std::istringstream scan(content);
        face_sizes = prescan_obj(scan, name);
      }
      if(face_sizes.empty()) throw Input_error("'" + name + "' has no faces");
      std::istringstream in(content);
      ok = CGAL::IO::read_OBJ(in, points, polygons);
      if(ok && polygons.size() == face_sizes.size())
        for(std::size_t f = 0; f < polygons.size(); ++f)
          if(polygons[f].size() != face_sizes[f])
            throw Input_error("'" + name + "': face " + std::to_string(f) + " has " + std::to_string(face_sizes[f]) +
                              " indices, of which CGAL's OBJ reader read " + std::to_string(polygons[f].size()) +
                              " (separate the indices with spaces)");
    }
    else
      throw Input_error("'" + name + "': unsupported format '." + format + "' (OFF, OBJ or PLY)");
  }
  catch(const Input_error&)
  {
    throw;
  }
  catch(const std::bad_alloc&)
  {
    throw Input_error("'" + name + "': out of memory while reading");
  }
  catch(const std::exception& e)
  {
    throw Input_error("cannot parse '" + name + "': " + e.what());
  }
  if(!ok)
    throw Input_error("cannot parse '" + name + "' as " + format +
                      (format == "obj" ? " (malformed or unsupported line, or no faces)" : " (malformed records)"));
}

// For each file vertex, the first file vertex at exactly the same position.
inline std::vector<std::size_t> duplicate_representatives(const std::vector<Point_3>& points)
{
  struct Hash
  {
    std::size_t operator()(const std::array<double, 3>& p) const
    {
      std::size_t h = 0;
      for(double c : p)
      {
        if(c == 0) c = 0; // -0 and +0 are the same point
        std::uint64_t bits;
        std::memcpy(&bits, &c, 8);
        h ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      }
      return h;
    }
  };
  std::unordered_map<std::array<double, 3>, std::size_t, Hash> first;
  first.reserve(points.size());
  std::vector<std::size_t> representative(points.size());
  for(std::size_t i = 0; i < points.size(); ++i)
    representative[i] = first.emplace(std::array<double, 3>{points[i].x(), points[i].y(), points[i].z()}, i).first->second;
  return representative;
}

// Builds the mesh from a soup whose edges, vertex fans and orientation were checked:
// Surface_mesh's own add_face is an order of magnitude faster than the general soup
// conversion and its full manifold test, which stay as the fallback for a face order
// add_face cannot link. Returns false when the soup is no polygon mesh after all.
inline bool build_mesh(const std::vector<Point_3>& points, const std::vector<Polygon>& soup, Mesh& mesh)
{
  std::size_t corners = 0;
  for(const Polygon& poly : soup) corners += poly.size();
  mesh.reserve(Mesh::size_type(points.size()), Mesh::size_type(corners), Mesh::size_type(soup.size()));
  for(const Point_3& p : points) mesh.add_vertex(p);
  std::vector<Mesh::Vertex_index> face;
  for(const Polygon& poly : soup)
  {
    face.clear();
    for(std::size_t v : poly) face.push_back(Mesh::Vertex_index(Mesh::size_type(v)));
    if(mesh.add_face(face) == Mesh::null_face())
    {
      mesh.clear();
      if(!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(soup)) return false;
      CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, soup, mesh);
      return true;
    }
  }
  return true;
}

} // namespace internal


/// Parses and checks a mesh given as the content of a file; `name` is used in messages,
/// `format` is "off", "obj" or "ply". Throws Input_error when qiso cannot take it.
inline Input_mesh parse_input_mesh(const std::string& content, const std::string& format, const std::string& name,
                                   const Input_limits& limits = Input_limits())
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using internal::Polygon;
  Input_mesh result;
  result.path = name;
  result.format = format;
  const std::string at = "'" + name + "'";
  if(content.empty()) throw Input_error(at + " is empty");
  if(content.find_first_not_of(" \t\r\n") == std::string::npos) throw Input_error(at + " holds only white space");

  std::vector<Point_3> points;
  std::vector<Polygon> polygons;
  internal::read_soup(content, format, name, points, polygons);
  result.file_vertices = points.size();
  result.file_faces = polygons.size();
  if(points.empty()) throw Input_error(at + " has no vertices");
  if(polygons.empty()) throw Input_error(at + " has no faces");

  // Coordinates.
  for(std::size_t i = 0; i < points.size(); ++i)
  {
    if(!internal::is_finite(points[i]))
      throw Input_error(at + ": vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
    for(int c = 0; c < 3; ++c)
      if(std::abs(points[i][c]) > limits.max_abs_coordinate)
      {
        std::ostringstream value;
        value << points[i][c];
        throw Input_error(at + ": vertex " + std::to_string(i) + " has the coordinate " + value.str() +
                          ", beyond the supported magnitude of 1e100");
      }
  }

  // Faces as written in the file.
  for(std::size_t f = 0; f < polygons.size(); ++f)
  {
    const Polygon& poly = polygons[f];
    if(poly.size() < 3)
      throw Input_error(at + ": face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                        " vertices (at least 3 needed)");
    for(std::size_t k = 0; k < poly.size(); ++k)
    {
      if(poly[k] >= points.size())
        throw Input_error(at + ": face " + std::to_string(f) + " refers to vertex " +
                          std::to_string((long long)poly[k]) + ", but the vertices are numbered 0 to " +
                          std::to_string(points.size()) + " - 1");
      for(std::size_t l = k + 1; l < poly.size(); ++l)
        if(poly[k] == poly[l])
          throw Input_error(at + ": face " + std::to_string(f) + " uses vertex " + std::to_string(poly[k]) + " twice");
    }
  }

  // Merge exact duplicates into their first occurrence; drop faces that collapse.
  const std::vector<std::size_t> representative = internal::duplicate_representatives(points);
  std::vector<std::size_t> mesh_index(points.size(), std::size_t(-1));
  for(std::size_t i = 0; i < points.size(); ++i)
    if(representative[i] == i)
    {
      mesh_index[i] = result.file_vertex_of_mesh_vertex.size();
      result.file_vertex_of_mesh_vertex.push_back(i);
    }
  result.repairs.merged_vertices = points.size() - result.file_vertex_of_mesh_vertex.size();
  result.mesh_vertex_of_file_vertex.resize(points.size());
  for(std::size_t i = 0; i < points.size(); ++i) result.mesh_vertex_of_file_vertex[i] = mesh_index[representative[i]];
  std::vector<Point_3> mesh_points;
  mesh_points.reserve(result.file_vertex_of_mesh_vertex.size());
  for(std::size_t i : result.file_vertex_of_mesh_vertex) mesh_points.push_back(points[i]);
  std::vector<std::size_t> polygon_file_face; // file face of each kept polygon
  std::vector<Polygon> soup;
  soup.reserve(polygons.size());
  for(std::size_t f = 0; f < polygons.size(); ++f)
  {
    Polygon poly;
    for(std::size_t v : polygons[f])
    {
      const std::size_t m = result.mesh_vertex_of_file_vertex[v];
      if(poly.empty() || poly.back() != m) poly.push_back(m);
    }
    while(poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
    if(poly.size() < 3)
    {
      ++result.repairs.collapsed_faces;
      continue;
    }
    for(std::size_t k = 0; k < poly.size(); ++k)
      for(std::size_t l = k + 1; l < poly.size(); ++l)
        if(poly[k] == poly[l])
          throw Input_error(at + ": face " + std::to_string(f) + " touches itself at vertex " +
                            std::to_string(result.file_vertex_of_mesh_vertex[poly[k]]) +
                            " (two of its corners are at the same position)");
    soup.push_back(std::move(poly));
    polygon_file_face.push_back(f);
  }
  if(soup.empty()) throw Input_error(at + " has no face of non-zero size (all faces collapse to points or segments)");
  auto file_vertex = [&](std::size_t m) { return std::to_string(result.file_vertex_of_mesh_vertex[m]); };
  {
    std::vector<char> used(mesh_points.size(), 0);
    for(const Polygon& poly : soup)
      for(std::size_t v : poly) used[v] = 1;
    std::size_t unused = std::size_t(std::count(used.begin(), used.end(), 0));
    if(unused > 0)
    {
      const std::size_t first = std::size_t(std::find(used.begin(), used.end(), 0) - used.begin());
      throw Input_error(at + ": vertex " + file_vertex(first) + " belongs to no face" +
                        (unused > 1 ? " (" + std::to_string(unused) + " such vertices)" : std::string()) +
                        "; remove unreferenced vertices");
    }
  }

  // Edges: at most two faces each. Sorted undirected edges (a < b, face, forward?).
  {
    struct Edge_use
    {
      std::size_t a, b, polygon;
      bool forward;
    };
    // Sorted by (a, b, polygon): bucketed by a (in polygon order), then each small bucket
    // sorted by b; a sort of all the uses at once costs several times more.
    std::vector<std::size_t> bucket_start(mesh_points.size() + 1, 0);
    for(const Polygon& poly : soup)
      for(std::size_t k = 0; k < poly.size(); ++k) ++bucket_start[std::min(poly[k], poly[(k + 1) % poly.size()]) + 1];
    for(std::size_t v = 0; v < mesh_points.size(); ++v) bucket_start[v + 1] += bucket_start[v];
    std::vector<Edge_use> uses(bucket_start.back());
    {
      std::vector<std::size_t> fill(bucket_start.begin(), bucket_start.end() - 1);
      for(std::size_t f = 0; f < soup.size(); ++f)
        for(std::size_t k = 0; k < soup[f].size(); ++k)
        {
          const std::size_t a = soup[f][k], b = soup[f][(k + 1) % soup[f].size()];
          uses[fill[std::min(a, b)]++] = {std::min(a, b), std::max(a, b), f, a < b};
        }
    }
    for(std::size_t v = 0; v < mesh_points.size(); ++v)
      std::sort(uses.begin() + std::ptrdiff_t(bucket_start[v]), uses.begin() + std::ptrdiff_t(bucket_start[v + 1]),
                [](const Edge_use& x, const Edge_use& y) { return std::tie(x.b, x.polygon) < std::tie(y.b, y.polygon); });
    for(std::size_t i = 0; i < uses.size();)
    {
      std::size_t j = i;
      while(j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
      if(j - i > 2)
        throw Input_error(at + ": edge (" + file_vertex(uses[i].a) + ", " + file_vertex(uses[i].b) + ") is shared by " +
                          std::to_string(j - i) + " faces (non-manifold edge), the first of them face " +
                          std::to_string(polygon_file_face[uses[i].polygon]));
      i = j;
    }

    // Vertices: the faces around a vertex must form one fan. The corners at v link its
    // neighbours (previous and next corner vertex); one fan = one connected link.
    // The links, compressed by vertex: the corners at v are link[link_start[v] .. link_start[v + 1]).
    std::vector<std::size_t> link_start(mesh_points.size() + 1, 0);
    for(const Polygon& poly : soup)
      for(std::size_t v : poly) ++link_start[v + 1];
    for(std::size_t v = 0; v < mesh_points.size(); ++v) link_start[v + 1] += link_start[v];
    std::vector<std::pair<std::size_t, std::size_t>> link(link_start.back());
    {
      std::vector<std::size_t> fill(link_start.begin(), link_start.end() - 1);
      for(const Polygon& poly : soup)
        for(std::size_t k = 0; k < poly.size(); ++k)
          link[fill[poly[k]]++] = {poly[(k + poly.size() - 1) % poly.size()], poly[(k + 1) % poly.size()]};
    }
    CGAL::Quasiisothermic_layout::internal::Union_find fans_of_vertex;
    std::vector<std::size_t> neighbours;
    for(std::size_t v = 0; v < mesh_points.size(); ++v)
    {
      const auto corners_begin = link.begin() + std::ptrdiff_t(link_start[v]);
      const auto corners_end = link.begin() + std::ptrdiff_t(link_start[v + 1]);
      neighbours.clear();
      for(auto c = corners_begin; c != corners_end; ++c)
      {
        neighbours.push_back(c->first);
        neighbours.push_back(c->second);
      }
      std::sort(neighbours.begin(), neighbours.end());
      neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
      fans_of_vertex.reset(neighbours.size());
      std::size_t fans = neighbours.size();
      auto local = [&](std::size_t w) {
        return std::size_t(std::lower_bound(neighbours.begin(), neighbours.end(), w) - neighbours.begin());
      };
      for(auto c = corners_begin; c != corners_end; ++c)
        if(fans_of_vertex.unite(int(local(c->first)), int(local(c->second)))) --fans;
      if(fans > 1)
        throw Input_error(at + ": vertex " + file_vertex(v) + " is non-manifold (its faces form " +
                          std::to_string(fans) + " fans that meet only at the vertex)");
    }

    // Orientation: flip faces into agreement with their neighbours, keeping the
    // orientation of the majority.
    bool consistent = true;
    for(std::size_t i = 0; i + 1 < uses.size() && consistent; ++i)
      if(uses[i].a == uses[i + 1].a && uses[i].b == uses[i + 1].b && uses[i].forward == uses[i + 1].forward)
        consistent = false;
    if(!consistent)
    {
      std::vector<Polygon> original = soup;
      const std::size_t point_count = mesh_points.size();
      if(!PMP::orient_polygon_soup(mesh_points, soup) || mesh_points.size() != point_count)
        throw Input_error(at + ": the faces cannot be oriented consistently (the surface is non-orientable)");
      std::vector<char> flipped(soup.size(), 0);
      for(std::size_t f = 0; f < soup.size(); ++f) flipped[f] = soup[f] != original[f];
      std::size_t count = std::size_t(std::count(flipped.begin(), flipped.end(), 1));
      if(2 * count > soup.size())
      {
        for(Polygon& poly : soup) std::reverse(poly.begin(), poly.end());
        count = soup.size() - count;
      }
      result.repairs.reoriented_faces = count;
    }
  }
  Mesh& mesh = result.mesh;
  if(!internal::build_mesh(mesh_points, soup, mesh))
    throw Input_error(at + ": the faces do not form a manifold polygon mesh");
  if(mesh.number_of_vertices() != mesh_points.size() || mesh.number_of_faces() != soup.size())
    throw Input_error(at + ": could not build a polygon mesh from the faces");

  // Topology: one component, one boundary loop, genus 0.
  {
    std::vector<int> component(mesh.number_of_faces(), -1);
    int components = 0;
    for(auto f0 : faces(mesh))
    {
      if(component[f0] >= 0) continue;
      std::vector<Mesh::Face_index> stack{f0};
      component[f0] = components;
      while(!stack.empty())
      {
        auto f = stack.back();
        stack.pop_back();
        for(auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
        {
          auto g = mesh.face(mesh.opposite(h));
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
    std::vector<char> seen(mesh.number_of_halfedges(), 0);
    for(auto h : halfedges(mesh))
    {
      if(!mesh.is_border(h) || seen[h]) continue;
      ++loops;
      for(auto g : CGAL::halfedges_around_face(h, mesh)) seen[g] = 1;
    }
    const long long chi =
      (long long)mesh.number_of_vertices() - (long long)mesh.number_of_edges() + (long long)mesh.number_of_faces();
    if(components > 1)
      throw Input_error(at + " has " + std::to_string(components) + " connected components; the method needs one disk");
    if(loops == 0)
      throw Input_error(at + " is a closed surface (no boundary, Euler characteristic " + std::to_string(chi) +
                        ", genus " + std::to_string((2 - chi) / 2) + "); the method needs a disk");
    const long long genus = (2 - (long long)loops - chi) / 2;
    if(loops > 1 || genus != 0)
      throw Input_error(at + " is not a disk: " + std::to_string(loops) + " boundary loop" + (loops > 1 ? "s" : "") +
                        ", genus " + std::to_string(genus) + "; the method needs one boundary loop and genus 0");
  }

  // Extent.
  {
    const auto box = CGAL::bbox_3(mesh.points().begin(), mesh.points().end());
    const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                      CGAL::square(box.zmax() - box.zmin()));
    if(!(diagonal >= limits.min_extent))
    {
      std::ostringstream value;
      value << diagonal;
      throw Input_error(at + " is too small: its bounding box diagonal is " + value.str() +
                        " (at least 1e-100 needed)");
    }
  }

  for(auto f : faces(mesh))
    if(mesh.degree(f) > 3) ++result.repairs.triangulated_polygons;
  result.triangulated_faces = result.repairs.triangulated_polygons;
  if(result.repairs.triangulated_polygons > 0 && !PMP::triangulate_faces(mesh))
    throw Input_error(at + ": a polygon face could not be triangulated");
  // Where the triangulation falls back to filling the polygon as a hole it removes the face
  // and recycles its elements: nothing is left removed, but the mesh is marked as holding
  // garbage until it is collected (which keeps the vertex indices, no vertex being removed).
  if(mesh.has_garbage())
  {
    if(mesh.number_of_removed_vertices() != 0)
      throw Input_error(at + ": the triangulation of a polygon face removed a vertex");
    mesh.collect_garbage();
  }

  // Zero-area triangles (collinear corners, decided exactly).
  auto is_degenerate = [&](Mesh::Face_index f) {
    auto h = mesh.halfedge(f);
    return CGAL::collinear(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                           mesh.point(mesh.target(mesh.next(h))));
  };
  std::size_t degenerate = 0;
  Mesh::Face_index first_degenerate;
  for(auto f : faces(mesh))
    if(is_degenerate(f) && degenerate++ == 0) first_degenerate = f;
  if(degenerate > 0)
  {
    auto corner_list = [&](Mesh::Face_index f) {
      std::vector<std::size_t> corners;
      for(auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        corners.push_back(result.file_vertex_of_mesh_vertex[std::size_t(v)]);
      std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
      std::string s;
      for(std::size_t c : corners) s += (s.empty() ? "" : ", ") + std::to_string(c);
      return s;
    };
    const std::string refusal = at + ": " + std::to_string(degenerate) + " zero-area triangle" +
                                (degenerate > 1 ? "s" : "") + ", the first with corners (" +
                                corner_list(first_degenerate) + ")";
    const std::size_t vertex_count = mesh.number_of_vertices();
    bool repaired = false;
    try
    {
      repaired = PMP::remove_degenerate_faces(mesh);
    }
    catch(const std::exception&)
    {
      repaired = false;
    }
    if(repaired)
    {
      // Accept only a repair that keeps every vertex, a valid triangulated disk and no
      // zero-area triangle.
      if(mesh.number_of_removed_vertices() != 0 || mesh.number_of_vertices() != vertex_count) repaired = false;
      if(repaired && (!mesh.is_valid(false) || !CGAL::is_triangle_mesh(mesh))) repaired = false;
      if(repaired)
      {
        mesh.collect_garbage();
        std::size_t loops = 0;
        std::vector<char> seen(mesh.number_of_halfedges(), 0);
        for(auto h : halfedges(mesh))
        {
          if(!mesh.is_border(h) || seen[h]) continue;
          ++loops;
          for(auto g : CGAL::halfedges_around_face(h, mesh)) seen[g] = 1;
        }
        const long long chi = (long long)mesh.number_of_vertices() - (long long)mesh.number_of_edges() +
                              (long long)mesh.number_of_faces();
        if(loops != 1 || chi != 1) repaired = false;
        for(auto v : mesh.vertices())
        {
          if(mesh.is_isolated(v)) repaired = false;
          // A vertex with two boundary passes would be non-manifold.
          std::size_t border_out = 0;
          for(auto h : CGAL::halfedges_around_source(v, mesh)) border_out += mesh.is_border(h) ? 1 : 0;
          if(border_out > 1) repaired = false;
        }
        for(auto f : faces(mesh))
          if(repaired && is_degenerate(f)) repaired = false;
      }
    }
    if(!repaired) throw Input_error(refusal + "; it cannot be repaired without removing vertices");
    result.repairs.repaired_degenerate_faces = degenerate;
  }
  return result;
}

/// Reads `path` and checks it; throws Input_error with the reason when qiso cannot take it.
inline Input_mesh read_input_mesh(const std::string& path, const Input_limits& limits = Input_limits())
{
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if(ec && ec != std::errc::no_such_file_or_directory)
    throw Input_error("cannot read '" + path + "': " + ec.message());
  if(!fs::exists(status)) throw Input_error("cannot read '" + path + "': no such file");
  if(fs::is_directory(status)) throw Input_error("cannot read '" + path + "': it is a directory");
  if(!fs::is_regular_file(status)) throw Input_error("cannot read '" + path + "': not a regular file");
  const std::string format = internal::lower_extension(path);
  if(format != "off" && format != "obj" && format != "ply")
    throw Input_error("'" + path + "': unsupported format '" + (format.empty() ? std::string("(no extension)") : "." + format) +
                      "' (qiso reads .off, .obj and .ply)");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if(ec) throw Input_error("cannot read '" + path + "': " + ec.message());
  if(bytes > limits.max_file_bytes)
    throw Input_error("'" + path + "' is " + std::to_string(bytes >> 20) + " MiB, more than the " +
                      std::to_string(limits.max_file_bytes >> 20) + " MiB qiso reads");
  std::ifstream in(path, std::ios::binary);
  if(!in) throw Input_error("cannot open '" + path + "' for reading: " + std::strerror(errno));
  std::string content(std::size_t(bytes), '\0');
  if(bytes > 0 && !in.read(&content[0], std::streamsize(bytes)))
    throw Input_error("cannot read '" + path + "': read error");
  return parse_input_mesh(content, format, path, limits);
}

} // namespace qiso

#endif // QISO_INPUT_MESH_H
