// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reading and checking qiso's input. Plain ASCII OFF (one record per line, nothing else)
// is parsed in one pass, STL (ASCII or binary) by qiso's own reader; every other OFF, OBJ
// and PLY is read by CGAL's readers after a pre-scan of the file that mirrors their record
// structure and bounds every count they allocate from (header counts, per-face vertex
// counts, PLY list lengths) by what the file can hold. The polygon soup is then repaired
// where the repair is unambiguous and checked for everything the method needs (finite
// coordinates, valid indices, manifold edges, an orientable surface).
// Every refusal is an Input_error whose message names what was found and where.
//
// Accepted repairs, each counted in Input_repairs:
// - the corners of STL facets at exactly the same position become one vertex; the file's
//   vertices of an STL file are these points, in the order of their first occurrence;
// - exact duplicate vertices (bitwise equal coordinates) are merged into the first of
//   them; faces that collapse to fewer than three vertices by the merge are dropped;
// - vertices that belong to no face are left out of the mesh (the outputs in file order
//   keep their line, with zero curvatures and no direction);
// - a non-manifold vertex, whose faces form several fans meeting only there, becomes one
//   vertex per fan (as CGAL::Polygon_mesh_processing::duplicate_non_manifold_vertices()
//   does), the copies appended to the mesh's vertices;
// - inconsistently oriented faces are flipped (CGAL::Polygon_mesh_processing::
//   orient_polygon_soup), keeping the orientation of the majority of the faces;
// - polygons with more than three sides are triangulated;
// - zero-area triangles are repaired by CGAL's degenerate-face removal (edge flips,
//   removal of boundary caps) when that keeps every vertex and the topology.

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
#include <numeric>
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
  std::size_t merged_stl_corners = 0;     // STL facet corners at the position of an earlier corner
  std::size_t merged_vertices = 0;        // file vertices merged into an earlier exact duplicate
  std::size_t collapsed_faces = 0;        // faces dropped because the merge left fewer than 3 vertices
  std::size_t unreferenced_vertices = 0;  // file vertices of no face, left out of the mesh
  std::size_t split_non_manifold_vertices = 0; // vertices whose faces form several fans
  std::size_t split_vertex_copies = 0;    // mesh vertices added by those splits (one per extra fan)
  std::size_t reoriented_faces = 0;       // faces flipped to agree with their neighbours
  std::size_t triangulated_polygons = 0;  // faces with more than three sides
  std::size_t repaired_degenerate_faces = 0; // zero-area triangles removed by flips or boundary cuts
};

/// The checked input: a triangulated, manifold, oriented surface of any genus, in one or more
/// connected components.
///
/// The file's vertices are its vertex records (OFF, OBJ, PLY) or the distinct corner
/// positions of its facets in the order of their first occurrence (STL). When nothing was
/// merged, left out or split, vertex `i` of `mesh` is vertex `i` of the file. Otherwise the
/// mesh has one vertex per class of exact duplicates that belongs to a face, in the file
/// order of the first members, then the copies made by splitting non-manifold vertices:
/// `mesh_vertex_of_file_vertex[i]` is the mesh vertex of file vertex `i` (the one of the
/// first fan for a split vertex, `no_mesh_vertex` for a vertex of no face), and a
/// per-vertex output "in input order" has one line per file vertex, duplicates repeating
/// the values of their mesh vertex.
struct Input_mesh
{
  /// The value of `mesh_vertex_of_file_vertex` for a file vertex of no face.
  static constexpr std::size_t no_mesh_vertex = std::size_t(-1);

  Mesh mesh;
  std::string path;
  std::string format;          // "off", "obj", "ply" or "stl"
  std::size_t file_vertices = 0;
  std::size_t file_faces = 0;  // polygons (STL: facets) in the file
  std::size_t triangulated_faces = 0; // polygons with more than three sides, triangulated
  Input_repairs repairs;
  std::vector<std::size_t> mesh_vertex_of_file_vertex; // size file_vertices
  std::vector<std::size_t> file_vertex_of_mesh_vertex; // the first file vertex of each class; of the original for a copy
  std::vector<std::pair<std::size_t, Point_3>> unreferenced_points; // file vertex and position, in file order

  /// Whether file vertex `i` belongs to a face, and so has a mesh vertex.
  bool has_mesh_vertex(std::size_t i) const { return mesh_vertex_of_file_vertex.at(i) != no_mesh_vertex; }
  /// The mesh vertex that file vertex `i` became; `Mesh::null_vertex()` for a vertex of no face.
  Mesh::Vertex_index vertex_of_file_vertex(std::size_t i) const
  {
    return has_mesh_vertex(i) ? Mesh::Vertex_index(Mesh::size_type(mesh_vertex_of_file_vertex[i])) : Mesh::null_vertex();
  }
  /// The position of file vertex `i`, which belongs to no face.
  const Point_3& unreferenced_point(std::size_t i) const
  {
    const auto it = std::lower_bound(unreferenced_points.begin(), unreferenced_points.end(), i,
                                     [](const auto& entry, std::size_t j) { return entry.first < j; });
    if(it == unreferenced_points.end() || it->first != i) throw std::out_of_range("file vertex of a face");
    return it->second;
  }
  /// The number of mesh vertices of file vertex `i`: 0 when it belongs to no face, more than
  /// one when it was split at a non-manifold point.
  std::size_t mesh_vertex_count(std::size_t i) const
  {
    if(!has_mesh_vertex(i)) return 0;
    const std::size_t first = file_vertex_of_mesh_vertex[mesh_vertex_of_file_vertex[i]];
    return std::size_t(std::count(file_vertex_of_mesh_vertex.begin(), file_vertex_of_mesh_vertex.end(), first));
  }
  /// True when vertex `i` of the mesh is vertex `i` of the file for every `i`, and the mesh
  /// has no other vertex.
  bool has_file_vertex_order() const
  {
    return repairs.merged_vertices == 0 && repairs.unreferenced_vertices == 0 && repairs.split_vertex_copies == 0;
  }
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
class Off_prescan
{
public:
  Off_prescan(std::istream& in, const std::string& name, std::size_t bytes) : in_(in), name_(name), bytes_(bytes) {}

