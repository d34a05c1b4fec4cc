// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// All-or-nothing output: files are written into a hidden staging directory next to the
// output directory and moved into place only when the whole run succeeded.
//
// A run that fails leaves no file of its own and no staging directory behind, whatever
// the failure:
// - an exception (from a writer or from any later stage) unwinds through the destructor,
//   which removes the staging directory;
// - a terminating signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGABRT from an uncaught
//   exception or a failed assertion, SIGSEGV, SIGBUS, SIGFPE, SIGILL) runs a handler that
//   unlinks the staged files and the staging directory with async-signal-safe calls only,
//   then lets the signal take its usual effect (termination, core dump or a sanitizer's
//   report) so the exit status still tells what happened;
// - the move into OUTDIR runs with the asynchronous signals blocked in the committing
//   thread, so an interrupt arrives either before it (nothing written) or after it (the
//   complete output); a signal taken by another thread (a worker) during the move, or a
//   move that fails half way, removes the files already moved again.
// Only SIGKILL and power loss can leave the staging directory behind; it is hidden and
// named after the process id, and a later run with the same OUTDIR removes leftovers of
// processes that no longer exist.

#ifndef QISO_OUTPUT_FILES_H
#define QISO_OUTPUT_FILES_H

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <signal.h>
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

namespace internal {

// What the signal handler removes: fixed-size storage, filled with signals blocked, read
// by the handler with async-signal-safe calls only.
struct Staging_cleanup
{
  static constexpr int max_files = 64;
  static constexpr int max_path = 4096;
  char directory[max_path] = {0};
  char files[max_files][max_path] = {{0}};
  volatile sig_atomic_t file_count = 0;
  // During commit(): the destinations in OUTDIR, counted before each move, and OUTDIR
  // itself when this run created it.
  char moved[max_files][max_path] = {{0}};
  volatile sig_atomic_t moved_count = 0;
  char created_directory[max_path] = {0};
  volatile sig_atomic_t remove_created_directory = 0;
  volatile sig_atomic_t active = 0;
};

inline Staging_cleanup& staging_cleanup()
{
  static Staging_cleanup cleanup;
  return cleanup;
}

inline const std::vector<int>& cleanup_signals()
{
  static const std::vector<int> signals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGABRT,
                                           SIGSEGV, SIGBUS, SIGFPE, SIGILL};
  return signals;
}

inline struct sigaction* previous_actions()
{
  static struct sigaction actions[NSIG];
  return actions;
}

inline void remove_staging_now() noexcept
{
  Staging_cleanup& c = staging_cleanup();
  if(!c.active) return;
  for(int i = 0; i < c.moved_count; ++i) ::unlink(c.moved[i]);
  for(int i = 0; i < c.file_count; ++i) ::unlink(c.files[i]);
  ::rmdir(c.directory);
  if(c.remove_created_directory) ::rmdir(c.created_directory);
  c.active = 0;
}

extern "C" inline void qiso_staging_signal_handler(int sig, siginfo_t* info, void*)
{
  const int saved_errno = errno;
  remove_staging_now();
  // Restore what was there before (the default action, or a sanitizer's handler) and let
  // the signal act: a fault raised by the hardware re-runs the faulting instruction when
  // the handler returns; any other signal is raised again.
  ::sigaction(sig, &previous_actions()[sig], nullptr);
  const bool hardware_fault =
    (sig == SIGSEGV || sig == SIGBUS || sig == SIGFPE || sig == SIGILL) && info != nullptr && info->si_code > 0;
  if(!hardware_fault) ::raise(sig);
  errno = saved_errno;
}

/// Blocks the asynchronous terminating signals for its lifetime.
class Signal_block
{
public:
  Signal_block()
  {
    sigset_t set;
    sigemptyset(&set);
    for(int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, s);
    ::sigprocmask(SIG_BLOCK, &set, &old_);
  }
  ~Signal_block() { ::sigprocmask(SIG_SETMASK, &old_, nullptr); }
  Signal_block(const Signal_block&) = delete;
  Signal_block& operator=(const Signal_block&) = delete;

private:
  sigset_t old_;
};

inline bool copy_path(char* target, const std::string& path)
{
  if(path.size() + 1 > std::size_t(Staging_cleanup::max_path)) return false;
  std::memcpy(target, path.c_str(), path.size() + 1);
  return true;
}

} // namespace internal

class Output_files
{
public:
  /// Prepares a run writing into `directory`. Only one Output_files may be alive at a time
  /// in a process (the signal handler knows one staging directory).
  explicit Output_files(std::filesystem::path directory) : directory_(std::move(directory))
  {
    namespace fs = std::filesystem;
    fs::path absolute = fs::absolute(directory_).lexically_normal();
    if(absolute.filename().empty()) absolute = absolute.parent_path();
    const std::string prefix = "." + absolute.filename().string() + ".qiso-staging-";
    staging_ = absolute.parent_path() / (prefix + std::to_string(::getpid()));
    remove_stale_staging(absolute.parent_path(), prefix);

    internal::Signal_block block;
    internal::Staging_cleanup& c = internal::staging_cleanup();
    if(c.active) throw std::logic_error("qiso: two Output_files alive at the same time");
    if(!internal::copy_path(c.directory, staging_.string()))
      throw std::runtime_error("output directory path too long: '" + directory_.string() + "'");
    c.file_count = 0;
    c.moved_count = 0;
    c.remove_created_directory = 0;
    c.active = 1;
    struct sigaction action{};
    action.sa_sigaction = &internal::qiso_staging_signal_handler;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_SIGINFO | SA_RESETHAND | SA_NODEFER;
    for(int s : internal::cleanup_signals()) ::sigaction(s, &action, &internal::previous_actions()[s]);
    installed_ = true;
  }
  Output_files(const Output_files&) = delete;
  Output_files& operator=(const Output_files&) = delete;
  ~Output_files()
  {
    discard();
    internal::Signal_block block;
    if(installed_)
      for(int s : internal::cleanup_signals()) ::sigaction(s, &internal::previous_actions()[s], nullptr);
    internal::staging_cleanup().active = 0;
  }

