// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Text output of the large files (curvature.ply, layout.obj, quads.obj, ...): numbers as the
// shortest text that reads back as the same double (std::to_chars), written in blocks. A
// stream's own formatting with 17 digits costs several times more and writes longer files.

#ifndef QISO_TEXT_OUTPUT_H
#define QISO_TEXT_OUTPUT_H

#include "input_mesh.h"

#include <charconv>
#include <cstddef>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace qiso {

/// Formats into a block and writes it to the stream whenever it is nearly full, and at the
/// end. Arithmetic values go in as numbers, characters and strings as they are.
class Text_writer
{
public:
  explicit Text_writer(std::ostream& os) : os_(os) { block_.reserve(block_size + max_item); }
  Text_writer(const Text_writer&) = delete;
  Text_writer& operator=(const Text_writer&) = delete;
  ~Text_writer() { flush(); }

  template <class Number, std::enable_if_t<std::is_arithmetic_v<Number> && !std::is_same_v<Number, char> &&
                                             !std::is_same_v<Number, bool>, int> = 0>
  Text_writer& operator<<(Number x)
  {
    char number[max_item];
    const std::to_chars_result r = std::to_chars(number, number + max_item, x);
    block_.append(number, r.ptr);
    return spill();
  }
  Text_writer& operator<<(char c)
  {
    block_ += c;
    return spill();
  }
  Text_writer& operator<<(const char* text)
  {
    block_ += text;
    return spill();
  }
  Text_writer& operator<<(const std::string& text)
  {
    block_ += text;
    return spill();
  }

  /// Writes what is in the block.
  void flush()
  {
    if(!block_.empty()) os_.write(block_.data(), std::streamsize(block_.size()));
    block_.clear();
  }

private:
  static constexpr std::size_t block_size = std::size_t(1) << 16;
  static constexpr std::size_t max_item = 32; // the longest double is 24 characters

  Text_writer& spill()
  {
    if(block_.size() >= block_size) flush();
    return *this;
  }

  std::ostream& os_;
  std::string block_;
};

/// A polygon mesh as OBJ: a comment line, the vertices, then the faces (1-based, in the
/// mesh's orientation). Removed elements are skipped.
inline void write_polygon_mesh_obj(std::ostream& os, const Mesh& mesh, const std::string& comment)
{
  Text_writer out(os);
  out << "# " << comment << '\n';
  std::vector<std::size_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices());
  std::size_t next = 1;
  for(Mesh::Vertex_index v : mesh.vertices())
  {
    const Point_3& p = mesh.point(v);
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    index[std::size_t(v)] = next++;
  }
  for(Mesh::Face_index f : mesh.faces())
  {
    out << 'f';
    for(Mesh::Vertex_index v : vertices_around_face(mesh.halfedge(f), mesh)) out << ' ' << index[std::size_t(v)];
    out << '\n';
  }
}

} // namespace qiso

#endif // QISO_TEXT_OUTPUT_H
