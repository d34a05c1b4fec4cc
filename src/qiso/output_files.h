// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// All-or-nothing output: files are written into a hidden staging directory next to the
// output directory and moved into place only when the whole run succeeded. A run that
// fails leaves no file of its own behind.

#ifndef QISO_OUTPUT_FILES_H
#define QISO_OUTPUT_FILES_H

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace qiso {

/// Every file name qiso may write; on success, those of an earlier run that this run did
/// not write are removed, so that OUTDIR never mixes two runs.
inline const std::vector<std::string>& known_output_files()
{
  static const std::vector<std::string> names = {
    "report.json", "curvature.ply", "cones.txt", "layout.obj", "quads.obj", "s_isothermic.obj",
    "incircles.csv", "layout.svg", "modulus.svg", "s_isothermic.svg", "convergence.svg"};
  return names;
}

class Output_files
{
public:
  explicit Output_files(std::filesystem::path directory) : directory_(std::move(directory))
  {
    namespace fs = std::filesystem;
    fs::path absolute = fs::absolute(directory_).lexically_normal();
    if(absolute.filename().empty()) absolute = absolute.parent_path();
    staging_ = absolute.parent_path() /
               ("." + absolute.filename().string() + ".qiso-staging-" + std::to_string(::getpid()));
  }
  Output_files(const Output_files&) = delete;
  Output_files& operator=(const Output_files&) = delete;
  ~Output_files() { discard(); }

  const std::filesystem::path& directory() const { return directory_; }

  /// Writes one file through `writer` into the staging area; throws when it fails.
  void write(const std::string& name, const std::function<void(std::ostream&)>& writer)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(staging_, ec);
    if(ec) throw std::runtime_error("cannot create output directory next to '" + directory_.string() + "': " + ec.message());
    const fs::path path = staging_ / name;
    {
      std::ofstream out(path, std::ios::binary);
      if(!out) throw std::runtime_error("cannot write '" + (directory_ / name).string() + "'");
      writer(out);
      out.flush();
      if(!out) throw std::runtime_error("writing '" + (directory_ / name).string() + "' failed");
    }
    staged_.insert(name);
  }

  /// Moves every staged file into the output directory.
  void commit()
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(directory_, ec);
    if(ec) throw std::runtime_error("cannot create output directory '" + directory_.string() + "': " + ec.message());
    for(const std::string& name : staged_)
    {
      fs::rename(staging_ / name, directory_ / name, ec);
      if(ec) throw std::runtime_error("cannot move '" + name + "' into '" + directory_.string() + "': " + ec.message());
    }
    for(const std::string& name : known_output_files())
      if(!staged_.count(name)) fs::remove(directory_ / name, ec);
    discard();
  }

  /// Removes the staging area and everything in it.
  void discard() noexcept
  {
    std::error_code ec;
    std::filesystem::remove_all(staging_, ec);
    staged_.clear();
  }

private:
  std::filesystem::path directory_, staging_;
  std::set<std::string> staged_;
};

} // namespace qiso

#endif // QISO_OUTPUT_FILES_H
