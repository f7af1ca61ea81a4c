// Output of the project's programs, with nothing lost silently: every write,
// flush and close is checked (a full disk is an error naming the file, never
// a truncated file and exit status 0), a file is written under NAME.partial
// and renamed to NAME once closed (an interrupted run leaves nothing that
// looks complete), an output directory is proved writable before any
// computation, and main() goes through run_program(), which turns errors
// into a message and a nonzero exit status. A program whose long loops call
// check_interrupt() calls stop_cleanly_on_interrupt() first: SIGINT/SIGTERM
// then end it between steps, with a message, by that signal.
#pragma once

#include <csignal>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>

#include "options.hpp"

namespace cli {

// The signal that asked the program to stop (0: none yet).
inline volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" inline void record_interrupt(int signal) {
  interrupt_signal = signal;
  std::signal(signal, SIG_DFL);  // a second one ends the program at once
}

// A run stopped by SIGINT or SIGTERM (run_program reports it).
struct Interrupted : std::runtime_error {
  int signal;
  explicit Interrupted(int s)
      : std::runtime_error(std::string("interrupted by ") + (s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal") +
                           ": files not complete are left as NAME.partial"),
        signal(s) {}
};

// Throws Interrupted once a SIGINT or SIGTERM has arrived: called between time steps.
inline void check_interrupt() {
  if (interrupt_signal != 0) throw Interrupted(interrupt_signal);
}

// SIGINT and SIGTERM recorded for check_interrupt() instead of ending the
// program at once (only for a program whose loops call it: another would
// not stop at all).
inline void stop_cleanly_on_interrupt() {
  std::signal(SIGINT, record_interrupt);
  std::signal(SIGTERM, record_interrupt);
}

// A file written with printf-style calls under PATH.partial, renamed to PATH
// by close() (left as PATH.partial when the program stops before); "-" is
// standard output. A PATH that exists as something other than a regular file
// (a device such as /dev/null, a pipe, a symbolic link) is written in place:
// renaming onto it would replace it.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
    if (path_ == "-") {
      file_ = stdout;
      return;
    }
    std::error_code ec;
    const auto status = std::filesystem::symlink_status(path_, ec);
    renamed_ = status.type() == std::filesystem::file_type::not_found ||
               status.type() == std::filesystem::file_type::regular;
    // An earlier run's file goes now: a run stopped before close() leaves NAME.partial, never an old NAME.
    if (renamed_) std::remove(path_.c_str());
    file_ = std::fopen(written_path().c_str(), "w");
    if (!file_) fail("cannot open for writing");
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() {
    if (file_ && file_ != stdout) std::fclose(file_);  // only reached on an error path: nothing to report
  }

  const std::string& path() const noexcept { return path_; }

#if defined(__GNUC__) || defined(__clang__)
  __attribute__((format(printf, 2, 3)))
#endif
  void print(const char* format, ...) {
    std::va_list args;
    va_start(args, format);
    const int written = std::vfprintf(file_, format, args);
    va_end(args);
    if (written < 0) fail("write failed");
  }

  // Flushes and closes; an error here (ENOSPC from the last buffer, say) is thrown.
  void close() {
    if (!file_) return;
    std::FILE* f = file_;
    file_ = nullptr;
    const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
    const int saved = errno;
    const bool closed = f == stdout || std::fclose(f) == 0;
    if (!flushed) {
      errno = saved;
      fail("write failed");
    }
    if (!closed) fail("close failed");
    if (f != stdout && renamed_ && std::rename(written_path().c_str(), path_.c_str()) != 0)
      fail("cannot rename the finished file");
  }

  // Where the file is while it is written.
  std::string written_path() const { return renamed_ ? path_ + ".partial" : path_; }

 private:
  [[noreturn]] void fail(const char* what) const {
    const int e = errno;
    throw std::runtime_error((path_ == "-" ? std::string("standard output") : path_) + ": " + what +
                             (e ? std::string(": ") + std::strerror(e) : std::string()));
  }

  std::string path_;
  bool renamed_ = false;  // written as PATH.partial, renamed when closed
  std::FILE* file_ = nullptr;
};

// Creates `dir` (and its parents) if needed and proves that a file can be
// written, flushed and removed there, before any computation.
inline void require_writable_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error("output directory " + dir + " cannot be created: " +
                             (ec ? ec.message() : std::string("not a directory")));
  const std::string probe = dir + "/.write_test_" + std::to_string(::getpid());
  try {
    OutputFile f(probe);
    f.print("ok\n");
    f.close();
  } catch (const std::exception& e) {
    std::remove(probe.c_str());
    std::remove((probe + ".partial").c_str());
    throw std::runtime_error("output directory " + dir + " cannot be written (" + e.what() + ")");
  }
  std::remove(probe.c_str());
}

// Runs a program's body: --help and usage errors (status 2) and other errors
// (status 1) become messages on standard error; standard output is flushed
// and checked before a successful exit.
template <class Body>
int run_program(const char* program, Body&& body) {
  try {
    const int status = body();
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "%s: standard output: write failed: %s\n", program, std::strerror(errno));
      return 1;
    }
    return status;
  } catch (const Interrupted& e) {  // the outputs closed as they stood: now end by the signal, as the caller asked
    std::fflush(stdout);
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    std::signal(e.signal, SIG_DFL);
    std::raise(e.signal);
    return 128 + e.signal;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program, e.what(), program);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace cli