  void run()
  {
    check_header_numbers();
    read_header();
    for(std::size_t i = 0; i < nv_; ++i) check_vertex_line(i);
    for(std::size_t f = 0; f < nf_; ++f) check_face_line(f);
  }

private:
  /// CGAL's header parser adds the vertex and face counts in int arithmetic: bounds every
  /// number of the header by the file size before it reads them, then rewinds. The header is
  /// the keyword (which may be missing), the dimension for "nOFF", and the three counts; the
  /// numbers after them are coordinates, which may be large integers.
  void check_header_numbers()
  {
    const std::streampos start = in_.tellg();
    std::string line, token;
    int numbers = 0, header_numbers = 3;
    bool first = true;
    while(numbers < header_numbers && std::getline(in_, line))
    {
      std::istringstream ss(line.substr(0, line.find('#')));
      while(numbers < header_numbers && ss >> token)
      {
        // CGAL's header parser reads a binary header's counts unchecked (and doubles one in int
        // arithmetic): qiso reads ASCII only, so the keyword is refused before it parses. Its
        // keywords end at any character that is not alphanumeric, so BINARY may also follow
        // OFF within one token here ("OFF\x0eBINARY").
        if(token.find("BINARY") != std::string::npos)
          throw Input_error("'" + name_ + "' is a binary OFF file; qiso reads ASCII OFF, OBJ, PLY or STL");
        const bool keyword = first && token.find("OFF") != std::string::npos;
        first = false;
        if(keyword)
        {
          if(token.find('n') != std::string::npos) header_numbers = 4;
          // The keyword ends at its first character that is neither a letter nor a digit; a
          // number after it within the token ("OFF)1388888888") is the first header number.
          const std::string rest = token.substr(token.find("OFF") + 3);
          const std::size_t number = rest.find_first_of("0123456789+-");
          if(number != std::string::npos)
          {
            ++numbers;
            check_header_count(rest.substr(number));
          }
          continue;
        }
        ++numbers;
        check_header_count(token);
      }
    }
    in_.clear();
    in_.seekg(start);
  }

  /// Refuses a header number whose leading digits are a negative count or one larger than
  /// the file; a token without leading digits is left to CGAL's parser.
  void check_header_count(std::string token) const
  {
    const std::size_t sign = (token[0] == '-' || token[0] == '+') ? 1 : 0;
    std::size_t digits = sign;
    while(digits < token.size() && std::isdigit((unsigned char)token[digits])) ++digits;
    if(digits == sign) return;
    if(token[0] == '-' && token.find_first_not_of("0", 1) < digits)
      throw Input_error("'" + name_ + "' has a negative count (" + excerpt(token.substr(0, digits)) +
                        ") in its OFF header");
    token = token.substr(sign, digits - sign);
    digits -= sign;
    if(digits > 12 || std::stoull(token.substr(0, digits)) > bytes_)
      throw Input_error("'" + name_ + "' announces " + excerpt(token.substr(0, digits)) +
                        " elements in its OFF header but holds only " + std::to_string(bytes_) +
                        " bytes: truncated or corrupt header");
  }

  /// Reads the header with CGAL's scanner, refuses the OFF variants qiso does not read and
  /// counts the file cannot hold, and keeps what the vertex and face lines must carry.
  void read_header()
  {
    CGAL::File_scanner_OFF scanner(in_, false);
    if(in_.fail()) throw Input_error("'" + name_ + "' is not an OFF file (malformed or missing OFF header)");
    if(scanner.binary())
      throw Input_error("'" + name_ + "' is a binary OFF file; qiso reads ASCII OFF, OBJ, PLY or STL");
    if(scanner.skel()) throw Input_error("'" + name_ + "' is a SKEL file, not an OFF surface");
    if(scanner.n_dimensional() && scanner.dimension() != 3)
      throw Input_error("'" + name_ + "' has " + std::to_string(scanner.dimension()) +
                        "-dimensional vertices; qiso needs 3D");
    if(scanner.has_textures())
      throw Input_error("'" + name_ +
                        "' is an OFF file with texture coordinates (ST prefix), which qiso does not read");
    nv_ = scanner.size_of_vertices();
    nf_ = scanner.size_of_facets();
    // A vertex line has at least 6 bytes ("0 0 0\n"), a face line at least 8 ("3 0 1 2\n").
    if(nv_ > bytes_ / 6 || nf_ > bytes_ / 8 || nv_ * 6 + nf_ * 8 > bytes_)
      throw Input_error("'" + name_ + "' announces " + std::to_string(nv_) + " vertices and " + std::to_string(nf_) +
                        " faces but holds only " + std::to_string(bytes_) + " bytes: truncated or corrupt header");
    // Entries of a vertex line: coordinates, then normals (N), then colors (C). CGAL's scanner
    // indexes colors without bounds checks and keeps reading colors once one line had them,
    // and reads one color entry as an index into a fixed color map: so with C, every vertex
    // line, and every face line, must carry the same number of color entries, 0, 3 or 4.
    const std::size_t coordinates = scanner.is_homogeneous() ? 4 : 3;
    min_entries_ = coordinates + (scanner.has_normals() ? coordinates : 0);
    colors_ = scanner.has_colors();
  }

  /// Reads the next line as CGAL's reader does (after comments) into `line_`, and its numbers
  /// into `entries_`. False where the file ends, or has a blank line, where a record is due.
  bool read_record()
  {
    in_ >> CGAL::skip_comment_OFF;
    in_.clear(in_.rdstate() & ~std::ios::failbit);
    line_.clear();
    if(!std::getline(in_, line_)) return false;
    const std::size_t hash = line_.find('#');
    if(hash != std::string::npos) line_.erase(hash);
    ss_.clear();
    ss_.str(line_);
    entries_.clear();
    double d;
    while(ss_ >> CGAL::IO::iformat(d)) entries_.push_back(d);
    return !entries_.empty() || line_.find_first_not_of(" \t\r") != std::string::npos;
  }

  Input_error truncated(const char* what, std::size_t i, std::size_t n) const
  {
    return Input_error("'" + name_ + "' is truncated: it ends at " + what + " " + std::to_string(i) + " of the " +
                       std::to_string(n) + " " + (std::strcmp(what, "vertex") == 0 ? "vertices" : "faces") +
                       " its header announces");
  }

  /// With colors, `count` color entries on a line, as many as on the first line of its kind.
  void check_colors(long& expected, std::size_t count, const char* what, std::size_t index) const
  {
    if(!colors_) return;
    if(count != 0 && count != 3 && count != 4)
      throw Input_error("'" + name_ + "': " + what + " " + std::to_string(index) + " has " + std::to_string(count) +
                        " color entries (0, 3 or 4 expected)");
    if(expected >= 0 && long(count) != expected)
      throw Input_error("'" + name_ + "': " + what + " " + std::to_string(index) + " has " + std::to_string(count) +
                        " color entries, but the first " + what + " has " + std::to_string(expected));
    expected = long(count);
  }

  /// CGAL converts the first three color entries to bytes unchecked: as they are when all
  /// three are integers, else times 255: so each lies in 0 to 255, or in 0 to 1 when one is not an integer.
  void check_color_range(std::size_t first, std::size_t count, const char* what, std::size_t index) const
  {
    if(!colors_ || count < 3) return;
    bool fractional = false;
    for(std::size_t k = first; k < first + 3; ++k) fractional = fractional || entries_[k] != std::floor(entries_[k]);
    const double top = fractional ? 1.0 : 255.0;
    for(std::size_t k = first; k < first + 3; ++k)
      if(!(entries_[k] >= 0 && entries_[k] <= top))
        throw Input_error("'" + name_ + "': " + what + " " + std::to_string(index) + " has the color entry " +
                          format_number(entries_[k]) + ", outside " + (fractional ? "0 to 1" : "0 to 255"));
  }

