// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The qiso command line on bad, repairable and hard inputs. Every bad input must give a
// one-line "qiso: error: ..." on stderr naming what was found, exit code 1, no output
// file and no staging directory, within a time limit. Repairable inputs must run, and
// the results must not depend on the repair (duplicates, orientation, polygons, file
// format) nor on the scale of the coordinates. Interrupted and failing runs must leave
// nothing behind. The stages of the pipeline that this build has are run; the checks of
// their outputs apply to the stages that ran (report.json lists them).

#include "../../src/qiso/output_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define QISO_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QISO_TEST_UNDER_ASAN 1
#endif
#endif

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------
// Meshes as text.

struct Soup
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<long long>> faces;
};

// A triangulated (n+1) x (n+1) grid over [-1,1]^2 on the saddle-and-bowl height field
// z = (x^2 - y^2)/4 + x y / 8 + x^2 / 16. With n a power of two every coordinate is a dyadic
// rational, so midpoints are exact and collinearity is exact. Diagonals alternate.
Soup grid(int n, double scale = 1.0)
{
  Soup s;
  for(int j = 0; j <= n; ++j)
    for(int i = 0; i <= n; ++i)
    {
      const double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
      s.points.push_back({scale * x, scale * y, scale * ((x * x - y * y) / 4 + x * y / 8 + x * x / 16)});
    }
  auto id = [n](int i, int j) { return (long long)j * (n + 1) + i; };
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      const long long a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if((i + j) % 2 == 0)
      {
        s.faces.push_back({a, b, c});
        s.faces.push_back({a, c, d});
      }
      else
      {
        s.faces.push_back({a, b, d});
        s.faces.push_back({b, c, d});
      }
    }
  return s;
}