  const std::filesystem::path& directory() const { return directory_; }
  const std::filesystem::path& staging_directory() const { return staging_; }

  /// Writes one file through `writer` into the staging area; throws when it fails. Several
  /// threads may write files of different names at once.
  void write(const std::string& name, const std::function<void(std::ostream&)>& writer)
  {
    namespace fs = std::filesystem;
    if(name.empty() || name.find('/') != std::string::npos || name[0] == '.')
      throw std::logic_error("qiso: invalid output file name '" + name + "'");
    const fs::path path = staging_ / name;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      register_staged(path);
      std::error_code ec;
      fs::create_directories(staging_, ec);
      if(ec)
        throw std::runtime_error("cannot create output directory next to '" + directory_.string() + "': " + ec.message());
    }
    {
      std::ofstream out(path, std::ios::binary);
      if(!out) throw std::runtime_error("cannot write '" + (directory_ / name).string() + "': " + std::strerror(errno));
      writer(out);
      out.flush();
      if(!out) throw std::runtime_error("writing '" + (directory_ / name).string() + "' failed");
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    staged_.insert(name);
  }

  /// Moves every staged file into the output directory, all or none.
  void commit()
  {
    namespace fs = std::filesystem;
    internal::Signal_block block;
    internal::Staging_cleanup& c = internal::staging_cleanup();
    std::error_code ec;
    const bool existed = fs::exists(directory_, ec);
    const fs::path absolute_directory = fs::absolute(directory_);
    if(!existed && internal::copy_path(c.created_directory, absolute_directory.string()))
      c.remove_created_directory = 1;
    fs::create_directories(directory_, ec);
    if(ec)
    {
      c.remove_created_directory = 0;
      throw std::runtime_error("cannot create output directory '" + directory_.string() + "': " + ec.message());
    }
    std::vector<std::string> moved;
    int slot = 0;
    for(const std::string& name : staged_)
    {
      if(!internal::copy_path(c.moved[slot], (absolute_directory / name).string()))
        throw std::logic_error("qiso: output path too long");
      c.moved_count = ++slot;
      fs::rename(staging_ / name, directory_ / name, ec);
      if(ec)
      {
        const std::string reason = ec.message();
        for(const std::string& m : moved) fs::remove(directory_ / m, ec);
        if(!existed) fs::remove(directory_, ec);
        c.moved_count = 0;
        c.remove_created_directory = 0;
        throw std::runtime_error("cannot move '" + name + "' into '" + directory_.string() + "': " + reason);
      }
      moved.push_back(name);
    }
    // Complete: from here on a signal removes nothing of OUTDIR.
    c.moved_count = 0;
    c.remove_created_directory = 0;
    for(const std::string& name : known_output_files())
      if(!staged_.count(name)) fs::remove(directory_ / name, ec);
    staged_.clear();
    discard();
  }

  /// Removes the staging area and everything in it.
  void discard() noexcept
  {
    internal::Signal_block block;
    std::error_code ec;
    std::filesystem::remove_all(staging_, ec);
    staged_.clear();
    internal::staging_cleanup().file_count = 0;
  }

private:
  void register_staged(const std::filesystem::path& path)
  {
    internal::Signal_block block;
    internal::Staging_cleanup& c = internal::staging_cleanup();
    for(int i = 0; i < c.file_count; ++i)
      if(path.string() == c.files[i]) return;
    if(c.file_count >= internal::Staging_cleanup::max_files ||
       !internal::copy_path(c.files[c.file_count], path.string()))
      throw std::logic_error("qiso: too many or too long output file names");
    c.file_count = c.file_count + 1;
  }

  // Staging directories of earlier qiso processes that were killed (SIGKILL) and no
  // longer exist.
  static void remove_stale_staging(const std::filesystem::path& parent, const std::string& prefix) noexcept
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    for(fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec))
    {
      const std::string name = it->path().filename().string();
      if(name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string pid_text = name.substr(prefix.size());
      if(pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
      const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
      if(pid == long(::getpid())) continue;
      if(::kill(pid_t(pid), 0) == 0 || errno == EPERM) continue; // still running
      std::error_code remove_error;
      fs::remove_all(it->path(), remove_error);
    }
  }

  std::filesystem::path directory_, staging_;
  std::set<std::string> staged_;
  std::mutex mutex_; // of staged_ and the signal handler's list, for write()
  bool installed_ = false;
};

} // namespace qiso

#endif // QISO_OUTPUT_FILES_H