  /// Vertex `i`: its coordinates (and normals), then the color entries.
  void check_vertex_line(std::size_t i)
  {
    if(!read_record()) throw truncated("vertex", i, nv_);
    if(entries_.size() < min_entries_ && in_.eof()) throw truncated("vertex", i, nv_);
    if(entries_.size() < min_entries_)
      throw Input_error("'" + name_ + "': vertex " + std::to_string(i) + " has " + std::to_string(entries_.size()) +
                        " readable numbers, " + std::to_string(min_entries_) + " needed ('" + excerpt(line_) + "')");
    check_colors(vertex_colors_, entries_.size() - min_entries_, "vertex", i);
    check_color_range(min_entries_, entries_.size() - min_entries_, "vertex", i);
  }

  /// Face `f`: a vertex count of at least 3 that its line holds, as many vertex indices in
  /// range, then the color entries.
  void check_face_line(std::size_t f)
  {
    if(!read_record()) throw truncated("face", f, nf_);
    if(entries_.empty())
      throw Input_error("'" + name_ + "': face " + std::to_string(f) + " is not a list of numbers ('" +
                        excerpt(line_) + "')");
    const double count = entries_[0];
    if(count >= 0 && count == std::floor(count) && count > double(entries_.size() - 1) && in_.eof() && count < 1e6)
      throw truncated("face", f, nf_);
    if(!(count >= 0) || count != std::floor(count) || count > double(entries_.size() - 1))
      throw Input_error("'" + name_ + "': face " + std::to_string(f) + " announces " + format_number(count) +
                        " vertices but its line holds " + std::to_string(entries_.size() - 1) + " indices");
    const std::size_t n = std::size_t(count);
    if(n < 3)
      throw Input_error("'" + name_ + "': face " + std::to_string(f) + " has " + std::to_string(n) +
                        " vertices (at least 3 needed)");
    check_colors(face_colors_, entries_.size() - 1 - n, "face", f);
    check_color_range(1 + n, entries_.size() - 1 - n, "face", f);
    for(std::size_t k = 1; k <= n; ++k)
      if(!(entries_[k] >= 0) || entries_[k] != std::floor(entries_[k]) || entries_[k] >= double(nv_))
        throw Input_error("'" + name_ + "': face " + std::to_string(f) + " refers to vertex " +
                          format_number(entries_[k]) + ", but the vertices are numbered 0 to " +
                          std::to_string(nv_) + " - 1");
  }

  std::istream& in_;
  const std::string& name_;
  const std::size_t bytes_;
  std::size_t nv_ = 0, nf_ = 0;   // as the header announces them
  std::size_t min_entries_ = 0;   // of a vertex line: coordinates, and normals with N
  bool colors_ = false;           // C: color entries may follow a vertex's and a face's numbers
  long vertex_colors_ = -1, face_colors_ = -1; // color entries of the first vertex and face line
  std::string line_;
  std::vector<double> entries_;
  std::istringstream ss_; // one stream for all lines: constructing one per line costs more than the parsing
};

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

/// The PLY pre-scan: the header, the elements qiso needs, then the body.
class Ply_prescan
{
public:
  Ply_prescan(std::istream& in, const std::string& name, std::size_t bytes) : in_(in), name_(name), bytes_(bytes) {}

  void run()
  {
    read_header();
    check_elements();
    if(format_ == 0)
      check_ascii_body();
    else
      check_binary_body();
  }

private:
  [[noreturn]] void refuse(const std::string& what) const { throw Input_error("'" + name_ + "': " + what); }

  Input_error truncated(const Ply_element& e, unsigned long long item) const
  {
    return Input_error("'" + name_ + "' is truncated: it ends in " + excerpt(e.name) + " " + std::to_string(item) +
                       " of the " + std::to_string(e.count) + " its header announces");
  }

  /// The header up to end_header: the magic on the first line, the format on the second,
  /// then the elements with their properties, comments and obj_info.
  void read_header()
  {
    std::string line;
    std::size_t line_number = 0;
    bool ended = false;
    while(std::getline(in_, line))
    {
      ++line_number;
      std::istringstream ss(line);
      if(line_number == 1)
      {
        std::string magic;
        if(!(ss >> magic) || magic != "ply") throw Input_error("'" + name_ + "' is not a PLY file (no 'ply' magic)");
        continue;
      }
      if(line_number == 2)
      {
        read_format_line(ss, line);
        continue;
      }
      std::string keyword;
      if(!(ss >> keyword)) refuse("empty line " + std::to_string(line_number) + " in the PLY header");
      if(keyword == "end_header")
      {
        ended = true;
        break;
      }
      if(keyword == "element")
        read_element_line(ss, line);
      else if(keyword == "property")
        read_property_line(ss, line);
      else if(keyword != "comment" && keyword != "obj_info")
        refuse("unknown PLY header keyword '" + excerpt(keyword) + "'");
    }
    if(!ended) throw Input_error("'" + name_ + "' is truncated: its PLY header has no end_header line");
    if(format_ < 0) refuse("the PLY header has no format line");
  }

  /// "format ascii|binary_little_endian|binary_big_endian VERSION".
  void read_format_line(std::istringstream& ss, const std::string& line)
  {
    std::string tag, kind, version;
    if(!(ss >> tag >> kind >> version) || tag != "format") refuse("malformed PLY format line '" + excerpt(line) + "'");
    if(kind == "ascii") format_ = 0;
    else if(kind == "binary_little_endian") format_ = 1;
    else if(kind == "binary_big_endian") format_ = 2;
    else refuse("unknown PLY format '" + excerpt(kind) + "'");
  }

  /// "element NAME COUNT", the count bounded by the file size (every element takes a byte).
  void read_element_line(std::istringstream& ss, const std::string& line)
  {
    Ply_element e;
    std::string count;
    long long value = -1;
    if(!(ss >> e.name >> count) || !parse_integer_token(count, value) || value < 0)
      refuse("malformed PLY element line '" + excerpt(line) + "'");
    e.count = (unsigned long long)value;
    if(e.count > bytes_)
      refuse("announces " + std::to_string(e.count) + " " + excerpt(e.name) + " elements but holds only " +
             std::to_string(bytes_) + " bytes: truncated or corrupt header");
    elements_.push_back(e);
  }

  /// "property TYPE NAME" or "property list LENGTH_TYPE TYPE NAME", of the last element.
  void read_property_line(std::istringstream& ss, const std::string& line)
  {
    if(elements_.empty()) refuse("PLY property line before any element: '" + excerpt(line) + "'");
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
    elements_.back().properties.push_back(p);
  }

  /// The vertices need floating-point x, y and z, the faces a list of 32-bit vertex indices.
  void check_elements() const
  {
    bool have_vertices = false, have_faces = false;
    for(const Ply_element& e : elements_)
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
  }

  /// ASCII: every token a plain number, so that CGAL's stream reads consume exactly one token
  /// each, and an integer where the property is integral.
  void check_ascii_body()
  {
    for(const Ply_element& e : elements_)
      for(unsigned long long item = 0; item < e.count; ++item)
        for(const Ply_property& p : e.properties)
        {
          const std::size_t values = p.list ? ascii_list_length(e, item, p) : 1;
          for(std::size_t k = 0; k < values; ++k)
          {
            long long v;
            if(p.integral && !parse_integer_token(next_token(e, item), v))
              refuse(excerpt(e.name) + " " + std::to_string(item) + " holds '" + excerpt(token_) +
                     "' for the integer property '" + excerpt(p.name) + "'");
            if(!p.integral) next_token(e, item);
          }
        }
  }

