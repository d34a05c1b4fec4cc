// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What a user of qiso sees: report.json and the four SVG figures of a run on a quadric
// patch (the bundled paraboloid z = 2x^2 + y^2, whose curvature lines have exactly two
// lemons), and the progress lines on a terminal.
//
// report.json must have every key that doc/Quasiisothermic_layout/report_json.md marks as
// present in every run of the whole pipeline, and nothing that the document does not describe; its values must agree
// with the ground truth of the surface and with each other; the energy of the S-isothermic
// optimisation must never increase. Each SVG must be well-formed XML with an <svg> root and
// show what it says. Progress goes to stderr only on a terminal, and --quiet silences it.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------
// A small JSON reader, enough for report.json.

struct Json
{
  enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Json> array;
  std::vector<std::pair<std::string, Json>> object;

  const Json* find(const std::string& key) const
  {
    for(const auto& m : object)
      if(m.first == key) return &m.second;
    return nullptr;
  }
  /// The member at a dotted path ("s_isothermic.residuals_after.touch.max"), or null.
  const Json* at(const std::string& path) const
  {
    const Json* j = this;
    std::istringstream in(path);
    for(std::string key; j && std::getline(in, key, '.');) j = j->kind == Kind::object ? j->find(key) : nullptr;
    return j;
  }
  double num(const std::string& path) const
  {
    const Json* j = at(path);
    if(!j || j->kind != Kind::number) throw std::runtime_error("report.json: no number at " + path);
    return j->number;
  }
};