// A torus of n x n quads, each split in two, around the z axis; without the quad (0, 0)
// when `holed`: one boundary loop.
Soup torus(int n, bool holed)
{
  Soup s;
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      s.points.push_back({(2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      if(holed && i == 0 && j == 0) continue;
      const long long a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % n) * n + (i + 1) % n,
                      d = ((j + 1) % n) * n + i;
      s.faces.push_back({a, b, c});
      s.faces.push_back({a, c, d});
    }
  return s;
}

// Adds `part`, moved by `dx` along x, to `s`: another connected component.
void add_component(Soup& s, const Soup& part, double dx)
{
  const long long offset = (long long)s.points.size();
  for(auto p : part.points)
  {
    p[0] += dx;
    s.points.push_back(p);
  }
  for(auto f : part.faces)
  {
    for(auto& v : f) v += offset;
    s.faces.push_back(f);
  }
}

// The same grid as quads.
Soup quad_grid(int n)
{
  Soup s = grid(n);
  s.faces.clear();
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
      s.faces.push_back({j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i});
  return s;
}

std::string number(double v)
{
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string to_off(const Soup& s)
{
  std::ostringstream os;
  os << "OFF\n" << s.points.size() << ' ' << s.faces.size() << " 0\n";
  for(const auto& p : s.points) os << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
  for(const auto& f : s.faces)
  {
    os << f.size();
    for(long long v : f) os << ' ' << v;
    os << '\n';
  }
  return os.str();
}

std::string to_obj(const Soup& s)
{
  std::ostringstream os;
  os << "# qiso test mesh\n";
  for(const auto& p : s.points) os << "v " << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
  for(const auto& f : s.faces)
  {
    os << 'f';
    for(long long v : f) os << ' ' << v + 1;
    os << '\n';
  }
  return os.str();
}

std::string ply_header(const Soup& s, const std::string& format, const std::string& coordinate,
                       const std::string& list)
{
  std::ostringstream os;
  os << "ply\nformat " << format << " 1.0\ncomment qiso test mesh\nelement vertex " << s.points.size()
     << "\nproperty " << coordinate << " x\nproperty " << coordinate << " y\nproperty " << coordinate
     << " z\nelement face " << s.faces.size() << "\nproperty list " << list << " vertex_indices\nend_header\n";
  return os.str();
}

std::string to_ply_ascii(const Soup& s)
{
  std::ostringstream os;
  os << ply_header(s, "ascii", "double", "uchar int");
  for(const auto& p : s.points) os << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
  for(const auto& f : s.faces)
  {
    os << f.size();
    for(long long v : f) os << ' ' << v;
    os << '\n';
  }
  return os.str();
}

template <class T>
void append_binary(std::string& out, T value)
{
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Little-endian binary PLY with double coordinates and "list uchar int" faces.
std::string to_ply_binary(const Soup& s)
{
  std::string out = ply_header(s, "binary_little_endian", "double", "uchar int");
  for(const auto& p : s.points)
    for(double c : p) append_binary(out, c);
  for(const auto& f : s.faces)
  {
    append_binary(out, std::uint8_t(f.size()));
    for(long long v : f) append_binary(out, std::int32_t(v));
  }
  return out;
}

// ASCII STL: one facet per face (triangles only), each with its own three corners.
std::string to_stl_ascii(const Soup& s)
{
  std::ostringstream os;
  os << "solid qiso test mesh\n";
  for(const auto& f : s.faces)
  {
    os << "  facet normal 0 0 1\n    outer loop\n";
    for(long long v : f)
    {
      const auto& p = s.points[std::size_t(v)];
      os << "      vertex " << number(p[0]) << ' ' << number(p[1]) << ' ' << number(p[2]) << '\n';
    }
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid qiso test mesh\n";
  return os.str();
}

// Binary STL with float32 corners; `header` fills the 80-byte header.
std::string to_stl_binary(const Soup& s, const std::string& header = "binary STL written by test_cli")
{
  std::string out = header.substr(0, 80);
  out.resize(80, '\0');
  append_binary(out, std::uint32_t(s.faces.size()));
  for(const auto& f : s.faces)
  {
    for(int k = 0; k < 3; ++k) append_binary(out, 0.0f);
    for(long long v : f)
      for(double c : s.points[std::size_t(v)]) append_binary(out, float(c));
    append_binary(out, std::uint16_t(0));
  }
  return out;
}

// The file vertices of an STL file of `s`: its points in the order of their first use by a face.
std::vector<std::size_t> first_occurrence_order(const Soup& s)
{
  std::vector<std::size_t> order;
  std::vector<char> seen(s.points.size(), 0);
  for(const auto& f : s.faces)
    for(long long v : f)
      if(!seen[std::size_t(v)])
      {
        seen[std::size_t(v)] = 1;
        order.push_back(std::size_t(v));
      }
  return order;
}

// ---------------------------------------------------------------------------------------
// Running qiso.

struct Run_result
{
  int exit_code = -1;   // when it exited
  int signal = 0;       // when a signal ended it
  bool timed_out = false;
  double seconds = 0;
  std::string out, err;
};

std::string slurp(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void spit(const fs::path& path, const std::string& content)
{
  std::ofstream out(path, std::ios::binary);
  out << content;
  ASSERT_TRUE(out.good()) << path;
}

// Runs qiso with `args`; `on_started` (optional) is called in the parent with the pid.
Run_result run_qiso(const std::vector<std::string>& args, const fs::path& work, double timeout_seconds = 120,
             const std::function<void(pid_t)>& on_started = {})
{
  static int counter = 0;
  const fs::path out_file = work / (".stdout" + std::to_string(counter));
  const fs::path err_file = work / (".stderr" + std::to_string(counter++));
  std::vector<std::string> argv_storage{QISO_EXECUTABLE};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for(auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if(pid == 0)
  {
    const int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::dup2(in, 0);
    if(::chdir(work.c_str()) != 0) ::_exit(126);
#ifndef QISO_TEST_UNDER_ASAN
    // No allocation from an absurd count: the address space is bounded, so one would
    // show as an out-of-memory failure instead of passing unnoticed.
    rlimit limit{rlim_t(8) << 30, rlim_t(8) << 30};
    ::setrlimit(RLIMIT_AS, &limit);
#endif
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Run_result r;
  if(pid < 0)
  {
    r.err = "fork failed";
    return r;
  }
  if(on_started) on_started(pid);
  int status = 0;
  for(;;)
  {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if(w == pid) break;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if(r.seconds > timeout_seconds)
    {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if(WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if(WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return r;
}

// Hidden entries that qiso left in `dir` (staging directories), except the test's own.
std::vector<std::string> leftovers(const fs::path& dir)
{
  std::vector<std::string> found;
  for(const auto& entry : fs::directory_iterator(dir))
  {
    const std::string name = entry.path().filename().string();
    if(name.find("qiso-staging") != std::string::npos) found.push_back(name);
  }
  return found;
}

class Cli : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/qiso-test-cli-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir = pattern;
  }
  void TearDown() override
  {
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir, ec);
  }

  fs::path file(const std::string& name, const std::string& content)
  {
    const fs::path p = dir / name;
    spit(p, content);
    return p;
  }

  // Runs qiso on `input` and expects a clean refusal whose message contains every
  // string of `expected`.
  void expect_refused(const fs::path& input, const std::vector<std::string>& expected,
                      const std::vector<std::string>& extra_args = {})
  {
    SCOPED_TRACE("input " + input.filename().string());
    const fs::path out = dir / "out";
    std::vector<std::string> args{input.string(), "-o", out.string(), "--quiet"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    const Run_result r = run_qiso(args, dir, 60);
    EXPECT_FALSE(r.timed_out) << "qiso hung";
    EXPECT_LT(r.seconds, 30.0);
    EXPECT_EQ(r.signal, 0) << "qiso was killed by signal " << r.signal << "; stderr: " << r.err;
    EXPECT_EQ(r.exit_code, 1) << "stderr: " << r.err;
    EXPECT_EQ(r.out, "");
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.back(), '\n');
    EXPECT_EQ(r.err.rfind("qiso: error: ", 0), 0u) << r.err;
    EXPECT_LT(r.err.size(), 400u) << r.err;
    for(const std::string& s : expected) EXPECT_NE(r.err.find(s), std::string::npos) << "'" << s << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output directory created by a failed run";
    EXPECT_TRUE(leftovers(dir).empty()) << "staging directory left behind";
    last_error = r.err;
    std::cout << "  " << input.filename().string() << " -> " << r.err.substr(0, r.err.find('\n')) << '\n';
  }

  // "--stage curvature": the repair tests compare its output.
  static std::vector<std::string> curvature_only() { return {"--stage", "curvature"}; }

  // Runs qiso on `input` into `out_name` and expects success.
  Run_result expect_accepted(const fs::path& input, const std::string& out_name, const std::vector<std::string>& extra = {})
  {
    SCOPED_TRACE("input " + input.filename().string());
    std::vector<std::string> args{input.string(), "-o", (dir / out_name).string(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    Run_result r = run_qiso(args, dir, 600);
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.exit_code, 0) << "stderr: " << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(fs::exists(dir / out_name / "report.json"));
    EXPECT_TRUE(leftovers(dir).empty());
    return r;
  }

  fs::path dir;
  std::string last_error;
};

// The integer after "key": in report.json's text (the first occurrence).
long long report_integer(const std::string& report, const std::string& key)
{
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9]+)");
  std::smatch m;
  if(!std::regex_search(report, m, re)) return -1;
  return std::stoll(m[1]);
}

bool stage_ran(const std::string& report, const std::string& stage)
{
  const std::regex re("\"stages_run\"\\s*:\\s*\\[[^\\]]*\"" + stage + "\"");
  return std::regex_search(report, re);
}

// curvature.ply as rows of numbers (x y z kmax kmin dmax_x dmax_y dmax_z).
std::vector<std::vector<double>> read_curvature_ply(const fs::path& path)
{
  std::ifstream in(path);
  std::string line;
  std::size_t count = 0;
  while(std::getline(in, line) && line.rfind("end_header", 0) != 0)
  {
    std::istringstream ss(line);
    std::string word, element;
    ss >> word;
    if(word == "element")
    {
      ss >> element;
      if(element == "vertex") ss >> count;
    }
  }
  std::vector<std::vector<double>> rows;
  for(std::size_t i = 0; i < count && std::getline(in, line); ++i)
  {
    std::istringstream ss(line);
    std::vector<double> row;
    double v;
    while(ss >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

// ---------------------------------------------------------------------------------------
// Bad input: every kind is refused with its reason.

TEST_F(Cli, EmptyAndBlankFiles)
{
  for(const char* name : {"empty.off", "empty.obj", "empty.ply"}) expect_refused(file(name, ""), {"is empty"});
  expect_refused(file("blank.off", " \n\t\n"), {"white space"});
}

TEST_F(Cli, Garbage)
{
  expect_refused(file("garbage.off", "hello world\nthis is not a mesh\n"), {"not an OFF file"});
  expect_refused(file("garbage.obj", "hello world\nthis is not a mesh\n"), {"line 1", "unknown OBJ statement 'hello'"});
  expect_refused(file("garbage.ply", "hello world\n"), {"not a PLY file"});
  std::string noise;
  std::mt19937 rng(7);
  for(int i = 0; i < 4096; ++i) noise += char(rng() & 0xff);
  expect_refused(file("noise.off", noise), {});
  expect_refused(file("noise.obj", noise), {});
  expect_refused(file("noise.ply", noise), {});
  expect_refused(file("binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                                    "property float y\nproperty float z\nelement face 1\n"
                                    "property list uchar int vertex_indices\nend_header\n" + noise.substr(0, 40)),
                 {});
}

TEST_F(Cli, TruncatedFiles)
{
  const Soup s = grid(4);
  const std::string off = to_off(s), obj = to_obj(s), ply = to_ply_ascii(s), bin = to_ply_binary(s);
  expect_refused(file("header_only.off", "OFF\n"), {"OFF"});
  expect_refused(file("cut_vertices.off", off.substr(0, off.size() / 4)), {"truncated", "vertices"});
  expect_refused(file("cut_faces.off", off.substr(0, off.size() - 30)), {"truncated", "faces"});
  // An OBJ cut inside a face line leaves a face with too few vertices, or inside a vertex line.
  expect_refused(file("cut_face.obj", obj.substr(0, obj.rfind(' '))), {"face"});
  const std::size_t first_f = obj.find("\nf ");
  expect_refused(file("cut_vertex.obj", obj.substr(0, obj.find(' ', obj.rfind("\nv ", first_f) + 3) + 1)), {});
  expect_refused(file("cut.ply", ply.substr(0, ply.size() - 20)), {"truncated"});
  expect_refused(file("cut_header.ply", ply.substr(0, ply.find("end_header"))), {"end_header"});
  expect_refused(file("cut_binary.ply", bin.substr(0, bin.size() - 7)), {"truncated"});
}

TEST_F(Cli, NonFiniteAndHugeCoordinates)
{
  Soup s = grid(4);
  std::string off = to_off(s);
  off.replace(off.find("-1 -1"), 5, "1e999 -1"); // beyond double: CGAL's reader cannot read it
  expect_refused(file("inf.off", off), {"vertex 0", "1e999"});

  Soup n = grid(4);
  n.points[7][1] = std::nan("");
  expect_refused(file("nan.ply", to_ply_binary(n)), {"vertex 7", "non-finite"});
  n.points[7][1] = INFINITY;
  expect_refused(file("inf.ply", to_ply_binary(n)), {"vertex 7", "non-finite"});

  std::string ply = to_ply_ascii(grid(4));
  ply.replace(ply.find("end_header\n") + 11, 2, "nan");
  expect_refused(file("nan_ascii.ply", ply), {"vertex 0", "not a number"});
  expect_refused(file("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), {"line 1", "vertex 0", "finite"});
  expect_refused(file("inf.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), {"line 1", "vertex 0", "finite"});

  Soup h = grid(4);
  h.points[3][2] = 1e200;
  expect_refused(file("huge.off", to_off(h)), {"vertex 3", "magnitude"});
}

TEST_F(Cli, BadIndices)
{
  Soup s = grid(4);
  s.faces[5][1] = 25; // 25 vertices: 0..24
  expect_refused(file("out_of_range.off", to_off(s)), {"face 5", "vertex 25"});
  expect_refused(file("out_of_range.obj", to_obj(s)), {"face 5", "vertex 25"});
  expect_refused(file("out_of_range.ply", to_ply_ascii(s)), {"face 5", "vertex 25"});
  expect_refused(file("out_of_range_bin.ply", to_ply_binary(s)), {"face 5", "vertex 25"});
  s.faces[5][1] = -1;
  expect_refused(file("negative.off", to_off(s)), {"face 5", "vertex -1"});
  expect_refused(file("negative.ply", to_ply_binary(s)), {"face 5"});
  std::string obj = to_obj(grid(4));
  obj += "f 1 2 -400\n"; // a relative index before the first vertex
  expect_refused(file("negative.obj", obj), {"line 59", "relative index -400"});
  obj = to_obj(grid(4)) + "f 1 2 0\n";
  expect_refused(file("zero.obj", obj), {"line 59", "vertex index 0"});
  obj = to_obj(grid(4)) + "f 1 2 x\n";
  expect_refused(file("letter.obj", obj), {"line 59", "'x' is not a vertex index"});
  obj = to_obj(grid(4)) + "f 1 2 99999999999\n";
  expect_refused(file("overflow.obj", obj), {"line 59", "'99999999999' is not a vertex index"});
  obj = to_obj(grid(4)) + "f 1\t2\t3\n";
  expect_refused(file("tabs.obj", obj), {"face 32 has 3 indices", "read 1"});
  expect_refused(file("polyline.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"), {"line 3", "polylines"});
  s.faces[5][1] = 3;
  s.faces[5][2] = 3;
  expect_refused(file("twice.off", to_off(s)), {"face 5", "uses vertex 3 twice"});
  expect_refused(file("fraction.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"), {"face 0", "vertex 1.5"});
  expect_refused(file("two_sides.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), {"face 0", "2 vertices"});
  expect_refused(file("two_sides.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), {"face 0", "2 vertices"});
}

TEST_F(Cli, HugeCounts)
{
  // Header counts that the file cannot hold: no allocation for them.
  expect_refused(file("huge_header.off", "OFF\n2000000000 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 {"announces 2000000000", "OFF header"});
  expect_refused(file("huge_faces.off", "OFF\n3 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), {"announces"});
  // A negative edge count on the next line, which CGAL's header parser doubles in int
  // arithmetic (found by the fuzzer).
  expect_refused(file("negative_edges.off", std::string("\0OFF\n16 18 \n-01333333334 -1000000.0 -1805x 165\n", 47)),
                 {"negative count", "OFF header"});
  expect_refused(file("negative_faces.off", "OFF\n3 -1 0\n0 0 0\n1 0 0\n0 1 0\n"), {"negative count"});
  expect_refused(file("huge_header.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                                         "property float y\nproperty float z\nelement face 1\n"
                                         "property list uchar int vertex_indices\nend_header\n0 0 0\n"),
                 {"announces 4000000000 vertex"});
  expect_refused(file("negative_header.ply", "ply\nformat ascii 1.0\nelement vertex -3\nproperty float x\n"
                                             "end_header\n"),
                 {"element"});
  // A face announcing an absurd number of vertices (CGAL's OFF reader resizes the polygon
  // to it before reading), in OFF, ASCII PLY and binary PLY.
  expect_refused(file("huge_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
                 {"face 0", "announces 1000000000 vertices"});
  expect_refused(file("huge_face_float.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1e300 0 1 2\n"), {"face 0"});
  expect_refused(file("huge_face.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uint int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"),
                 {"face 0", "list length"});
  // A length beyond its type (uchar) would be read modulo 256 by CGAL and misalign the rest.
  expect_refused(file("wrapped_face.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                          "end_header\n0 0 0\n1 0 0\n0 1 0\n259 0 1 2\n"),
                 {"face 0", "invalid list length '259'"});
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  for(float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append_binary(bin, c);
  append_binary(bin, std::uint32_t(0xffffffffu));
  for(std::int32_t i : {0, 1, 2}) append_binary(bin, i);
  expect_refused(file("huge_face_bin.ply", bin), {"face 0", "list length 4294967295", "truncated or corrupt"});
  std::string neg = bin;
  neg.replace(neg.find("list uint int"), 13, "list int int ");
  expect_refused(file("negative_face_bin.ply", neg), {"face 0", "list length -1"});
}

TEST_F(Cli, MalformedPlyHeaders)
{
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  expect_refused(file("property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\nend_header\n" + body),
                 {"property line before any element"});
  expect_refused(file("unknown_type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty int64 x\nproperty float y\n"
                                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                          "end_header\n" + body),
                 {"unsupported PLY property type 'int64'"});
  expect_refused(file("no_z.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + body),
                 {"'z'"});
  expect_refused(file("no_faces.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n"),
                 {"no face element"});
  expect_refused(file("bad_format.ply", "ply\nformat utf8 1.0\nend_header\n"), {"unknown PLY format"});
  expect_refused(file("binary.off", std::string("OFF BINARY\n\0\0\0\3\0\0\0\1\0\0\0\0", 23)), {"binary OFF"});
}

TEST_F(Cli, UnsupportedPaths)
{
  expect_refused(file("mesh.stp", "solid x\nendsolid x\n"), {"unsupported format '.stp'", ".stl"});
  expect_refused(file("mesh", to_off(grid(2))), {"no extension"});
  fs::create_directory(dir / "folder.off");
  expect_refused(dir / "folder.off", {"is a directory"});
  expect_refused(dir / "missing.off", {"no such file"});
  fs::create_symlink(dir / "nowhere.off", dir / "dangling.off");
  expect_refused(dir / "dangling.off", {"no such file"});
  ASSERT_EQ(::mkfifo((dir / "pipe.off").c_str(), 0644), 0);
  expect_refused(dir / "pipe.off", {"not a regular file"});
  fs::remove(dir / "pipe.off");
}

TEST_F(Cli, UnreadableFile)
{
  const fs::path p = file("locked.off", to_off(grid(4)));
  fs::permissions(p, fs::perms::none);
  std::ifstream probe(p);
  if(probe.good())
  {
    // Running as root: permissions do not lock the file. A file inside a directory that
    // cannot be searched is unreadable for root too only on some file systems, so the
    // check falls back to a path through a regular file, which no one can read.
    probe.close();
    fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
    expect_refused(p / "mesh.off", {"mesh.off"});
  }
  else
    expect_refused(p, {"cannot open", "locked.off"});
}

TEST_F(Cli, ClosedSurface)
{
  // An ellipsoid: the icosahedron subdivided three times, on the unit sphere, stretched.
  Soup s;
  const double g = (1 + std::sqrt(5.0)) / 2;
  for(const auto& p : std::vector<std::array<double, 3>>{{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}})
    s.points.push_back(p);
  s.faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
             {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for(int level = 0; level < 3; ++level)
  {
    std::map<std::pair<long long, long long>, long long> midpoint;
    auto middle = [&](long long a, long long b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoint.find(key);
      if(found != midpoint.end()) return found->second;
      std::array<double, 3> m;
      for(int k = 0; k < 3; ++k) m[k] = 0.5 * (s.points[std::size_t(a)][k] + s.points[std::size_t(b)][k]);
      s.points.push_back(m);
      return midpoint[key] = (long long)s.points.size() - 1;
    };
    std::vector<std::vector<long long>> finer;
    for(const auto& f : s.faces)
    {
      const long long ab = middle(f[0], f[1]), bc = middle(f[1], f[2]), ca = middle(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {ab, f[1], bc}, {ca, bc, f[2]}, {ab, bc, ca}});
    }
    s.faces = finer;
  }
  for(auto& p : s.points)
  {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    p = {1.5 * p[0] / r, 1.2 * p[1] / r, 0.8 * p[2] / r};
  }
  expect_accepted(file("ellipsoid.off", to_off(s)), "ellipsoid");
  const std::string report = slurp(dir / "ellipsoid" / "report.json");
  EXPECT_EQ(report_integer(report, "boundary_loops"), 0);
  EXPECT_EQ(report_integer(report, "genus"), 0);
  EXPECT_EQ(report_integer(report, "required_cone_curvature_over_pi"), 4) << "four +pi cones on a closed surface";
}

TEST_F(Cli, NonManifoldEdge)
{
  Soup s = grid(4);
  // A fin: a third triangle on the interior edge (6, 12) of the grid.
  s.points.push_back({-0.5, -0.5, 2.0});
  s.faces.push_back({6, 12, 25});
  expect_refused(file("fin.off", to_off(s)), {"edge (6, 12)", "3 faces", "non-manifold edge"});
}

TEST_F(Cli, NonManifoldVertex)
{
  // Two triangles of a bow-tie meet at vertex 2 only, inside a larger disk elsewhere.
  const std::string bowtie = "OFF\n5 2 0\n0 0 0\n1 0 0\n0.5 0.5 0\n0 1 0\n1 1 0\n3 0 1 2\n3 2 4 3\n";
  // Split into one vertex per fan, the bow-tie falls apart into two triangles (vertices of
  // no face aside), each too small to be laid out: refused by its number.
  expect_refused(file("bowtie.off", bowtie), {"component 1 of 2 (1 face)", "too few"});
  Soup s = grid(4);
  // Glue a triangle to the corner vertex 24 of the grid by that vertex only.
  s.points.push_back({2, 2, 0});
  s.points.push_back({2, 1.5, 0});
  s.faces.push_back({24, 26, 25});
  expect_refused(file("corner_bowtie.obj", to_obj(s)), {"component 2 of 2 (1 face)", "too few"});
}

TEST_F(Cli, TwoComponents)
{
  // Two saddle grids apart, the second at half the size: each laid out on its own, the
  // outputs hold both.
  Soup s = grid(8);
  add_component(s, grid(8, 0.5), 3);
  expect_accepted(file("two.off", to_off(s)), "two");
  const fs::path out = dir / "two";
  const std::string report = slurp(out / "report.json");
  EXPECT_EQ(report_integer(report, "components"), 2);
  // components[]: one object per component, with its vertices and triangles.
  const std::regex component("\"vertices\": ([0-9]+),\\s*\"triangles\": ([0-9]+)");
  std::vector<std::pair<long long, long long>> sizes;
  for(std::sregex_iterator it(report.begin(), report.end(), component), end; it != end; ++it)
    sizes.emplace_back(std::stoll((*it)[1]), std::stoll((*it)[2]));
  ASSERT_EQ(sizes.size(), 2u) << report;
  EXPECT_EQ(sizes[0], std::make_pair(81LL, 128LL));
  EXPECT_EQ(sizes[1], std::make_pair(81LL, 128LL));
  const auto rows = read_curvature_ply(out / "curvature.ply");
  ASSERT_EQ(rows.size(), s.points.size()) << "one row per input vertex";
  for(std::size_t i = 0; i < rows.size(); ++i)
    for(int k = 0; k < 3; ++k) EXPECT_EQ(rows[i][std::size_t(k)], s.points[i][std::size_t(k)]) << "vertex " << i;
  if(stage_ran(report, "layout"))
  {
    std::istringstream obj(slurp(out / "layout.obj"));
    std::size_t v = 0, f = 0;
    for(std::string line; std::getline(obj, line);)
    {
      v += line.rfind("v ", 0) == 0;
      f += line.rfind("f ", 0) == 0;
    }
    EXPECT_GE(v, s.points.size());
    EXPECT_GE(f, s.faces.size());
  }
  if(stage_ran(report, "remesh"))
  {
    // The quad mesh has faces on both grids: x in [-1, 1] and in [2.5, 3.5].
    std::istringstream obj(slurp(out / "quads.obj"));
    std::size_t left = 0, right = 0, faces = 0;
    for(std::string line; std::getline(obj, line);)
    {
      if(line.rfind("f ", 0) == 0) ++faces;
      if(line.rfind("v ", 0) != 0) continue;
      const double x = std::stod(line.substr(2));
      (x < 1.5 ? left : right) += 1;
    }
    EXPECT_GT(left, 0u);
    EXPECT_GT(right, 0u);
    EXPECT_EQ((long long)faces, report_integer(report, "faces")) << "remesh.faces: the sum over the components";
  }
}

TEST_F(Cli, ComponentOfGenusOne)
{
  Soup s = grid(8);
  add_component(s, torus(24, false), 10);
  // Up to the quad mesh: the S-isothermic optimisation of this coarse torus's 8 cones warns.
  expect_accepted(file("grid_and_torus.off", to_off(s)), "grid_and_torus", {"--stage", "remesh"});
  const std::string report = slurp(dir / "grid_and_torus" / "report.json");
  EXPECT_EQ(report_integer(report, "genus"), 1) << "summed over the components";
}

TEST_F(Cli, Annulus)
{
  // An 8 x 8 grid without one inner quad: two boundary loops.
  Soup s = grid(8);
  Soup holed = s;
  holed.faces.clear();
  for(std::size_t f = 0; f < s.faces.size(); ++f)
  {
    const std::size_t quad = f / 2, i = quad % 8, j = quad / 8;
    if(i == 3 && j == 4) continue;
    holed.faces.push_back(s.faces[f]);
  }
  expect_accepted(file("annulus.ply", to_ply_binary(holed)), "annulus");
  const std::string report = slurp(dir / "annulus" / "report.json");
  EXPECT_EQ(report_integer(report, "boundary_loops"), 2);
  EXPECT_EQ(report_integer(report, "required_cone_curvature_over_pi"), 0) << "a flat annulus needs no cone";
}

TEST_F(Cli, GenusWithBoundary)
{
  // A torus with one quad removed: one boundary loop, genus 1, two handle loops.
  expect_accepted(file("holed_torus.off", to_off(torus(24, true))), "holed_torus", {"--stage", "remesh"});
  const std::string report = slurp(dir / "holed_torus" / "report.json");
  EXPECT_EQ(report_integer(report, "genus"), 1);
  EXPECT_EQ(report_integer(report, "boundary_loops"), 1);
  EXPECT_EQ(report_integer(report, "loops"), 2) << "layout.handles.loops";
}

TEST_F(Cli, NonOrientable)
{
  // A Moebius strip of 12 quads (split into triangles).
  Soup s;
  const int n = 12;
  for(int i = 0; i < n; ++i)
    for(int side : {-1, 1})
    {
      const double u = 2 * M_PI * i / n, w = 0.3 * side;
      s.points.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                          w * std::sin(u / 2)});
    }
  for(int i = 0; i < n; ++i)
  {
    long long a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = 2 * ((i + 1) % n) + 1;
    if(i == n - 1) std::swap(c, d); // the half twist
    s.faces.push_back({a, c, d});
    s.faces.push_back({a, d, b});
  }
  expect_refused(file("moebius.off", to_off(s)), {"cannot be oriented consistently"});
  expect_refused(file("moebius.stl", to_stl_ascii(s)), {"cannot be oriented consistently"});
  expect_refused(file("moebius_binary.stl", to_stl_binary(s)), {"cannot be oriented consistently"});
}

TEST_F(Cli, BadStlFiles)
{
  const Soup s = grid(4);
  const std::string ascii = to_stl_ascii(s), binary = to_stl_binary(s);
  expect_refused(file("cut.stl", binary.substr(0, binary.size() - 7)),
                 {"cut.stl", "32 facets", "1684 bytes", "1677 bytes", "truncated"});
  expect_refused(file("long.stl", binary + "x"), {"size mismatch"});
  // A binary header that starts with "solid", cut: neither ASCII nor binary STL.
  const std::string solid_binary = to_stl_binary(s, "solid but binary");
  expect_refused(file("cut_solid.stl", solid_binary.substr(0, solid_binary.size() - 50)), {"truncated", "solid"});
  expect_refused(file("short.stl", "garbage"), {"fewer than the 84"});
  expect_refused(file("no_facets.stl", to_stl_binary(Soup())), {"no facets"});
  expect_refused(file("no_facets_ascii.stl", "solid empty\nendsolid empty\n"), {"no facets"});
  std::string typo = ascii;
  typo.replace(typo.find("vertex", typo.find("facet", 30)), 6, "vertx");
  expect_refused(file("typo.stl", typo), {"line 11", "'vertex' expected in facet 1", "'vertx'"});
  expect_refused(file("no_endsolid.stl", ascii.substr(0, ascii.find("endsolid"))), {"no endsolid"});
  expect_refused(file("cut_ascii.stl", ascii.substr(0, ascii.find("endloop", ascii.size() / 2))), {"truncated"});
  expect_refused(file("trailing.stl", ascii + "solid second\n"), {"after endsolid"});
  std::string nan = ascii;
  nan.replace(nan.find("vertex ") + 7, 2, "nan");
  expect_refused(file("nan.stl", nan), {"line 4", "'nan", "not a number"});
  std::string huge = ascii;
  huge.replace(huge.find("vertex ") + 7, 2, "1e999");
  expect_refused(file("huge.stl", huge), {"line 4", "not finite"});
  Soup n = s;
  n.points[7][1] = std::nan("");
  expect_refused(file("nan_binary.stl", to_stl_binary(n)), {"of facet", "non-finite"});
}

TEST_F(Cli, DegenerateFaces)
{
  // A lone zero-area triangle cannot be repaired without losing its vertices.
  expect_refused(file("flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"), {"zero-area triangle", "(0, 1, 2)"});
  // All vertices at one point: every face collapses.
  expect_refused(file("point.off", "OFF\n3 1 0\n1 1 1\n1 1 1\n1 1 1\n3 0 1 2\n"), {"no face of non-zero size"});
  // A strip of collinear triangles between two lines that coincide.
  expect_refused(file("needle.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 3 2\n"), {"zero-area"});
}

TEST_F(Cli, SelfTouchingFaceAfterMerge)
{
  // A quad whose opposite corners coincide: merging them pinches the face.
  expect_refused(file("pinched.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 0 0\n0 1 0\n4 0 1 2 3\n"),
                 {"face 0 touches itself at vertex 0"});
}

TEST_F(Cli, ZeroCounts)
{
  expect_refused(file("zero.off", "OFF\n0 0 0\n"), {"no vertices"});
  expect_refused(file("no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), {"no faces"});
  expect_refused(file("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), {"has no faces"});
}

TEST_F(Cli, OutputDirectoryProblems)
{
  const fs::path input = file("grid.off", to_off(grid(8)));
  // OUTDIR is a regular file: the run fails at the end and leaves no staging behind.
  spit(dir / "taken", "not a directory\n");
  const Run_result r = run_qiso({input.string(), "-o", (dir / "taken").string(), "--quiet"}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(slurp(dir / "taken"), "not a directory\n");
  EXPECT_TRUE(leftovers(dir).empty());

  // A failed run leaves the files of an earlier successful run as they were.
  expect_accepted(input, "out");
  const std::string report = slurp(dir / "out" / "report.json");
  const fs::path bad = file("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  const Run_result again = run_qiso({bad.string(), "-o", (dir / "out").string(), "--quiet"}, dir);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(slurp(dir / "out" / "report.json"), report);
  EXPECT_TRUE(leftovers(dir).empty());
}

TEST_F(Cli, ColoredOffLines)
{
  // Colored OFF (COFF): CGAL's scanner reads colors without bounds checks, so lines whose
  // color entries are not 0, 3 or 4, or differ from the first line's, are refused.
  expect_refused(file("one_color.off", "COFF\n3 1 0\n0 0 0 7\n1 0 0 7\n0 1 0 7\n3 0 1 2\n"),
                 {"vertex 0 has 1 color entries"});
  expect_refused(file("sticky_color.off", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0\n0 1 0 0 1 0\n3 0 1 2\n"),
                 {"vertex 1 has 0 color entries, but the first vertex has 3"});
  expect_refused(file("face_color.off", "COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 9 9\n"),
                 {"face 0 has 2 color entries"});
  expect_refused(file("texture.off", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"),
                 {"texture coordinates"});
  // It also turns them into bytes unchecked: integers must be bytes, fractions in [0, 1].
  expect_refused(file("large_color.off", "COFF\n3 1 0\n0 0 0 256 0 0\n1 0 0 1 2 3\n0 1 0 1 2 3\n3 0 1 2\n"),
                 {"vertex 0 has the color entry 256, outside 0 to 255"});
  expect_refused(file("negative_color.off", "COFF\n3 1 0\n0 0 0 1 2 3\n1 0 0 1 -2 3\n0 1 0 1 2 3\n3 0 1 2\n"),
                 {"vertex 1 has the color entry -2, outside 0 to 255"});
  expect_refused(file("fraction_color.off", "COFF\n3 1 0\n0 0 0 0.5 0.5 0.5\n1 0 0 0.5 2 0\n0 1 0 0 0 0\n3 0 1 2\n"),
                 {"vertex 1 has the color entry 2, outside 0 to 1"});
  expect_refused(file("face_color_range.off", "COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0.5 1e9 0\n"),
                 {"face 0 has the color entry", "outside 0 to 1"});
  // Colors in range are read, and ignored.
  {
    const Soup s = grid(8);
    std::ostringstream off;
    off << "COFF\n" << s.points.size() << ' ' << s.faces.size() << " 0\n";
    for(std::size_t i = 0; i < s.points.size(); ++i)
      off << number(s.points[i][0]) << ' ' << number(s.points[i][1]) << ' ' << number(s.points[i][2])
          << (i % 2 ? " 255 0 128\n" : " 0.25 1 0\n");
    for(const auto& f : s.faces) off << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << " 0 0 255\n";
    expect_accepted(file("colors_in_range.off", off.str()), "colors", curvature_only());
  }
}

// Inputs found by the fuzzer (test/Quasiisothermic_layout/fuzz) that crashed or misbehaved
// before the checks they led to; the first byte of a fuzzer input selects the format.
TEST_F(Cli, FuzzerFindings)
{
  const std::vector<std::pair<std::string, std::string>> findings = {
    // heap-buffer-overflow in CGAL::File_scanner_OFF::scan_color: a COFF vertex line with
    // one color entry less than the three that later lines made the scanner expect.
    {"coff_color_overflow.off",
     std::string("COFF\n3 1 0\n0 0 0 0\x1e" "1\n1 0 0% 0 1 0D 1\n0 1 0 0 =0 1\n3 0 1 2\n")},
    // signed overflow (UBSan) in CGAL's OFF header parser, which adds the announced vertex
    // and face counts in int arithmetic.
    {"off_header_overflow.off", "NOFF\n\n  1031030002  102103000 0 0 \n 0\x1f 0 0 \n  0 \n"},
    // float-cast-overflow (UBSan) in CGAL::File_scanner_OFF::scan_color: the color entry 5
    // among fractional ones, turned into the byte 5 * 255; the header's third count is on
    // the vertex line.
    {"coff_color_range.off", "COFF\n 1 0\n0 0 0 0 5 1 .55555"},
    // signed overflow (UBSan) in CGAL's OFF header parser: the keyword BINARY on the line
    // after OFF, then three big-endian counts read from text, one of them doubled in int.
    {"off_binary_keyword.off", "OFF\nBINARY\x06UUUUUUU0 0\n1eeeeeeeeee0\n0 1 0\n3 0 1 7\n"},
    // float-cast-overflow (UBSan) in the same parser: BINARY after OFF and a control
    // character, which ends CGAL's keyword but is no white space to split a token.
    {"off_binary_after_control.off", std::string("# comment\nOFF\x0e" "BINARY\xff\x0f 1 0\n3 0 1 2 255 0 0000000\n000 1 2\n")},
    // float-cast-overflow (UBSan) in the same parser: a count right after the keyword and a
    // parenthesis in one token, which the parser reads as the vertex count.
    {"off_count_in_keyword.off", "OFF)01388888888 1 1=\n"},
  };
  for(const auto& [name, content] : findings) expect_refused(file(name, content), {});
}

// ---------------------------------------------------------------------------------------
// Accepted repairs.

TEST_F(Cli, SameResultInEveryFormat)
{
  const Soup s = grid(16);
  std::vector<std::string> reports;
  int k = 0;
  for(const auto& [name, content] : std::vector<std::pair<std::string, std::string>>{
        {"g.off", to_off(s)}, {"g.obj", to_obj(s)}, {"g.ply", to_ply_ascii(s)}, {"gb.ply", to_ply_binary(s)}})
  {
    const std::string out = "out" + std::to_string(k++);
    expect_accepted(file(name, content), out, curvature_only());
    const std::string report = slurp(dir / out / "report.json");
    EXPECT_EQ(report_integer(report, "vertices"), 289) << name;
    EXPECT_EQ(report_integer(report, "triangles"), 512) << name;
    ASSERT_TRUE(stage_ran(report, "curvature"));
    {
      const auto rows = read_curvature_ply(dir / out / "curvature.ply");
      const auto first = read_curvature_ply(dir / "out0" / "curvature.ply");
      ASSERT_EQ(rows.size(), 289u) << name;
      for(std::size_t i = 0; i < rows.size(); ++i)
        for(std::size_t c = 0; c < rows[i].size(); ++c) EXPECT_NEAR(rows[i][c], first[i][c], 1e-9) << name << " " << i;
    }
  }
}

// Compares the curvature of two runs on the same vertices: values per file vertex.
void expect_same_curvature(const fs::path& a, const fs::path& b, const std::vector<std::size_t>& b_row_of_a_row,
                           double tolerance)
{
  const auto ra = read_curvature_ply(a), rb = read_curvature_ply(b);
  ASSERT_EQ(ra.size(), b_row_of_a_row.size());
  for(std::size_t i = 0; i < ra.size(); ++i)
  {
    const auto& x = ra[i];
    const auto& y = rb.at(b_row_of_a_row[i]);
    ASSERT_GE(x.size(), 8u);
    ASSERT_GE(y.size(), 8u);
    for(int c = 0; c < 5; ++c) EXPECT_NEAR(x[c], y[c], tolerance * (1 + std::abs(y[c]))) << "row " << i << " column " << c;
    // dmax is a line direction: compare up to sign.
    const double dot = x[5] * y[5] + x[6] * y[6] + x[7] * y[7];
    EXPECT_GT(std::abs(dot), 1 - 1e-6) << "row " << i;
  }
}

TEST_F(Cli, DuplicateVerticesMerged)
{
  // Every triangle with its own three vertices, as STL-like exports write them.
  const Soup s = grid(16);
  Soup split;
  for(const auto& f : s.faces)
  {
    std::vector<long long> g;
    for(long long v : f)
    {
      g.push_back((long long)split.points.size());
      split.points.push_back(s.points[std::size_t(v)]);
    }
    split.faces.push_back(g);
  }
  expect_accepted(file("soup.obj", to_obj(split)), "soup", curvature_only());
  expect_accepted(file("grid.obj", to_obj(s)), "grid", curvature_only());
  const std::string report = slurp(dir / "soup" / "report.json");
  EXPECT_EQ(report_integer(report, "vertices"), 289);
  EXPECT_EQ(report_integer(report, "triangles"), 512);
  ASSERT_TRUE(stage_ran(report, "curvature"));
  {
    // One line per file vertex; each repeats the values of its position in the grid.
    std::vector<std::size_t> grid_row;
    for(const auto& f : s.faces)
      for(long long v : f) grid_row.push_back(std::size_t(v));
    expect_same_curvature(dir / "soup" / "curvature.ply", dir / "grid" / "curvature.ply", grid_row, 1e-9);
  }
}

TEST_F(Cli, StlFilesRead)
{
  // The same grid as OFF, ASCII STL, binary STL and binary STL whose header starts with
  // "solid": the STL files' vertices are the grid's points in the order of their first use.
  const Soup s = grid(16);
  expect_accepted(file("grid.off", to_off(s)), "off", curvature_only());
  const std::vector<std::size_t> order = first_occurrence_order(s);
  ASSERT_EQ(order.size(), 289u);
  for(const auto& [name, content] : std::vector<std::pair<std::string, std::string>>{
        {"ascii.stl", to_stl_ascii(s)}, {"binary.STL", to_stl_binary(s)}, {"solid.stl", to_stl_binary(s, "solid x")}})
  {
    const std::string out = name.substr(0, name.find('.'));
    expect_accepted(file(name, content), out, curvature_only());
    const std::string report = slurp(dir / out / "report.json");
    EXPECT_NE(report.find("\"format\": \"stl\""), std::string::npos) << name;
    EXPECT_EQ(report_integer(report, "file_vertices"), 289) << name;
    EXPECT_EQ(report_integer(report, "vertices"), 289) << name;
    EXPECT_EQ(report_integer(report, "file_faces"), 512) << name;
    EXPECT_EQ(report_integer(report, "merged_stl_corners"), 3 * 512 - 289) << name;
    EXPECT_EQ(report_integer(report, "merged_vertices"), 0) << name;
    ASSERT_TRUE(stage_ran(report, "curvature"));
    expect_same_curvature(dir / out / "curvature.ply", dir / "off" / "curvature.ply", order, 1e-9);
  }
}

TEST_F(Cli, UnreferencedVerticesLeftOut)
{
  // The grid with a vertex of no face before its points and two after them.
  const Soup g = grid(8);
  Soup s = g;
  s.points.insert(s.points.begin(), {5, 5, 5});
  for(auto& f : s.faces)
    for(auto& v : f) ++v;
  s.points.push_back({6, 5, 5});
  s.points.push_back({7, 5, 5});
  expect_accepted(file("grid.off", to_off(g)), "grid", curvature_only());
  expect_accepted(file("unreferenced.off", to_off(s)), "unreferenced", curvature_only());
  const std::string report = slurp(dir / "unreferenced" / "report.json");
  EXPECT_EQ(report_integer(report, "unreferenced_vertices"), 3);
  EXPECT_EQ(report_integer(report, "file_vertices"), 84);
  EXPECT_EQ(report_integer(report, "vertices"), 81);
  ASSERT_TRUE(stage_ran(report, "curvature"));
  const auto rows = read_curvature_ply(dir / "unreferenced" / "curvature.ply");
  const auto grid_rows = read_curvature_ply(dir / "grid" / "curvature.ply");
  ASSERT_EQ(rows.size(), 84u);
  ASSERT_EQ(grid_rows.size(), 81u);
  for(std::size_t i : {std::size_t(0), std::size_t(82), std::size_t(83)})
  {
    ASSERT_EQ(rows[i].size(), 8u);
    const std::array<double, 3>& p = s.points[i];
    EXPECT_EQ(rows[i], (std::vector<double>{p[0], p[1], p[2], 0, 0, 0, 0, 0})) << "row " << i;
  }
  for(std::size_t i = 0; i < 81; ++i)
    for(std::size_t c = 0; c < 8; ++c) EXPECT_NEAR(rows[i + 1][c], grid_rows[i][c], 1e-9) << "row " << i + 1;
  // A cone on a vertex of no face is named.
  const fs::path cones = file("cones.txt", "0 1\n");
  expect_refused(dir / "unreferenced.off", {"cone file", "line 1", "vertex 0 belongs to no face"},
                 {"--cones", cones.string()});
}

TEST_F(Cli, NonManifoldVertexSplit)
{
  // An 8 x 8 grid without the quads (3, 3) and (4, 4): the two holes touch at vertex (4, 4),
  // whose faces form two fans. Split, the holes are one: an annulus.
  const Soup s = grid(8);
  Soup pinched = s;
  pinched.faces.clear();
  for(std::size_t f = 0; f < s.faces.size(); ++f)
  {
    const std::size_t quad = f / 2, i = quad % 8, j = quad / 8;
    if((i == 3 && j == 3) || (i == 4 && j == 4)) continue;
    pinched.faces.push_back(s.faces[f]);
  }
  const long long pinch = 4 * 9 + 4;
  expect_accepted(file("pinched.obj", to_obj(pinched)), "pinched", curvature_only());
  const std::string report = slurp(dir / "pinched" / "report.json");
  EXPECT_EQ(report_integer(report, "split_non_manifold_vertices"), 1);
  EXPECT_EQ(report_integer(report, "split_vertex_copies"), 1);
  EXPECT_EQ(report_integer(report, "file_vertices"), 81);
  EXPECT_EQ(report_integer(report, "vertices"), 82);
  EXPECT_EQ(report_integer(report, "boundary_loops"), 2);
  EXPECT_EQ(report_integer(report, "genus"), 0);
  ASSERT_TRUE(stage_ran(report, "curvature"));
  EXPECT_EQ(read_curvature_ply(dir / "pinched" / "curvature.ply").size(), 81u);
  // A cone on the split vertex would be ambiguous.
  const fs::path cones = file("cones.txt", std::to_string(pinch) + " 1\n");
  expect_refused(dir / "pinched.obj", {"vertex 40 is non-manifold", "split into 2"}, {"--cones", cones.string()});
}

TEST_F(Cli, InconsistentOrientationRepaired)
{
  const Soup s = grid(16);
  Soup flipped = s;
  std::mt19937 rng(3);
  std::size_t count = 0;
  for(auto& f : flipped.faces)
    if(rng() % 5 == 0)
    {
      std::reverse(f.begin(), f.end());
      ++count;
    }
  ASSERT_GT(count, 50u);
  expect_accepted(file("flipped.off", to_off(flipped)), "flipped", curvature_only());
  expect_accepted(file("grid.off", to_off(s)), "grid", curvature_only());
  const std::string report = slurp(dir / "flipped" / "report.json");
  ASSERT_TRUE(stage_ran(report, "curvature"));
  {
    std::vector<std::size_t> identity(s.points.size());
    for(std::size_t i = 0; i < identity.size(); ++i) identity[i] = i;
    expect_same_curvature(dir / "flipped" / "curvature.ply", dir / "grid" / "curvature.ply", identity, 1e-9);
  }
  // A majority of flipped faces flips the whole mesh: the orientation of the majority wins.
  Soup reversed = s;
  for(auto& f : reversed.faces) std::reverse(f.begin(), f.end());
  for(std::size_t i = 0; i < 40; ++i) std::reverse(reversed.faces[i * 7].begin(), reversed.faces[i * 7].end());
  expect_accepted(file("mostly_reversed.off", to_off(reversed)), "reversed", curvature_only());
  ASSERT_TRUE(stage_ran(report, "curvature"));
  {
    // The normal flips with the orientation: kmax and kmin swap roles and change sign.
    const auto a = read_curvature_ply(dir / "reversed" / "curvature.ply");
    const auto b = read_curvature_ply(dir / "grid" / "curvature.ply");
    ASSERT_EQ(a.size(), b.size());
    for(std::size_t i = 0; i < a.size(); ++i)
    {
      EXPECT_NEAR(a[i][3], -b[i][4], 1e-9 * (1 + std::abs(b[i][4])));
      EXPECT_NEAR(a[i][4], -b[i][3], 1e-9 * (1 + std::abs(b[i][3])));
    }
  }
}

TEST_F(Cli, PolygonsTriangulated)
{
  expect_accepted(file("quads.obj", to_obj(quad_grid(16))), "quads", curvature_only());
  const std::string report = slurp(dir / "quads" / "report.json");
  EXPECT_EQ(report_integer(report, "vertices"), 289);
  EXPECT_EQ(report_integer(report, "triangulated_polygons"), 256);
  EXPECT_EQ(report_integer(report, "triangles"), 512);
}

TEST_F(Cli, DegenerateCapRepaired)
{
  // Split the grid triangle (a, b, c) at the exact midpoint m of its edge (a, c): the cap
  // (a, m, c) of zero area remains between the two halves and the neighbour across (a, c).
  Soup s = grid(16);
  const std::vector<long long> t = s.faces[200];
  const long long a = t[0], b = t[1], c = t[2];
  std::array<double, 3> m;
  for(int k = 0; k < 3; ++k) m[k] = (s.points[std::size_t(a)][k] + s.points[std::size_t(c)][k]) / 2;
  const long long mi = (long long)s.points.size();
  s.points.push_back(m);
  s.faces[200] = {a, b, mi};
  s.faces.push_back({mi, b, c});
  s.faces.push_back({a, mi, c});
  expect_accepted(file("cap.off", to_off(s)), "cap", curvature_only());
  const std::string report = slurp(dir / "cap" / "report.json");
  EXPECT_EQ(report_integer(report, "vertices"), 290);
  EXPECT_EQ(report_integer(report, "triangles"), 514);
}

TEST_F(Cli, BoundarySliverSplit)
{
  // A vertex 1% of the spacing inside a boundary edge's midpoint: the boundary triangle
  // (a, b, s) has an angle of 177.7 degrees at s. The layout stage splits that boundary edge.
  const int n = 16;
  Soup s = grid(n);
  const long long a = 7, b = 8, d = n + 1 + 7; // (7, 0), (8, 0), (7, 1): the face (a, b, d)
  const auto at = std::find(s.faces.begin(), s.faces.end(), std::vector<long long>{a, b, d});
  ASSERT_NE(at, s.faces.end());
  std::array<double, 3> sliver;
  for(int k = 0; k < 3; ++k)
  {
    const double mid = (s.points[std::size_t(a)][k] + s.points[std::size_t(b)][k]) / 2;
    sliver[k] = mid + 0.01 * (s.points[std::size_t(d)][k] - mid);
  }
  const long long si = (long long)s.points.size();
  s.points.push_back(sliver);
  *at = {a, si, d};
  s.faces.push_back({si, b, d});
  s.faces.push_back({a, b, si});
  expect_accepted(file("sliver.off", to_off(s)), "sliver", {"--stage", "layout", "--cones", "none"});
  const std::string report = slurp(dir / "sliver" / "report.json");
  EXPECT_EQ(report_integer(report, "split_slivers"), 1);
  EXPECT_EQ(report_integer(report, "flipped_triangles"), 0);
}

TEST_F(Cli, ScaleInvariance)
{
  // The same grid at 1e-6, 1 and 1e6: curvatures scale with 1/s, directions do not change.
  std::vector<double> scales{1e-6, 1.0, 1e6};
  for(std::size_t k = 0; k < scales.size(); ++k)
    expect_accepted(file("s" + std::to_string(k) + ".off", to_off(grid(16, scales[k]))), "s" + std::to_string(k));
  std::vector<std::string> reports;
  for(std::size_t k = 0; k < scales.size(); ++k) reports.push_back(slurp(dir / ("s" + std::to_string(k)) / "report.json"));
  // The mean edge length of the unit grid, from its unique edges.
  const Soup unit_grid = grid(16);
  std::set<std::pair<long long, long long>> edges;
  for(const auto& f : unit_grid.faces)
    for(std::size_t k = 0; k < f.size(); ++k)
      edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
  double total = 0;
  for(const auto& [a, b] : edges)
  {
    const auto &p = unit_grid.points[std::size_t(a)], &q = unit_grid.points[std::size_t(b)];
    total += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  }
  const double mean_edge = total / double(edges.size());
  for(std::size_t k = 0; k < scales.size(); ++k)
  {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(reports[k], m, std::regex("\"mean_edge_length\"\\s*:\\s*([-+0-9.eE]+)")));
    EXPECT_NEAR(std::stod(m[1]) / scales[k], mean_edge, 1e-9 * mean_edge); // report.json has 10 digits
  }
  ASSERT_TRUE(stage_ran(reports[1], "layout"));
  {
    // The integer-grid map is measured in mean edge lengths: the texture coordinates of
    // layout.obj do not depend on the scale.
    auto texture_coordinates = [](const fs::path& path) {
      std::vector<std::array<double, 2>> vt;
      std::ifstream in(path);
      std::string line;
      while(std::getline(in, line))
        if(line.rfind("vt ", 0) == 0)
        {
          std::istringstream ss(line.substr(3));
          std::array<double, 2> uv{};
          ss >> uv[0] >> uv[1];
          vt.push_back(uv);
        }
      return vt;
    };
    const auto unit = texture_coordinates(dir / "s1" / "layout.obj");
    ASSERT_FALSE(unit.empty());
    double range = 0;
    for(const auto& uv : unit) range = std::max({range, std::abs(uv[0]), std::abs(uv[1])});
    for(std::size_t k : {std::size_t(0), std::size_t(2)})
    {
      ASSERT_TRUE(stage_ran(reports[k], "layout"));
      const auto uv = texture_coordinates(dir / ("s" + std::to_string(k)) / "layout.obj");
      ASSERT_EQ(uv.size(), unit.size()) << "scale " << scales[k];
      double worst = 0;
      for(std::size_t i = 0; i < uv.size(); ++i)
        worst = std::max({worst, std::abs(uv[i][0] - unit[i][0]), std::abs(uv[i][1] - unit[i][1])});
      EXPECT_LT(worst, 1e-6 * (1 + range)) << "scale " << scales[k];
    }
  }
  ASSERT_TRUE(stage_ran(reports[1], "curvature"));
  {
    const auto unit = read_curvature_ply(dir / "s1" / "curvature.ply");
    for(std::size_t k : {std::size_t(0), std::size_t(2)})
    {
      const auto rows = read_curvature_ply(dir / ("s" + std::to_string(k)) / "curvature.ply");
      ASSERT_EQ(rows.size(), unit.size());
      const double s = scales[k];
      for(std::size_t i = 0; i < rows.size(); ++i)
      {
        for(int c = 0; c < 3; ++c) EXPECT_NEAR(rows[i][c] / s, unit[i][c], 1e-9);
        for(int c = 3; c < 5; ++c) EXPECT_NEAR(rows[i][c] * s, unit[i][c], 1e-6 * (1 + std::abs(unit[i][c])));
        const double dot = rows[i][5] * unit[i][5] + rows[i][6] * unit[i][6] + rows[i][7] * unit[i][7];
        EXPECT_GT(std::abs(dot), 1 - 1e-6) << "scale " << s << " vertex " << i;
      }
    }
  }
}

TEST_F(Cli, LargeIntegerCoordinatesAfterTheHeaderAreNoCounts)
{
  // A mesh far from the origin at a large scale: its first coordinates are integers larger
  // than the file, which the check of the OFF header's counts must not take for counts.
  Soup s = grid(16, 1e6);
  for(auto& p : s.points)
    for(double& c : p) c = std::round(c + 3e6);
  expect_accepted(file("integers.off", to_off(s)), "integers", curvature_only());
}

// ---------------------------------------------------------------------------------------
// Interrupted and failing runs leave nothing behind.

// Forks a child that stages a file through Output_files and then runs `then`; returns the
// child's wait status.
int stage_then(const fs::path& out, const std::function<void()>& then)
{
  const pid_t pid = ::fork();
  if(pid == 0)
  {
    try
    {
      qiso::Output_files files(out);
      files.write("report.json", [](std::ostream& os) { os << "{}\n"; });
      files.write("curvature.ply", [](std::ostream& os) { os << "ply\n"; });
      then();
    }
    catch(...)
    {
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_F(Cli, SignalsRemoveStagedFiles)
{
  for(int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT})
  {
    SCOPED_TRACE(sig);
    const int status = stage_then(dir / "out", [sig] {
      ::raise(sig);
      ::_exit(0); // not reached
    });
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_TRUE(leftovers(dir).empty());
  }
}

TEST_F(Cli, ExceptionsAndAbortRemoveStagedFiles)
{
  // An exception thrown after staging, caught by the caller (as the CLI's main does).
  int status = stage_then(dir / "out", [] {
    try
    {
      throw std::runtime_error("a later stage failed");
    }
    catch(...)
    {
    }
  });
  EXPECT_TRUE(WIFEXITED(status));
  status = stage_then(dir / "out", [] { throw std::runtime_error("escapes the Output_files scope"); });
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(leftovers(dir).empty());
  // An uncaught exception: std::terminate aborts without unwinding.
  status = stage_then(dir / "out", [] {
    std::set_terminate([] { std::abort(); });
    std::thread([] { throw std::logic_error("uncaught"); }).join();
  });
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(leftovers(dir).empty());
}

TEST_F(Cli, CrashRemovesStagedFiles)
{
  // A store into a page without access: a real fault (not one a sanitizer intercepts as
  // undefined behaviour before it happens). Under AddressSanitizer its SEGV report of this
  // deliberate fault appears in the log.
  const int status = stage_then(dir / "out", [] {
    void* page = ::mmap(nullptr, 4096, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if(page == MAP_FAILED) ::_exit(4);
    *static_cast<volatile int*>(page) = 1;
  });
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(leftovers(dir).empty());
}

TEST_F(Cli, StaleStagingOfKilledRunRemoved)
{
  // A run killed with SIGKILL cannot clean up; the next run with that OUTDIR does.
  const int status = stage_then(dir / "out", [] { ::kill(::getpid(), SIGKILL); });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(leftovers(dir).size(), 1u);
  expect_accepted(file("grid.off", to_off(grid(8))), "out");
  EXPECT_TRUE(leftovers(dir).empty());
}

TEST_F(Cli, KilledAtRandomTimesLeavesAllOrNothing)
{
  // A mesh large enough that reading and the stages take a while; qiso is interrupted at
  // spread-out moments. Each run must end either complete or with nothing written.
  const fs::path input = file("big.off", to_off(grid(64)));
  const Run_result full = expect_accepted(input, "reference");
  const double duration = std::max(full.seconds, 0.05);
  // Twelve runs, fewer when the pipeline is slow; the last ones are meant to complete.
  const int trials = duration > 20 ? 5 : 12;
  std::mt19937 rng(11);
  int interrupted = 0, completed = 0;
  for(int trial = 0; trial < trials; ++trial)
  {
    const double delay = trial >= trials - 2
                           ? 3 * duration
                           : duration * (trial + 0.5) / (trials - 2) * std::uniform_real_distribution<double>(0.8, 1.2)(rng);
    const int sig = trial % 2 ? SIGINT : SIGTERM;
    const fs::path out = dir / ("run" + std::to_string(trial));
    const Run_result r = run_qiso({input.string(), "-o", out.string(), "--quiet"}, dir, 600, [&](pid_t pid) {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      ::kill(pid, sig);
    });
    EXPECT_FALSE(r.timed_out);
    EXPECT_TRUE(leftovers(dir).empty()) << "trial " << trial;
    if(r.signal != 0)
    {
      EXPECT_EQ(r.signal, sig);
      ++interrupted;
    }
    else
    {
      EXPECT_EQ(r.exit_code, 0) << r.err;
      ++completed;
    }
    // A signal taken after the move into OUTDIR (it is blocked during the move) ends the
    // process with the output complete; one taken before leaves nothing.
    EXPECT_TRUE(fs::exists(out) || r.signal != 0) << "trial " << trial;
    if(fs::exists(out))
      for(const auto& entry : fs::directory_iterator(dir / "reference"))
        EXPECT_TRUE(fs::exists(out / entry.path().filename())) << "trial " << trial << ": " << entry.path().filename();
  }
  EXPECT_GT(interrupted, 0);
  std::cout << "interrupted " << interrupted << ", completed " << completed << " of " << trials << " runs ("
            << full.seconds << " s each)\n";
}

} // namespace