  /// The next token of item `item` of `e`, which must be a number.
  const std::string& next_token(const Ply_element& e, unsigned long long item)
  {
    if(!(in_ >> token_)) throw truncated(e, item);
    if(!is_number_token(token_))
      refuse(excerpt(e.name) + " " + std::to_string(item) + " holds '" + excerpt(token_) + "', not a number");
    return token_;
  }

  /// A list length within the range of its type, so that CGAL's read gives the same value,
  /// and bounded by the file size.
  std::size_t ascii_list_length(const Ply_element& e, unsigned long long item, const Ply_property& p)
  {
    long long n = -1;
    const long long type_max = p.size_signed ? (1ll << (8 * p.size_bytes - 1)) - 1 : (1ll << (8 * p.size_bytes)) - 1;
    if(!parse_integer_token(next_token(e, item), n) || n < 0 || n > type_max || (unsigned long long)n > bytes_ / 2)
      refuse(excerpt(e.name) + " " + std::to_string(item) + " has an invalid list length '" + excerpt(token_) + "'");
    return std::size_t(n);
  }

  /// Binary: every value within the bytes left, every list length non-negative and its
  /// values within the bytes left.
  void check_binary_body()
  {
    const std::streamoff start = in_.tellg();
    if(start < 0) throw Input_error("'" + name_ + "' is truncated: nothing after the PLY header");
    left_ = bytes_ - std::size_t(start);
    for(const Ply_element& e : elements_)
      for(unsigned long long item = 0; item < e.count; ++item)
        for(const Ply_property& p : e.properties)
        {
          if(!p.list)
          {
            skip(std::size_t(p.bytes), e, item);
            in_.seekg(p.bytes, std::ios::cur);
            continue;
          }
          skip(std::size_t(p.size_bytes), e, item);
          const long long n = binary_list_length(p);
          if(n < 0)
            refuse(excerpt(e.name) + " " + std::to_string(item) + " has an invalid list length " + std::to_string(n));
          if((unsigned long long)n * (unsigned long long)p.bytes > left_)
            refuse(excerpt(e.name) + " " + std::to_string(item) + " has the list length " + std::to_string(n) +
                   " but only " + std::to_string(left_) + " bytes are left: truncated or corrupt");
          skip(std::size_t(n) * std::size_t(p.bytes), e, item);
          in_.seekg(std::streamoff(n) * p.bytes, std::ios::cur);
        }
  }

  /// Counts `n` bytes of item `item` of `e` off the bytes left.
  void skip(std::size_t n, const Ply_element& e, unsigned long long item)
  {
    if(n > left_) throw truncated(e, item);
    left_ -= n;
  }

  /// Reads the length of list property `p` in the file's byte order.
  long long binary_list_length(const Ply_property& p)
  {
    in_.read(buffer_, p.size_bytes);
    if(format_ == 2) std::reverse(buffer_, buffer_ + p.size_bytes);
    switch(p.size_bytes)
    {
    case 1: return p.size_signed ? (long long)(std::int8_t)buffer_[0] : (long long)(std::uint8_t)buffer_[0];
    case 2: { std::int16_t s; std::uint16_t u; std::memcpy(&s, buffer_, 2); std::memcpy(&u, buffer_, 2);
              return p.size_signed ? (long long)s : (long long)u; }
    default: { std::int32_t s; std::uint32_t u; std::memcpy(&s, buffer_, 4); std::memcpy(&u, buffer_, 4);
               return p.size_signed ? (long long)s : (long long)u; }
    }
  }

  std::istream& in_;
  const std::string& name_;
  const std::size_t bytes_;
  std::vector<Ply_element> elements_;
  int format_ = -1;     // 0 ascii, 1 little endian, 2 big endian
  std::string token_;   // the last token read of an ASCII body
  std::size_t left_ = 0; // bytes of a binary body not yet walked
  char buffer_[8] = {};  // the last list length read of a binary body
};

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

// ---------------------------------------------------------------------------------------
// STL: one triangle per facet, each with its own three corners; the reader gives the 3 F
// corners as points and the facets as triangles on them (the parser merges the corners).
// Binary STL is an 80-byte header, a uint32 facet count and 50 bytes per facet (normal and
// three corners as little-endian float32, a uint16 attribute), so the size must be exactly
// 84 + 50 N. ASCII STL starts with `solid`, as the headers of some binary files do: a file
// starting with `solid` is read as ASCII when its text parses, else as binary when its size
// fits its count; else it is refused as ASCII (naming the line) when it is text, as binary
// (naming the size it should have) when it holds control bytes.
class Stl_reader
{
public:
  Stl_reader(const std::string& content, const std::string& name, std::vector<Point_3>& points,
             std::vector<Polygon>& polygons)
    : content_(content), name_(name), points_(points), polygons_(polygons)
  {}

  void run()
  {
    if(!starts_with_solid())
    {
      read_binary();
      return;
    }
    try
    {
      read_ascii();
    }
    catch(const Input_error&)
    {
      if(!binary_size_fits() && !looks_binary()) throw;
      if(!binary_size_fits())
        throw Input_error("'" + name_ + "' is not a valid binary STL: " + binary_size_problem() +
                          "; its header starts with 'solid', but it is no ASCII STL either");
      points_.clear();
      polygons_.clear();
      read_binary();
    }
  }

private:
  bool starts_with_solid() const
  {
    const std::size_t first = content_.find_first_not_of(" \t\r\n");
    return first != std::string::npos && lower(content_.substr(first, 5)) == "solid";
  }

  /// Control bytes other than white space: no text file.
  bool looks_binary() const
  {
    return std::any_of(content_.begin(), content_.end(), [](char c) {
      return (unsigned char)c < 0x20 && !std::isspace((unsigned char)c);
    });
  }

  static std::string lower(std::string s)
  {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
  }

  /// The facet count of a binary header.
  std::uint64_t binary_count() const
  {
    std::uint64_t n = 0;
    for(int k = 3; k >= 0; --k) n = (n << 8) | std::uint8_t(content_[std::size_t(80 + k)]);
    return n;
  }

  bool binary_size_fits() const { return content_.size() >= 84 && content_.size() == 84 + 50 * binary_count(); }

  std::string binary_size_problem() const
  {
    if(content_.size() < 84)
      return "it holds " + std::to_string(content_.size()) + " bytes, fewer than the 84 of a binary STL header";
    const std::uint64_t n = binary_count();
    return "its header announces " + std::to_string(n) + " facets, 84 + 50 * " + std::to_string(n) + " = " +
           std::to_string(84 + 50 * n) + " bytes, but it holds " + std::to_string(content_.size()) +
           " bytes (truncated, or a size mismatch)";
  }

  /// The little-endian float32 at byte `at`, as a double.
  double binary_float(std::size_t at) const
  {
    std::uint32_t bits = 0;
    for(int k = 3; k >= 0; --k) bits = (bits << 8) | std::uint8_t(content_[at + std::size_t(k)]);
    float value;
    std::memcpy(&value, &bits, 4);
    return double(value);
  }

