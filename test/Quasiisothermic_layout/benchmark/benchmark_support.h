// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Support for the benchmark program: sections that register themselves, measurements
// taken in a forked child so that each has its own peak memory, whole-process runs of
// other programs, and a result table.

#ifndef QISO_BENCHMARK_SUPPORT_H
#define QISO_BENCHMARK_SUPPORT_H

#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace qiso_benchmark {

/// What the benchmark was asked to do.
struct Config
{
  std::vector<int> triangle_counts{25000, 100000, 400000};
  std::vector<std::string> sections; // empty: all
  std::string work_directory = "qiso-benchmark";
  std::string qiso_executable;       // for whole-process runs
  int repetitions = 1;
};

/// One measured quantity of one run.
struct Measurement
{
  double seconds = 0;
  double peak_mib = 0;
  double cpu_seconds = NAN; // user + system time of the whole child, all threads
  std::map<std::string, double> counters; // e.g. "factorizations", "iterations"
  bool ok = true;
  std::string error;
};

/// User + system seconds in `usage`: unlike wall time, not inflated by other jobs on a
/// shared machine (nor reduced by parallelism).
inline double processor_seconds(const rusage& usage)
{
  return double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec) + double(usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_stime.tv_usec);
}

/// Runs `work` in a forked child and measures its wall time and peak resident memory.
/// `work` may fill counters; they travel back through a pipe.
inline Measurement measure_in_child(const std::function<void(std::map<std::string, double>&)>& work)
{
  int fd[2];
  Measurement m;
  if(::pipe(fd) != 0)
  {
    m.ok = false;
    m.error = "pipe failed";
    return m;
  }
  const pid_t pid = ::fork();
  if(pid == 0)
  {
    ::close(fd[0]);
    std::map<std::string, double> counters;
    std::string message;
    int code = 0;
    const auto start = std::chrono::steady_clock::now();
    try
    {
      work(counters);
    }
    catch(const std::exception& e)
    {
      message = e.what();
      code = 1;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream out;
    out << std::setprecision(17) << seconds << '\n' << counters.size() << '\n';
    for(const auto& c : counters) out << c.first << ' ' << c.second << '\n';
    out << message << '\n';
    const std::string s = out.str();
    ssize_t written = ::write(fd[1], s.data(), s.size());
    (void)written;
    ::close(fd[1]);
    ::_exit(code);
  }
  ::close(fd[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while((n = ::read(fd[0], buffer, sizeof buffer)) > 0) text.append(buffer, std::size_t(n));
  ::close(fd[0]);
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  m.peak_mib = usage.ru_maxrss / 1024.0;
  m.cpu_seconds = processor_seconds(usage);
  std::istringstream in(text);
  std::size_t count = 0;
  in >> m.seconds >> count;
  for(std::size_t i = 0; i < count; ++i)
  {
    std::string key;
    double value;
    in >> key >> value;
    m.counters[key] = value;
  }
  std::getline(in >> std::ws, m.error);
  m.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if(!m.ok && m.error.empty()) m.error = "child failed";
  return m;
}

/// Runs another program as a whole process (its output discarded) and measures it.
inline Measurement measure_process(const std::vector<std::string>& argv, const std::string& directory = ".")
{
  Measurement m;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if(pid == 0)
  {
    if(::chdir(directory.c_str()) != 0) ::_exit(127);
    std::FILE* null = std::freopen("/dev/null", "w", stdout);
    (void)null;
    std::vector<char*> args;
    for(const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.peak_mib = usage.ru_maxrss / 1024.0;
  m.cpu_seconds = processor_seconds(usage);
  m.counters["cpu_s"] = m.cpu_seconds;
  m.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if(!m.ok) m.error = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  return m;
}

/// The current resident memory of this process in MiB. A child forked from it starts with
/// these pages, and Linux carries a process's peak across exec: every measured peak
/// includes the launcher's resident memory at the time of the fork.
inline double resident_mib()
{
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if(!f) return NAN;
  long size = 0, resident = 0;
  const int read = std::fscanf(f, "%ld %ld", &size, &resident);
  std::fclose(f);
  return read == 2 ? double(resident) * double(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0) : NAN;
}

/// The numbers of a JSON document (such as qiso's report.json) by their dotted paths,
/// e.g. "seconds.layout" or "cones.detection.seconds"; strings, booleans and arrays are
/// skipped.
class Json_numbers
{
public:
  explicit Json_numbers(const std::string& text) : text_(text)
  {
    skip_space();
    if(at_ < text_.size()) value("");
  }
  static Json_numbers from_file(const std::string& path)
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return Json_numbers(ss.str());
  }
  /// The number at `path`, NaN when there is none.
  double operator()(const std::string& path) const
  {
    const auto it = numbers_.find(path);
    return it == numbers_.end() ? NAN : it->second;
  }

private:
  void skip_space()
  {
    while(at_ < text_.size() && std::isspace((unsigned char)text_[at_])) ++at_;
  }
  std::string string_token()
  {
    std::string s;
    ++at_; // opening quote
    while(at_ < text_.size() && text_[at_] != '"')
    {
      if(text_[at_] == '\\' && at_ + 1 < text_.size()) ++at_;
      s += text_[at_++];
    }
    ++at_; // closing quote
    return s;
  }
  void value(const std::string& path)
  {
    skip_space();
    if(at_ >= text_.size()) return;
    const char c = text_[at_];
    if(c == '{' || c == '[')
    {
      const char close = c == '{' ? '}' : ']';
      ++at_;
      for(std::size_t index = 0;; ++index)
      {
        skip_space();
        if(at_ >= text_.size()) return;
        if(text_[at_] == close)
        {
          ++at_;
          return;
        }
        if(text_[at_] == ',')
        {
          ++at_;
          skip_space();
        }
        std::string key = std::to_string(index);
        if(c == '{')
        {
          key = string_token();
          skip_space();
          ++at_; // ':'
        }
        value(path.empty() ? key : path + "." + key);
      }
    }
    if(c == '"')
    {
      string_token();
      return;
    }
    const std::size_t begin = at_;
    while(at_ < text_.size() && !std::strchr(",}] \t\r\n", text_[at_])) ++at_;
    const std::string token = text_.substr(begin, at_ - begin);
    char* end = nullptr;
    const double number = std::strtod(token.c_str(), &end);
    if(!token.empty() && end && *end == '\0') numbers_[path] = number;
  }

  std::string text_;
  std::size_t at_ = 0;
  std::map<std::string, double> numbers_;
};

/// Rows of results, printed as an aligned table at the end.
class Table
{
public:
  void add(const std::string& section, const std::string& what, int triangles, const Measurement& m,
           const std::string& note = "")
  {
    rows_.push_back({section, what, triangles, m, note});
  }
  /// A derived figure (a ratio or an exponent) with no time of its own.
  void add_figure(const std::string& section, const std::string& what, double value, const std::string& note = "")
  {
    figures_.push_back({section, what, value, note});
  }

  /// The measurement named `what` in `section` at `triangles`, if any.
  const Measurement* find(const std::string& section, const std::string& what, int triangles) const
  {
    for(const Row& r : rows_)
      if(r.section == section && r.what == what && r.triangles == triangles) return &r.m;
    return nullptr;
  }

  /// Least-squares slope of log(seconds) against log(triangles) for one measured series.
  double scaling_exponent(const std::string& section, const std::string& what) const
  {
    std::vector<double> x, y;
    for(const Row& r : rows_)
      if(r.section == section && r.what == what && r.m.ok && r.m.seconds > 0)
      {
        x.push_back(std::log(double(r.triangles)));
        y.push_back(std::log(r.m.seconds));
      }
    if(x.size() < 2) return NAN;
    double mx = 0, my = 0;
    for(std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / x.size();
    double sxy = 0, sxx = 0;
    for(std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    return sxy / sxx;
  }

  void print(std::ostream& os) const
  {
    os << std::left << std::setw(12) << "section" << std::setw(44) << "what" << std::right << std::setw(10)
       << "triangles" << std::setw(11) << "seconds" << std::setw(11) << "peak MiB" << "  counters / note\n";
    for(const Row& r : rows_)
    {
      os << std::left << std::setw(12) << r.section << std::setw(44) << r.what << std::right << std::setw(10)
         << r.triangles << std::setw(11) << std::fixed << std::setprecision(3) << r.m.seconds << std::setw(11)
         << std::setprecision(1) << r.m.peak_mib << "  ";
      for(const auto& c : r.m.counters) os << c.first << '=' << c.second << ' ';
      if(!r.m.ok) os << "FAILED: " << r.m.error << ' ';
      os << r.note << '\n';
    }
    for(const Figure& f : figures_)
      os << std::left << std::setw(12) << f.section << std::setw(44) << f.what << std::right << std::setw(10) << ""
         << std::setw(11) << std::setprecision(3) << f.value << std::setw(11) << "" << "  " << f.note << '\n';
    os.unsetf(std::ios::floatfield);
  }

private:
  struct Row
  {
    std::string section, what;
    int triangles;
    Measurement m;
    std::string note;
  };
  struct Figure
  {
    std::string section, what;
    double value;
    std::string note;
  };
  std::vector<Row> rows_;
  std::vector<Figure> figures_;
};

using Section_function = std::function<void(const Config&, Table&)>;

inline std::vector<std::pair<std::string, Section_function>>& sections()
{
  static std::vector<std::pair<std::string, Section_function>> all;
  return all;
}

/// Declared at namespace scope in a section header: `inline Register_section r("name", fn);`
struct Register_section
{
  Register_section(const std::string& name, Section_function f) { sections().emplace_back(name, std::move(f)); }
};

} // namespace qiso_benchmark

#endif // QISO_BENCHMARK_SUPPORT_H