class Json_reader
{
public:
  explicit Json_reader(const std::string& text) : s_(text) {}
  Json parse()
  {
    Json j = value();
    space();
    if(i_ != s_.size()) fail("trailing characters");
    return j;
  }

private:
  [[noreturn]] void fail(const std::string& what) const
  {
    throw std::runtime_error("report.json: " + what + " at offset " + std::to_string(i_));
  }
  void space()
  {
    while(i_ < s_.size() && std::isspace((unsigned char)s_[i_])) ++i_;
  }
  bool take(const char* word)
  {
    const std::size_t n = std::char_traits<char>::length(word);
    if(s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  std::string string()
  {
    if(s_[i_] != '"') fail("expected a string");
    ++i_;
    std::string out;
    while(i_ < s_.size() && s_[i_] != '"')
    {
      if(s_[i_] == '\\')
      {
        ++i_;
        if(i_ >= s_.size()) fail("bad escape");
        const char c = s_[i_];
        if(c == 'u')
        {
          if(i_ + 4 >= s_.size()) fail("bad unicode escape");
          out += '?';
          i_ += 4;
        }
        else if(c == 'n') out += '\n';
        else if(c == 't') out += '\t';
        else if(c == 'r') out += '\r';
        else if(c == '"' || c == '\\' || c == '/') out += c;
        else fail("bad escape");
      }
      else if((unsigned char)s_[i_] < 0x20) fail("control character in a string");
      else out += s_[i_];
      ++i_;
    }
    if(i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  Json value()
  {
    space();
    if(i_ >= s_.size()) fail("unexpected end");
    Json j;
    const char c = s_[i_];
    if(c == '{')
    {
      j.kind = Json::Kind::object;
      ++i_;
      space();
      if(s_[i_] == '}') return ++i_, j;
      for(;;)
      {
        space();
        std::string key = string();
        space();
        if(s_[i_++] != ':') fail("expected ':'");
        for(const auto& m : j.object)
          if(m.first == key) fail("duplicate key '" + key + "'");
        j.object.emplace_back(key, value());
        space();
        if(s_[i_] == ',') ++i_;
        else if(s_[i_] == '}') return ++i_, j;
        else fail("expected ',' or '}'");
      }
    }
    if(c == '[')
    {
      j.kind = Json::Kind::array;
      ++i_;
      space();
      if(s_[i_] == ']') return ++i_, j;
      for(;;)
      {
        j.array.push_back(value());
        space();
        if(s_[i_] == ',') ++i_;
        else if(s_[i_] == ']') return ++i_, j;
        else fail("expected ',' or ']'");
      }
    }
    if(c == '"')
    {
      j.kind = Json::Kind::string;
      j.string = string();
      return j;
    }
    if(take("true")) return j.kind = Json::Kind::boolean, j.boolean = true, j;
    if(take("false")) return j.kind = Json::Kind::boolean, j;
    if(take("null")) return j;
    const std::size_t start = i_;
    while(i_ < s_.size() && (std::isdigit((unsigned char)s_[i_]) || std::strchr("+-.eE", s_[i_]))) ++i_;
    if(start == i_) fail("unexpected character");
    j.kind = Json::Kind::number;
    std::size_t used = 0;
    j.number = std::stod(s_.substr(start, i_ - start), &used);
    if(used != i_ - start) fail("bad number");
    return j;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

// ---------------------------------------------------------------------------------------
// A minimal XML well-formedness check: balanced tags, quoted attributes, known entities, one
// root element. Returns the root's name and counts the elements by name.

struct Xml_summary
{
  std::string root;
  std::map<std::string, std::string> root_attributes;
  std::map<std::string, std::size_t> elements;
  std::string text; ///< all character data, concatenated with spaces
};

Xml_summary check_xml(const std::string& s)
{
  Xml_summary out;
  std::vector<std::string> stack;
  std::size_t i = 0, roots = 0;
  auto fail = [&](const std::string& what) { throw std::runtime_error("XML: " + what + " at offset " + std::to_string(i)); };
  auto check_text = [&](std::size_t a, std::size_t b) {
    for(std::size_t k = a; k < b; ++k)
      if(s[k] == '&')
      {
        const std::size_t e = s.find(';', k);
        if(e == std::string::npos) fail("unterminated entity");
        const std::string name = s.substr(k + 1, e - k - 1);
        if(name != "amp" && name != "lt" && name != "gt" && name != "quot" && name != "apos" && name[0] != '#')
          fail("unknown entity &" + name + ";");
      }
      else if(s[k] == '<' || s[k] == '>')
        fail("stray angle bracket");
  };
  while(i < s.size())
  {
    const std::size_t lt = s.find('<', i);
    const std::size_t text_end = lt == std::string::npos ? s.size() : lt;
    check_text(i, text_end);
    if(!stack.empty()) out.text += s.substr(i, text_end - i) + ' ';
    else
      for(std::size_t k = i; k < text_end; ++k)
        if(!std::isspace((unsigned char)s[k])) fail("text outside the root element");
    if(lt == std::string::npos) break;
    i = lt;
    if(s.compare(i, 5, "<?xml") == 0)
    {
      if(i != 0) fail("XML declaration not at the start");
      const std::size_t e = s.find("?>", i);
      if(e == std::string::npos) fail("unterminated declaration");
      i = e + 2;
      continue;
    }
    if(s.compare(i, 4, "<!--") == 0)
    {
      const std::size_t e = s.find("-->", i);
      if(e == std::string::npos) fail("unterminated comment");
      i = e + 3;
      continue;
    }
    const bool closing = s[i + 1] == '/';
    std::size_t k = i + (closing ? 2 : 1);
    const std::size_t name_start = k;
    while(k < s.size() && (std::isalnum((unsigned char)s[k]) || s[k] == '-' || s[k] == '_' || s[k] == ':')) ++k;
    const std::string name = s.substr(name_start, k - name_start);
    if(name.empty()) fail("empty tag name");
    std::map<std::string, std::string> attributes;
    for(;;)
    {
      while(k < s.size() && std::isspace((unsigned char)s[k])) ++k;
      if(k >= s.size()) fail("unterminated tag");
      if(s[k] == '>' || (s[k] == '/' && k + 1 < s.size() && s[k + 1] == '>')) break;
      if(closing) fail("attributes in a closing tag");
      const std::size_t a = k;
      while(k < s.size() && (std::isalnum((unsigned char)s[k]) || s[k] == '-' || s[k] == '_' || s[k] == ':')) ++k;
      if(a == k) fail("bad attribute name");
      const std::string attribute = s.substr(a, k - a);
      if(s[k] != '=' || (s[k + 1] != '"' && s[k + 1] != '\'')) fail("attribute '" + attribute + "' not quoted");
      const char quote = s[k + 1];
      const std::size_t e = s.find(quote, k + 2);
      if(e == std::string::npos) fail("unterminated attribute value");
      check_text(k + 2, e);
      if(attributes.count(attribute)) fail("repeated attribute '" + attribute + "'");
      attributes[attribute] = s.substr(k + 2, e - k - 2);
      k = e + 1;
    }
    const bool self_closing = s[k] == '/';
    i = k + (self_closing ? 2 : 1);
    if(closing)
    {
      if(stack.empty() || stack.back() != name) fail("mismatched </" + name + ">");
      stack.pop_back();
      continue;
    }
    if(stack.empty())
    {
      if(++roots > 1) fail("more than one root element");
      out.root = name;
      out.root_attributes = attributes;
    }
    ++out.elements[name];
    if(!self_closing) stack.push_back(name);
  }
  if(!stack.empty()) throw std::runtime_error("XML: unclosed <" + stack.back() + ">");
  if(roots != 1) throw std::runtime_error("XML: no root element");
  return out;
}

// ---------------------------------------------------------------------------------------

std::string slurp(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_directory(const std::string& name)
{
  const fs::path d = fs::temp_directory_path() / ("qiso_test_report_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Runs qiso with `arguments` (already quoted), stderr into `stderr_file`; the exit status.
int run_qiso(const std::string& arguments, const fs::path& stderr_file)
{
  const std::string command = quoted(QISO_EXECUTABLE) + " " + arguments + " </dev/null >/dev/null 2>" +
                              quoted(stderr_file.string());
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs qiso with its stderr (and stdout) on a pseudo-terminal; what it printed.
std::string run_qiso_on_terminal(const std::vector<std::string>& arguments, int& exit_status)
{
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if(pid < 0) throw std::runtime_error("forkpty failed");
  if(pid == 0)
  {
    std::vector<char*> argv;
    std::string program = QISO_EXECUTABLE;
    argv.push_back(program.data());
    std::vector<std::string> copy = arguments;
    for(std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  std::string out;
  char buffer[4096];
  for(;;)
  {
    const ssize_t n = ::read(master, buffer, sizeof buffer);
    if(n <= 0) break; // EIO once the child has closed the terminal
    out.append(buffer, std::size_t(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

/// The keys that report_json.md documents: the first `code` of every table row, with
/// whether a run of the whole pipeline must have it (its "present" cell is "always" or the
/// name of a stage; any other text is a condition).
struct Documented_key
{
  std::string path;
  bool in_every_full_run = false;
};

std::vector<Documented_key> documented_keys()
{
  const std::string doc = slurp(fs::path(QISO_SOURCE_DIR) / "doc/Quasiisothermic_layout/report_json.md");
  std::vector<Documented_key> keys;
  std::istringstream in(doc);
  const std::regex row(R"(^\|\s*`([^`]+)`\s*\|\s*([^|]*)\|)");
  for(std::string line; std::getline(in, line);)
  {
    std::smatch m;
    if(!std::regex_search(line, m, row)) continue;
    std::string presence = m[2];
    presence.erase(presence.find_last_not_of(" \t") + 1);
    const bool unconditional = presence == "always" || presence == "curvature" || presence == "layout" ||
                               presence == "remesh" || presence == "optimize";
    keys.push_back({m[1], unconditional});
  }
  return keys;
}

/// Whether a documented key pattern ("remesh.faces_by_sides.*", "remesh.cones[].vertex")
/// matches a path of the report.
bool matches(const std::string& pattern, const std::string& path)
{
  std::string re;
  for(char c : pattern)
  {
    if(c == '*') re += "[^.]+";
    else if(c == '[' || c == ']' || c == '.') re += std::string("\\") + c;
    else re += c;
  }
  return std::regex_match(path, std::regex(re));
}

/// Every leaf path of `j`; arrays of objects contribute "key[].member" paths.
void leaf_paths(const Json& j, const std::string& prefix, std::vector<std::string>& out)
{
  if(j.kind == Json::Kind::object)
  {
    if(j.object.empty()) out.push_back(prefix);
    for(const auto& m : j.object) leaf_paths(m.second, prefix.empty() ? m.first : prefix + "." + m.first, out);
  }
  else if(j.kind == Json::Kind::array && !j.array.empty() && j.array[0].kind == Json::Kind::object)
    for(const Json& item : j.array) leaf_paths(item, prefix + "[]", out);
  else
    out.push_back(prefix);
}

bool has_path(const Json& report, const std::string& path)
{
  if(path.find('*') != std::string::npos || path.find("[]") != std::string::npos)
  {
    std::vector<std::string> leaves;
    leaf_paths(report, "", leaves);
    for(const std::string& p : leaves)
      if(matches(path, p) || p.rfind(path.substr(0, path.find_first_of("*[")), 0) == 0) return true;
    return false;
  }
  return report.at(path) != nullptr;
}

// ---------------------------------------------------------------------------------------
// One run of the whole pipeline on the paraboloid, shared by the tests.

class Paraboloid_run : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    directory_ = new fs::path(fresh_directory("paraboloid"));
    const std::string mesh = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/paraboloid.off";
    status_ = run_qiso(quoted(mesh) + " -o " + quoted((*directory_ / "out").string()) + " --quiet",
                       *directory_ / "stderr.txt");
    const fs::path report = *directory_ / "out" / "report.json";
    if(fs::exists(report)) report_ = new Json(Json_reader(slurp(report)).parse());
  }
  static void TearDownTestSuite()
  {
    fs::remove_all(*directory_);
    delete directory_;
    delete report_;
  }
  void SetUp() override
  {
    ASSERT_EQ(status_, 0) << slurp(*directory_ / "stderr.txt");
    ASSERT_NE(report_, nullptr);
  }
  static const Json& report() { return *report_; }
  static fs::path output(const std::string& name) { return *directory_ / "out" / name; }

  static fs::path* directory_;
  static Json* report_;
  static int status_;
};

fs::path* Paraboloid_run::directory_ = nullptr;
Json* Paraboloid_run::report_ = nullptr;
int Paraboloid_run::status_ = -1;

TEST_F(Paraboloid_run, QuietRunPrintsNothing)
{
  EXPECT_EQ(slurp(*directory_ / "stderr.txt"), "");
}

TEST_F(Paraboloid_run, ReportHasEveryDocumentedKeyAndOnlyThose)
{
  const std::vector<Documented_key> keys = documented_keys();
  ASSERT_GT(keys.size(), 100u) << "report_json.md has too few documented keys";
  for(const Documented_key& k : keys)
    if(k.in_every_full_run) EXPECT_TRUE(has_path(report(), k.path)) << "report.json lacks the documented key " << k.path;
  std::vector<std::string> leaves;
  leaf_paths(report(), "", leaves);
  for(const std::string& p : leaves)
  {
    const bool documented =
      std::any_of(keys.begin(), keys.end(), [&](const Documented_key& k) { return matches(k.path, p); });
    EXPECT_TRUE(documented) << "report.json has the key " << p << ", which report_json.md does not describe";
  }
}

TEST_F(Paraboloid_run, ReportAgreesWithTheSurface)
{
  const Json& r = report();
  // The input: the bundled mesh has one boundary loop.
  EXPECT_EQ(r.num("input.vertices") - r.num("input.edges") + r.num("input.triangles"), 1);
  EXPECT_EQ(r.num("boundary.euler_characteristic"), 1);
  // The paraboloid's curvature lines have two lemons: two cones of curvature +pi, which
  // the boundary asks for (Gauss-Bonnet, eq. 5).
  ASSERT_EQ(r.num("cones.count"), 2);
  for(const Json& c : r.at("cones.cones")->array) EXPECT_EQ(c.array.at(1).number, 1);
  EXPECT_EQ(r.num("boundary.required_cone_curvature_over_pi"), 2);
  EXPECT_EQ(r.num("cones.total_curvature_over_pi"), 2);
  EXPECT_LT(std::abs(r.num("boundary.gauss_bonnet_residual")), 1e-9);
  // Newton converged; the boundary edges follow the curvature lines exactly.
  EXPECT_LE(r.num("conformal.max_angle_error"), 1e-9);
  EXPECT_GE(r.num("conformal.iterations"), 1);
  EXPECT_LT(r.num("modulus.boundary_max"), 1e-9);
  // Every edge has a modulus, with the three each vertex inserted at an umbilic adds; those
  // around the umbilics, where the directions are not defined, are left out of the statistics.
  EXPECT_EQ(r.num("modulus.edges") + r.num("modulus.left_out_edges"),
            r.num("input.edges") + 3 * r.num("cones.detection.placement.inserted_vertices"));
  EXPECT_GT(r.num("modulus.left_out_edges"), 0);
  EXPECT_LT(r.num("modulus.left_out_edges"), 0.05 * r.num("modulus.edges"));
  EXPECT_GT(r.num("curvature.directions.defined_vertices"), 0.95 * r.num("input.vertices"));
  ASSERT_NE(r.at("curvature.directions.free_boundary"), nullptr);
  EXPECT_FALSE(r.at("curvature.directions.free_boundary")->boolean);
  EXPECT_EQ(r.num("cones.detection.placement.inserted_vertices"), 2) << "the two lemons inside triangles or on edges";
  EXPECT_EQ(r.num("modulus.boundary_edges"), r.num("input.boundary_edges"));
  EXPECT_LE(r.num("modulus.mean"), r.num("modulus.max"));
  EXPECT_GT(r.num("modulus.std"), 0);
  // A quadric is close to isothermic: the mean modulus is small (the paper's Table 1 has
  // 0.036 to 0.133 rad on its examples).
  EXPECT_LT(r.num("modulus.mean"), 0.1);
  // The quad mesh: a disk, mostly quads, the faces by sides adding up.
  EXPECT_EQ(r.num("remesh.euler_characteristic"), 1);
  double faces = 0;
  for(const auto& m : r.at("remesh.faces_by_sides")->object) faces += m.second.number;
  EXPECT_EQ(faces, r.num("remesh.faces"));
  EXPECT_GT(r.num("remesh.quad_fraction"), 0.8);
  EXPECT_EQ(r.num("s_isothermic.faces"), r.num("remesh.faces"));
  EXPECT_EQ(r.num("s_isothermic.vertices"), r.num("remesh.vertices"));
  // The optimisation took the S-isothermic residuals four orders of magnitude below where
  // they started (how far it gets is test_s_isothermic's business), and says whether it
  // converged consistently with its history.
  for(const char* term : {"planarity", "incircle", "touch"})
  {
    const std::string t = term;
    EXPECT_LT(r.num("s_isothermic.residuals_after." + t + ".max"),
              1e-4 * r.num("s_isothermic.residuals_before." + t + ".max"))
      << t;
    EXPECT_LE(r.num("s_isothermic.residuals_after." + t + ".max"), r.num("s_isothermic.residuals_after.all_faces." + t + ".max"))
      << t << ": the inner quads are among all faces";
  }
  const Json* converged = r.at("s_isothermic.converged");
  ASSERT_NE(converged, nullptr);
  ASSERT_EQ(converged->kind, Json::Kind::boolean);
  const Json* max_residual = r.at("s_isothermic.max_residual_history");
  ASSERT_NE(max_residual, nullptr);
  ASSERT_FALSE(max_residual->array.empty());
  // Converged means every constraint residual within the default tolerance, 1e-11.
  if(converged->boolean) EXPECT_LE(max_residual->array.back().number, 1e-11);
  else EXPECT_GT(max_residual->array.back().number, 1e-11);
  // Time and memory of every stage that ran.
  for(const Json& s : r.at("stages_run")->array)
  {
    EXPECT_GE(r.num("seconds." + s.string), 0) << s.string;
    EXPECT_GT(r.num("peak_memory_mib." + s.string), 0) << s.string;
  }
  EXPECT_EQ(r.at("stages_run")->array.size(), 4u);
}

TEST_F(Paraboloid_run, EnergyHistoryDecreases)
{
  const Json* history = report().at("s_isothermic.energy_history");
  ASSERT_NE(history, nullptr);
  ASSERT_GE(history->array.size(), 2u);
  EXPECT_EQ(double(history->array.size()), report().num("s_isothermic.iterations") + 1);
  for(std::size_t i = 1; i < history->array.size(); ++i)
    EXPECT_LE(history->array[i].number, history->array[i - 1].number) << "iteration " << i;
  EXPECT_LT(history->array.back().number, 1e-3 * history->array.front().number);
  // One history per term, of the same length; the terms' weighted sum is E.
  const Json* terms = report().at("s_isothermic.term_energy_history");
  ASSERT_NE(terms, nullptr);
  ASSERT_GE(terms->object.size(), 4u);
  for(const auto& m : terms->object) EXPECT_EQ(m.second.array.size(), history->array.size()) << m.first;
}

TEST_F(Paraboloid_run, FiguresAreWellFormedSvg)
{
  for(const char* name : {"layout.svg", "modulus.svg", "s_isothermic.svg", "convergence.svg"})
  {
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(output(name)));
    const std::string text = slurp(output(name));
    EXPECT_LT(text.size(), 4u << 20) << "a figure of a 3000-vertex mesh should stay small";
    Xml_summary svg;
    ASSERT_NO_THROW(svg = check_xml(text));
    EXPECT_EQ(svg.root, "svg");
    EXPECT_EQ(svg.root_attributes["xmlns"], "http://www.w3.org/2000/svg");
    EXPECT_GT(std::atof(svg.root_attributes["width"].c_str()), 100);
    EXPECT_GT(std::atof(svg.root_attributes["height"].c_str()), 100);
    EXPECT_FALSE(svg.root_attributes["viewBox"].empty());
    std::size_t drawn = 0;
    for(const char* e : {"path", "line", "polyline", "polygon", "circle", "ellipse", "rect"}) drawn += svg.elements[e];
    EXPECT_GT(drawn, 20u);
    EXPECT_NE(svg.text.find("paraboloid.off"), std::string::npos) << "the title names the input";
  }
}

TEST_F(Paraboloid_run, FiguresShowWhatTheySay)
{
  // The parameter domain: the axes, both cones with their sign, the cuts.
  const Xml_summary layout = check_xml(slurp(output("layout.svg")));
  EXPECT_NE(layout.text.find("u (grid units)"), std::string::npos);
  EXPECT_NE(layout.text.find("v (grid units)"), std::string::npos);
  const std::string layout_text = slurp(output("layout.svg"));
  std::size_t cone_marks = 0;
  for(std::size_t at = layout_text.find("class=\"cone positive\""); at != std::string::npos;
      at = layout_text.find("class=\"cone positive\"", at + 1))
    ++cone_marks;
  EXPECT_EQ(cone_marks, 2u);
  EXPECT_NE(layout_text.find("class=\"cuts\""), std::string::npos);
  // The modulus: the histogram's axes and the paper's Table 1 quantities.
  const Xml_summary modulus = check_xml(slurp(output("modulus.svg")));
  for(const char* label : {"Q (radians", "edges", "Q mean", "Q max", "Q (rad)"})
    EXPECT_NE(modulus.text.find(label), std::string::npos) << label;
  // The panels: one ellipse per incircle of the report, plus the one of the legend; the
  // figure leaves out incircles smaller than a pixel (the quads shrink towards +pi cones).
  const Xml_summary panels = check_xml(slurp(output("s_isothermic.svg")));
  const double incircles = report().num("s_isothermic.incircles");
  EXPECT_LE(double(panels.elements.at("ellipse")), incircles + 1);
  EXPECT_GE(double(panels.elements.at("ellipse")), 0.99 * incircles + 1);
  // The convergence plot: a log axis, one curve per series (E_S, E, each term).
  const Xml_summary convergence = check_xml(slurp(output("convergence.svg")));
  EXPECT_NE(convergence.text.find("iteration"), std::string::npos);
  EXPECT_NE(convergence.text.find("energy (log scale)"), std::string::npos);
  EXPECT_EQ(convergence.elements.at("polyline"), 2 + report().at("s_isothermic.term_energy_history")->object.size());
}

// ---------------------------------------------------------------------------------------
// Progress.

TEST_F(Paraboloid_run, IncirclesAreThoseOfTheWrittenMesh)
{
  // s_isothermic.obj and incircles.csv: every row is the incircle of its face of the written
  // mesh (in its plane, tangent to the line of every edge inside the edge, to 1e-5 of the
  // radius), and there are as many rows as the report counts.
  using P = std::array<double, 3>;
  auto sub = [](const P& a, const P& b) { return P{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const P& a, const P& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  std::vector<P> points;
  std::vector<std::vector<std::size_t>> faces;
  {
    std::istringstream in(slurp(output("s_isothermic.obj")));
    for(std::string line; std::getline(in, line);)
    {
      std::istringstream ss(line);
      std::string tag;
      ss >> tag;
      if(tag == "v")
      {
        P q;
        ss >> q[0] >> q[1] >> q[2];
        points.push_back(q);
      }
      else if(tag == "f")
      {
        std::vector<std::size_t> f;
        for(std::size_t i; ss >> i;) f.push_back(i - 1);
        faces.push_back(f);
      }
    }
  }
  ASSERT_EQ(double(faces.size()), report().num("s_isothermic.faces"));
  std::istringstream in(slurp(output("incircles.csv")));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "face,cx,cy,cz,nx,ny,nz,r");
  std::size_t rows = 0;
  double worst = 0;
  while(std::getline(in, line))
  {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    std::size_t f;
    P c, n;
    double r;
    ss >> f >> c[0] >> c[1] >> c[2] >> n[0] >> n[1] >> n[2] >> r;
    ASSERT_LT(f, faces.size());
    ASSERT_GT(r, 0);
    const std::vector<std::size_t>& face = faces[f];
    for(std::size_t k = 0; k < face.size(); ++k)
    {
      const P& a = points[face[k]];
      const P& b = points[face[(k + 1) % face.size()]];
      const P d = sub(b, a), ac = sub(c, a);
      const double t = dot(ac, d) / dot(d, d);
      EXPECT_GT(t, 0) << "face " << f;
      EXPECT_LT(t, 1) << "face " << f;
      const P foot{a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]};
      worst = std::max({worst, std::abs(std::sqrt(dot(sub(c, foot), sub(c, foot))) - r) / r,
                        std::abs(dot(sub(a, c), n)) / r});
    }
    ++rows;
  }
  EXPECT_LE(worst, 1e-5);
  EXPECT_EQ(double(rows), report().num("s_isothermic.incircles"));
  EXPECT_GT(rows, faces.size() / 2);
}

TEST(Progress, ShownOnATerminalAndSilencedByQuiet)
{
  const fs::path dir = fresh_directory("progress");
  const std::string mesh = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/paraboloid.off";
  int status = -1;
  const std::string shown = run_qiso_on_terminal({mesh, "-o", (dir / "a").string()}, status);
  ASSERT_EQ(status, 0) << shown;
  // One line per step, each with its time, in pipeline order.
  std::size_t at = 0;
  for(const char* step : {"qiso: reading ", "qiso: curvature stage...", "qiso: layout stage...",
                          "qiso: remesh stage...", "qiso: optimize stage..."})
  {
    const std::size_t found = shown.find(step, at);
    EXPECT_NE(found, std::string::npos) << step << " in:\n" << shown;
    if(found != std::string::npos) at = found;
  }
  EXPECT_TRUE(std::regex_search(shown, std::regex(R"(optimize stage\.\.\.[^\n]* [0-9]+\.[0-9]{2} s)"))) << shown;

  const std::string quiet = run_qiso_on_terminal({mesh, "-o", (dir / "b").string(), "--quiet"}, status);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(quiet, "");
  // Not a terminal: nothing either, without --quiet.
  EXPECT_EQ(run_qiso(quoted(mesh) + " -o " + quoted((dir / "c").string()), dir / "stderr.txt"), 0);
  EXPECT_EQ(slurp(dir / "stderr.txt"), "");
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------
// The S-isothermic meshes of the bundled meshes.

TEST(SIsothermicPipeline, BundledMeshesBecomeSIsothermicNearTheSurface)
{
  // qiso with its defaults on the bundled meshes: planar quads with touching incircles on
  // every inner quad, near the input (isothermic Enneper within 0.2% of the diagonal, the
  // quadrics within 1%, the roof, which follows no curvature lines, within 2%), without a
  // warning. Asking incircles of the border panels too moves the Enneper mesh farther.
  const fs::path dir = fresh_directory("bundled");
  for(const auto& [name, bound] : std::vector<std::pair<std::string, double>>{
        {"enneper", 0.002}, {"paraboloid", 0.01}, {"ellipsoid", 0.01}, {"roof", 0.02}})
  {
    SCOPED_TRACE(name);
    const std::string mesh = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/" + name + ".off";
    ASSERT_EQ(run_qiso(quoted(mesh) + " -o " + quoted((dir / name).string()) + " --quiet", dir / "stderr.txt"), 0)
      << slurp(dir / "stderr.txt");
    EXPECT_EQ(slurp(dir / "stderr.txt"), "") << "no warning";
    const Json r = Json_reader(slurp(dir / name / "report.json")).parse();
    EXPECT_EQ(r.at("warnings"), nullptr);
    for(const char* term : {"planarity", "incircle", "touch"})
    {
      EXPECT_LE(r.num(std::string("s_isothermic.residuals_after.") + term + ".max"), 1e-6) << term;
      EXPECT_GT(r.num(std::string("s_isothermic.residuals_after.") + term + ".count"), 500) << term;
    }
    const double distance = r.num("s_isothermic.max_distance_to_input");
    EXPECT_LE(distance, bound);
    std::printf("%s: inner-quad residuals %.1e %.1e %.1e after %g iterations, %.2g%% of the diagonal off the input\n",
                name.c_str(), r.num("s_isothermic.residuals_after.planarity.max"),
                r.num("s_isothermic.residuals_after.incircle.max"), r.num("s_isothermic.residuals_after.touch.max"),
                r.num("s_isothermic.iterations"), 100 * distance);
    if(name != "enneper") continue;
    ASSERT_EQ(run_qiso(quoted(mesh) + " -o " + quoted((dir / "all").string()) + " --quiet --incircles all",
                       dir / "stderr.txt"),
              0);
    const Json all = Json_reader(slurp(dir / "all" / "report.json")).parse();
    EXPECT_EQ(all.at("options.incircles")->string, "all");
    EXPECT_GT(all.num("s_isothermic.max_distance_to_input"), 5 * distance);
    EXPECT_GT(all.num("s_isothermic.incircles"), r.num("s_isothermic.incircles")) << "the border quads have incircles";
  }
  fs::remove_all(dir);
}

} // namespace