  void read_binary()
  {
    if(!binary_size_fits()) throw Input_error("'" + name_ + "' is not a valid binary STL: " + binary_size_problem());
    const std::size_t n = std::size_t(binary_count());
    if(n == 0) throw Input_error("'" + name_ + "' has no facets");
    points_.reserve(3 * n);
    polygons_.reserve(n);
    for(std::size_t f = 0; f < n; ++f)
    {
      const std::size_t record = 84 + 50 * f + 12; // after the normal
      for(std::size_t c = 0; c < 3; ++c)
        points_.emplace_back(binary_float(record + 12 * c), binary_float(record + 12 * c + 4),
                             binary_float(record + 12 * c + 8));
      polygons_.push_back({3 * f, 3 * f + 1, 3 * f + 2});
    }
  }

  [[noreturn]] void refuse(const std::string& what) const
  {
    throw Input_error("'" + name_ + "', line " + std::to_string(line_) + ": " + what);
  }

  /// The next white-space separated token, empty at the end of the file; counts the lines.
  std::string next_token()
  {
    while(at_ < content_.size() && std::isspace((unsigned char)content_[at_]))
      if(content_[at_++] == '\n') ++line_;
    const std::size_t first = at_;
    while(at_ < content_.size() && !std::isspace((unsigned char)content_[at_])) ++at_;
    return content_.substr(first, at_ - first);
  }

  /// The rest of the line (a solid's name).
  void skip_line()
  {
    while(at_ < content_.size() && content_[at_] != '\n') ++at_;
  }

  /// The next token, which must be `keyword` (in any case).
  void expect(const char* keyword, const char* where)
  {
    const std::string token = next_token();
    if(token.empty()) refuse(std::string("the file ends ") + where + " (truncated, or no endsolid)");
    if(lower(token) != keyword)
      refuse("'" + std::string(keyword) + "' expected " + where + ", found '" + excerpt(token) + "'");
  }

  /// The next token as a number, finite for a coordinate (the normals are not used).
  double number(bool coordinate, const char* where)
  {
    std::string token = next_token();
    if(token.empty()) refuse(std::string("the file ends ") + where + " (truncated, or no endsolid)");
    const char* first = token.data() + (token[0] == '+' ? 1 : 0);
    const char* const end = token.data() + token.size();
    double value = 0;
    const auto parsed = std::from_chars(first, end, value, std::chars_format::general);
    if(parsed.ptr != end || (coordinate && !is_number_token(token)))
      refuse("'" + excerpt(token) + "' is not a number (" + where + ")");
    if(parsed.ec == std::errc::result_out_of_range) value = std::strtod(token.c_str(), nullptr); // 0 or a subnormal when tiny
    if(coordinate && !std::isfinite(value))
      refuse("the coordinate " + excerpt(token) + " is not finite (" + where + ")");
    return value;
  }

  /// solid [name] { facet normal nx ny nz outer loop vertex x y z (3 times) endloop endfacet }
  /// endsolid [name], then nothing but white space.
  void read_ascii()
  {
    expect("solid", "at the start");
    skip_line();
    for(;;)
    {
      const std::string token = lower(next_token());
      if(token == "endsolid") break;
      if(token != "facet")
        refuse(token.empty() ? std::string("the file ends inside the solid (truncated, or no endsolid)")
                             : "'facet' or 'endsolid' expected, found '" + excerpt(token) + "'");
      const std::size_t f = polygons_.size();
      const std::string where = "in facet " + std::to_string(f);
      expect("normal", where.c_str());
      for(int k = 0; k < 3; ++k) number(false, where.c_str());
      expect("outer", where.c_str());
      expect("loop", where.c_str());
      for(int c = 0; c < 3; ++c)
      {
        expect("vertex", where.c_str());
        const double x = number(true, where.c_str()), y = number(true, where.c_str()), z = number(true, where.c_str());
        points_.emplace_back(x, y, z);
      }
      expect("endloop", where.c_str());
      expect("endfacet", where.c_str());
      polygons_.push_back({3 * f, 3 * f + 1, 3 * f + 2});
    }
    skip_line();
    const std::string rest = next_token();
    if(!rest.empty()) refuse("'" + excerpt(rest) + "' after endsolid (qiso reads one solid per file)");
    if(polygons_.empty()) throw Input_error("'" + name_ + "' has no facets");
  }

  const std::string& content_;
  const std::string& name_;
  std::vector<Point_3>& points_;
  std::vector<Polygon>& polygons_;
  std::size_t at_ = 0;   // the next byte of an ASCII file
  std::size_t line_ = 1; // its line
};

// Reads the polygon soup: plain ASCII OFF in one pass, STL with Stl_reader (its facets'
// corners unmerged), else with CGAL's reader for `format`, after the pre-scan.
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
        Off_prescan(scan, name, content.size()).run();
      }
      std::istringstream in(content);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    }
    else if(format == "ply")
    {
      {
        std::istringstream scan(content, std::ios::in | std::ios::binary);
        Ply_prescan(scan, name, content.size()).run();
      }
      std::istringstream in(content, std::ios::in | std::ios::binary);
      ok = CGAL::IO::read_PLY(in, points, polygons);
    }
    else if(format == "stl")
    {
      Stl_reader(content, name, points, polygons).run();
      ok = true;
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
      throw Input_error("'" + name + "': unsupported format '." + format + "' (OFF, OBJ, PLY or STL)");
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

/// The closed chains of border halfedges of `mesh`.
inline std::size_t count_boundary_loops(const Mesh& mesh)
{
  std::size_t loops = 0;
  std::vector<char> seen(mesh.number_of_halfedges(), 0);
  for(auto h : halfedges(mesh))
  {
    if(!mesh.is_border(h) || seen[h]) continue;
    ++loops;
    for(auto g : CGAL::halfedges_around_face(h, mesh)) seen[g] = 1;
  }
  return loops;
}

inline long long euler_characteristic(const Mesh& mesh)
{
  return (long long)mesh.number_of_vertices() - (long long)mesh.number_of_edges() + (long long)mesh.number_of_faces();
}

/// The steps of parse_input_mesh(), in the order run() takes them: the file's soup is read
/// and checked, exact duplicate vertices (and STL corners) are merged, vertices of no face
/// are left out, the edges are checked to be manifold, non-manifold vertices are split, the
/// soup is oriented, then the mesh is built, triangulated and rid of its
/// zero-area triangles. Each step refuses with an Input_error naming what it found.
class Input_mesh_parser
{
public:
  Input_mesh_parser(const std::string& content, const std::string& format, const std::string& name,
                    const Input_limits& limits, Input_mesh& result)
    : content_(content), format_(format), name_(name), at_("'" + name + "'"), limits_(limits), result_(result),
      mesh_(result.mesh)
  {}

  void run()
  {
    result_.path = name_;
    result_.format = format_;
    check_content();
    read_file_soup();
    check_coordinates();
    check_file_faces();
    merge_duplicate_vertices();
    map_faces_to_mesh_vertices();
    number_stl_points();
    leave_out_unreferenced_vertices();
    // The sides of the polygons as edges, kept only for the manifold checks and the orientation.
    {
      std::vector<Edge_use> uses = sorted_edge_uses();
      check_manifold_edges(uses);
      if(split_non_manifold_vertices()) uses = sorted_edge_uses();
      orient_faces(uses);
    }
    build_polygon_mesh();
    check_extent();
    triangulate_polygons();
    repair_degenerate_faces();
  }

private:
  /// One side of a polygon as an undirected edge a < b; `forward` when the polygon runs from a to b.
  struct Edge_use
  {
    std::size_t a, b, polygon;
    bool forward;
  };

  /// Mesh vertex `m` as the messages name it: its first file vertex.
  std::string file_vertex(std::size_t m) const { return std::to_string(result_.file_vertex_of_mesh_vertex[m]); }

  /// An empty file and one of white space only are named as such, before a reader sees them.
  void check_content() const
  {
    if(content_.empty()) throw Input_error(at_ + " is empty");
    if(content_.find_first_not_of(" \t\r\n") == std::string::npos) throw Input_error(at_ + " holds only white space");
  }

  /// The polygon soup as the file has it; its counts go to the report.
  void read_file_soup()
  {
    read_soup(content_, format_, name_, points_, polygons_);
    result_.file_vertices = points_.size();
    result_.file_faces = polygons_.size();
    if(points_.empty()) throw Input_error(at_ + " has no vertices");
    if(polygons_.empty()) throw Input_error(at_ + " has no faces");
  }

  /// Point `i` of the file's soup as the messages name it: a vertex, or an STL facet's corner.
  std::string file_point(std::size_t i) const
  {
    if(format_ == "stl") return "corner " + std::to_string(i % 3) + " of facet " + std::to_string(i / 3);
    return "vertex " + std::to_string(i);
  }

  /// Finite coordinates within the supported magnitude, so that the later stages stay far
  /// from overflow.
  void check_coordinates() const
  {
    for(std::size_t i = 0; i < points_.size(); ++i)
    {
      if(!internal::is_finite(points_[i]))
        throw Input_error(at_ + ": " + file_point(i) + " has a non-finite coordinate (NaN or infinity)");
      for(int c = 0; c < 3; ++c)
        if(std::abs(points_[i][c]) > limits_.max_abs_coordinate)
        {
          std::ostringstream value;
          value << points_[i][c];
          throw Input_error(at_ + ": " + file_point(i) + " has the coordinate " + value.str() +
                            ", beyond the supported magnitude of 1e100");
        }
    }
  }

  /// The faces as written in the file: at least three vertices, each a vertex of the file,
  /// none twice.
  void check_file_faces() const
  {
    for(std::size_t f = 0; f < polygons_.size(); ++f)
    {
      const Polygon& poly = polygons_[f];
      if(poly.size() < 3)
        throw Input_error(at_ + ": face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                          " vertices (at least 3 needed)");
      for(std::size_t k = 0; k < poly.size(); ++k)
      {
        if(poly[k] >= points_.size())
          throw Input_error(at_ + ": face " + std::to_string(f) + " refers to vertex " +
                            std::to_string((long long)poly[k]) + ", but the vertices are numbered 0 to " +
                            std::to_string(points_.size()) + " - 1");
        for(std::size_t l = k + 1; l < poly.size(); ++l)
          if(poly[k] == poly[l])
            throw Input_error(at_ + ": face " + std::to_string(f) + " uses vertex " + std::to_string(poly[k]) +
                              " twice");
      }
    }
  }

  /// Exact duplicate vertices merge into their first occurrence: one mesh vertex per class,
  /// in the file order of the first members, and the maps between file and mesh vertices.
  void merge_duplicate_vertices()
  {
    const std::vector<std::size_t> representative = duplicate_representatives(points_);
    std::vector<std::size_t> mesh_index(points_.size(), std::size_t(-1));
    for(std::size_t i = 0; i < points_.size(); ++i)
      if(representative[i] == i)
      {
        mesh_index[i] = result_.file_vertex_of_mesh_vertex.size();
        result_.file_vertex_of_mesh_vertex.push_back(i);
      }
    result_.repairs.merged_vertices = points_.size() - result_.file_vertex_of_mesh_vertex.size();
    result_.mesh_vertex_of_file_vertex.resize(points_.size());
    for(std::size_t i = 0; i < points_.size(); ++i)
      result_.mesh_vertex_of_file_vertex[i] = mesh_index[representative[i]];
    mesh_points_.reserve(result_.file_vertex_of_mesh_vertex.size());
    for(std::size_t i : result_.file_vertex_of_mesh_vertex) mesh_points_.push_back(points_[i]);
  }

  /// The faces on the mesh vertices: the corners a merge made equal become one, a face left
  /// with fewer than three vertices is dropped (a repair), and one that still meets itself
  /// is refused.
  void map_faces_to_mesh_vertices()
  {
    soup_.reserve(polygons_.size());
    for(std::size_t f = 0; f < polygons_.size(); ++f)
    {
      Polygon poly;
      for(std::size_t v : polygons_[f])
      {
        const std::size_t m = result_.mesh_vertex_of_file_vertex[v];
        if(poly.empty() || poly.back() != m) poly.push_back(m);
      }
      while(poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
      if(poly.size() < 3)
      {
        ++result_.repairs.collapsed_faces;
        continue;
      }
      for(std::size_t k = 0; k < poly.size(); ++k)
        for(std::size_t l = k + 1; l < poly.size(); ++l)
          if(poly[k] == poly[l])
            throw Input_error(at_ + ": face " + std::to_string(f) + " touches itself at vertex " +
                              file_vertex(poly[k]) + " (two of its corners are at the same position)");
      soup_.push_back(std::move(poly));
      polygon_file_face_.push_back(f);
    }
    if(soup_.empty())
      throw Input_error(at_ + " has no face of non-zero size (all faces collapse to points or segments)");
  }

  /// STL: the distinct corner positions are the file's vertices, in the order of their first
  /// occurrence (the order the merge gave the mesh vertices); the merge is one of corners.
  void number_stl_points()
  {
    if(format_ != "stl") return;
    result_.repairs.merged_stl_corners = result_.repairs.merged_vertices;
    result_.repairs.merged_vertices = 0;
    result_.file_vertices = mesh_points_.size();
    result_.file_vertex_of_mesh_vertex.resize(mesh_points_.size());
    std::iota(result_.file_vertex_of_mesh_vertex.begin(), result_.file_vertex_of_mesh_vertex.end(), std::size_t(0));
    result_.mesh_vertex_of_file_vertex = result_.file_vertex_of_mesh_vertex;
  }

  /// Vertices of no face are left out of the mesh (a repair): their file vertices get
  /// Input_mesh::no_mesh_vertex and keep their position for the outputs in file order.
  void leave_out_unreferenced_vertices()
  {
    const std::size_t none = Input_mesh::no_mesh_vertex;
    std::vector<std::size_t> kept_index(mesh_points_.size(), none);
    for(const Polygon& poly : soup_)
      for(std::size_t v : poly) kept_index[v] = 0;
    std::size_t kept = 0;
    for(std::size_t& k : kept_index)
      if(k != none) k = kept++;
    if(kept == mesh_points_.size()) return;
    for(std::size_t i = 0; i < result_.file_vertices; ++i)
    {
      std::size_t& m = result_.mesh_vertex_of_file_vertex[i];
      if(kept_index[m] == none)
      {
        result_.unreferenced_points.emplace_back(i, mesh_points_[m]);
        ++result_.repairs.unreferenced_vertices;
      }
      m = kept_index[m];
    }
    for(std::size_t m = 0; m < mesh_points_.size(); ++m)
      if(kept_index[m] != none)
      {
        mesh_points_[kept_index[m]] = mesh_points_[m];
        result_.file_vertex_of_mesh_vertex[kept_index[m]] = result_.file_vertex_of_mesh_vertex[m];
      }
    mesh_points_.resize(kept);
    result_.file_vertex_of_mesh_vertex.resize(kept);
    for(Polygon& poly : soup_)
      for(std::size_t& v : poly) v = kept_index[v];
  }

  /// The sides of all polygons as undirected edges, sorted by (a, b, polygon): bucketed by a
  /// (in polygon order), then each small bucket sorted by b; a sort of all the uses at once
  /// costs several times more.
  std::vector<Edge_use> sorted_edge_uses() const
  {
    std::vector<std::size_t> bucket_start(mesh_points_.size() + 1, 0);
    for(const Polygon& poly : soup_)
      for(std::size_t k = 0; k < poly.size(); ++k) ++bucket_start[std::min(poly[k], poly[(k + 1) % poly.size()]) + 1];
    for(std::size_t v = 0; v < mesh_points_.size(); ++v) bucket_start[v + 1] += bucket_start[v];
    std::vector<Edge_use> uses(bucket_start.back());
    {
      std::vector<std::size_t> fill(bucket_start.begin(), bucket_start.end() - 1);
      for(std::size_t f = 0; f < soup_.size(); ++f)
        for(std::size_t k = 0; k < soup_[f].size(); ++k)
        {
          const std::size_t a = soup_[f][k], b = soup_[f][(k + 1) % soup_[f].size()];
          uses[fill[std::min(a, b)]++] = {std::min(a, b), std::max(a, b), f, a < b};
        }
    }
    for(std::size_t v = 0; v < mesh_points_.size(); ++v)
      std::sort(uses.begin() + std::ptrdiff_t(bucket_start[v]), uses.begin() + std::ptrdiff_t(bucket_start[v + 1]),
                [](const Edge_use& x, const Edge_use& y) {
                  return std::tie(x.b, x.polygon) < std::tie(y.b, y.polygon);
                });
    return uses;
  }

  /// An edge belongs to at most two faces.
  void check_manifold_edges(const std::vector<Edge_use>& uses) const
  {
    for(std::size_t i = 0; i < uses.size();)
    {
      std::size_t j = i;
      while(j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
      if(j - i > 2)
        throw Input_error(at_ + ": edge (" + file_vertex(uses[i].a) + ", " + file_vertex(uses[i].b) +
                          ") is shared by " + std::to_string(j - i) +
                          " faces (non-manifold edge), the first of them face " +
                          std::to_string(polygon_file_face_[uses[i].polygon]));
      i = j;
    }
  }

  /// A vertex whose faces form several fans becomes one vertex per fan (a repair). The
  /// corners at v link its neighbours (previous and next corner vertex); one fan = one
  /// connected link. The fan of the first corner keeps v, each other fan gets a copy of it
  /// appended to the mesh vertices, standing for the same file vertex. The faces of an edge
  /// lie in one fan of each of its ends, so one pass over the vertices splits them all.
  /// Returns whether a vertex was split.
  bool split_non_manifold_vertices()
  {
    const std::size_t n = mesh_points_.size();
    // The links, compressed by vertex: the corners at v are link[link_start[v] .. link_start[v + 1]),
    // in the order of the polygons.
    std::vector<std::size_t> link_start(n + 1, 0);
    for(const Polygon& poly : soup_)
      for(std::size_t v : poly) ++link_start[v + 1];
    for(std::size_t v = 0; v < n; ++v) link_start[v + 1] += link_start[v];
    std::vector<std::pair<std::size_t, std::size_t>> link(link_start.back());
    {
      std::vector<std::size_t> fill(link_start.begin(), link_start.end() - 1);
      for(const Polygon& poly : soup_)
        for(std::size_t k = 0; k < poly.size(); ++k)
          link[fill[poly[k]]++] = {poly[(k + poly.size() - 1) % poly.size()], poly[(k + 1) % poly.size()]};
    }
    // The vertex of each corner at a split vertex, in the order of the polygons.
    std::unordered_map<std::size_t, std::vector<std::size_t>> vertex_of_corner;
    CGAL::Quasiisothermic_layout::internal::Union_find fans_of_vertex;
    std::vector<std::size_t> neighbours, vertex_of_fan;
    for(std::size_t v = 0; v < n; ++v)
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
        return int(std::lower_bound(neighbours.begin(), neighbours.end(), w) - neighbours.begin());
      };
      for(auto c = corners_begin; c != corners_end; ++c)
        if(fans_of_vertex.unite(local(c->first), local(c->second))) --fans;
      if(fans == 1) continue;
      vertex_of_fan.assign(neighbours.size(), Input_mesh::no_mesh_vertex);
      std::vector<std::size_t>& corner_vertices = vertex_of_corner[v];
      for(auto c = corners_begin; c != corners_end; ++c)
      {
        std::size_t& w = vertex_of_fan[std::size_t(fans_of_vertex.find(local(c->first)))];
        if(w == Input_mesh::no_mesh_vertex && c == corners_begin) w = v;
        if(w == Input_mesh::no_mesh_vertex)
        {
          w = mesh_points_.size();
          const Point_3 p = mesh_points_[v];
          mesh_points_.push_back(p);
          result_.file_vertex_of_mesh_vertex.push_back(result_.file_vertex_of_mesh_vertex[v]);
        }
        corner_vertices.push_back(w);
      }
      ++result_.repairs.split_non_manifold_vertices;
      result_.repairs.split_vertex_copies += fans - 1;
    }
    if(vertex_of_corner.empty()) return false;
    std::unordered_map<std::size_t, std::size_t> corners_seen;
    for(Polygon& poly : soup_)
      for(std::size_t& v : poly)
      {
        const auto split = vertex_of_corner.find(v);
        if(split != vertex_of_corner.end()) v = split->second[corners_seen[split->first]++];
      }
    return true;
  }

  /// Faces that run along an edge the same way as their neighbour are flipped into agreement
  /// (a repair), keeping the orientation of the majority.
  void orient_faces(const std::vector<Edge_use>& uses)
  {
    bool consistent = true;
    for(std::size_t i = 0; i + 1 < uses.size() && consistent; ++i)
      if(uses[i].a == uses[i + 1].a && uses[i].b == uses[i + 1].b && uses[i].forward == uses[i + 1].forward)
        consistent = false;
    if(consistent) return;
    std::vector<Polygon> original = soup_;
    const std::size_t point_count = mesh_points_.size();
    if(!CGAL::Polygon_mesh_processing::orient_polygon_soup(mesh_points_, soup_) || mesh_points_.size() != point_count)
      throw Input_error(at_ + ": the faces cannot be oriented consistently (the surface is non-orientable)");
    std::vector<char> flipped(soup_.size(), 0);
    for(std::size_t f = 0; f < soup_.size(); ++f) flipped[f] = soup_[f] != original[f];
    std::size_t count = std::size_t(std::count(flipped.begin(), flipped.end(), 1));
    if(2 * count > soup_.size())
    {
      for(Polygon& poly : soup_) std::reverse(poly.begin(), poly.end());
      count = soup_.size() - count;
    }
    result_.repairs.reoriented_faces = count;
  }

  /// The polygon mesh of the checked soup, with every vertex and face of it.
  void build_polygon_mesh()
  {
    if(!internal::build_mesh(mesh_points_, soup_, mesh_))
      throw Input_error(at_ + ": the faces do not form a manifold polygon mesh");
    if(mesh_.number_of_vertices() != mesh_points_.size() || mesh_.number_of_faces() != soup_.size())
      throw Input_error(at_ + ": could not build a polygon mesh from the faces");
  }

  /// A bounding box diagonal of at least the minimal extent, far from underflow.
  void check_extent() const
  {
    const auto box = CGAL::bbox_3(mesh_.points().begin(), mesh_.points().end());
    const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                      CGAL::square(box.zmax() - box.zmin()));
    if(!(diagonal >= limits_.min_extent))
    {
      std::ostringstream value;
      value << diagonal;
      throw Input_error(at_ + " is too small: its bounding box diagonal is " + value.str() +
                        " (at least 1e-100 needed)");
    }
  }

  /// Faces with more than three sides are triangulated (a repair), keeping every vertex.
  void triangulate_polygons()
  {
    for(auto f : faces(mesh_))
      if(mesh_.degree(f) > 3) ++result_.repairs.triangulated_polygons;
    result_.triangulated_faces = result_.repairs.triangulated_polygons;
    if(result_.repairs.triangulated_polygons > 0 && !CGAL::Polygon_mesh_processing::triangulate_faces(mesh_))
      throw Input_error(at_ + ": a polygon face could not be triangulated");
    // Where the triangulation falls back to filling the polygon as a hole it removes the face
    // and recycles its elements: nothing is left removed, but the mesh is marked as holding
    // garbage until it is collected (which keeps the vertex indices, no vertex being removed).
    if(mesh_.has_garbage())
    {
      if(mesh_.number_of_removed_vertices() != 0)
        throw Input_error(at_ + ": the triangulation of a polygon face removed a vertex");
      mesh_.collect_garbage();
    }
  }

  /// A zero-area triangle: collinear corners, decided exactly.
  bool is_degenerate(Mesh::Face_index f) const
  {
    auto h = mesh_.halfedge(f);
    return CGAL::collinear(mesh_.point(mesh_.source(h)), mesh_.point(mesh_.target(h)),
                           mesh_.point(mesh_.target(mesh_.next(h))));
  }

  /// The file vertices of the corners of `f`, from the smallest, for messages.
  std::string corner_list(Mesh::Face_index f) const
  {
    std::vector<std::size_t> corners;
    for(auto v : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_))
      corners.push_back(result_.file_vertex_of_mesh_vertex[std::size_t(v)]);
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    std::string s;
    for(std::size_t c : corners) s += (s.empty() ? "" : ", ") + std::to_string(c);
    return s;
  }

  /// Zero-area triangles are removed by CGAL's edge flips and boundary cuts (a repair) when
  /// that keeps every vertex and the topology; otherwise the first of them is named.
  void repair_degenerate_faces()
  {
    std::size_t degenerate = 0;
    Mesh::Face_index first_degenerate;
    for(auto f : faces(mesh_))
      if(is_degenerate(f) && degenerate++ == 0) first_degenerate = f;
    if(degenerate == 0) return;
    const std::string refusal = at_ + ": " + std::to_string(degenerate) + " zero-area triangle" +
                                (degenerate > 1 ? "s" : "") + ", the first with corners (" +
                                corner_list(first_degenerate) + ")";
    const std::size_t vertex_count = mesh_.number_of_vertices(), loops = count_boundary_loops(mesh_);
    const long long chi = euler_characteristic(mesh_);
    bool repaired = false;
    try
    {
      repaired = CGAL::Polygon_mesh_processing::remove_degenerate_faces(mesh_);
    }
    catch(const std::exception&)
    {
      repaired = false;
    }
    if(!repaired || !degenerate_repair_kept_topology(vertex_count, loops, chi))
      throw Input_error(refusal + "; it cannot be repaired without removing vertices");
    result_.repairs.repaired_degenerate_faces = degenerate;
  }

  /// Whether the removal of the zero-area triangles left every one of the `vertex_count`
  /// vertices, a valid triangle mesh with the `loops` boundary loops and the Euler
  /// characteristic `chi` it had, no vertex with two boundary passes and no zero-area
  /// triangle. Collects the garbage of the removal.
  bool degenerate_repair_kept_topology(std::size_t vertex_count, std::size_t loops, long long chi)
  {
    if(mesh_.number_of_removed_vertices() != 0 || mesh_.number_of_vertices() != vertex_count) return false;
    if(!mesh_.is_valid(false) || !CGAL::is_triangle_mesh(mesh_)) return false;
    mesh_.collect_garbage();
    if(count_boundary_loops(mesh_) != loops || euler_characteristic(mesh_) != chi) return false;
    for(auto v : mesh_.vertices())
    {
      if(mesh_.is_isolated(v)) return false;
      std::size_t border_out = 0;
      for(auto h : CGAL::halfedges_around_source(v, mesh_)) border_out += mesh_.is_border(h) ? 1 : 0;
      if(border_out > 1) return false;
    }
    for(auto f : faces(mesh_))
      if(is_degenerate(f)) return false;
    return true;
  }

  const std::string& content_;
  const std::string& format_;
  const std::string& name_;
  const std::string at_; // the quoted name that starts the messages
  const Input_limits& limits_;
  Input_mesh& result_;
  Mesh& mesh_; // result_.mesh
  std::vector<Point_3> points_;      // the file's vertices
  std::vector<Polygon> polygons_;    // the file's faces
  std::vector<Point_3> mesh_points_; // one per class of exact duplicates
  std::vector<Polygon> soup_;        // the faces on mesh_points_, those that collapsed dropped
  std::vector<std::size_t> polygon_file_face_; // file face of each polygon of soup_
};

} // namespace internal


/// Parses and checks a mesh given as the content of a file; `name` is used in messages,
/// `format` is "off", "obj", "ply" or "stl". Throws Input_error when qiso cannot take it.
inline Input_mesh parse_input_mesh(const std::string& content, const std::string& format, const std::string& name,
                                   const Input_limits& limits = Input_limits())
{
  Input_mesh result;
  internal::Input_mesh_parser(content, format, name, limits, result).run();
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
  if(format != "off" && format != "obj" && format != "ply" && format != "stl")
    throw Input_error("'" + path + "': unsupported format '" + (format.empty() ? std::string("(no extension)") : "." + format) +
                      "' (qiso reads .off, .obj, .ply and .stl)");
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
