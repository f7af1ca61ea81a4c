// Output of the project's programs, with nothing lost silently: every write,
// flush and close is checked (a full disk is an error naming the file, never
// a truncated file and exit status 0), an output directory is proved
// writable before any computation, and main() goes through run_program(),
// which turns errors into a message and a nonzero exit status.
#pragma once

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

// A file written with printf-style calls; "-" is standard output.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
    if (path_ == "-") {
      file_ = stdout;
      return;
    }
    file_ = std::fopen(path_.c_str(), "w");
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
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    const int e = errno;
    throw std::runtime_error((path_ == "-" ? std::string("standard output") : path_) + ": " + what +
                             (e ? std::string(": ") + std::strerror(e) : std::string()));
  }

  std::string path_;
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
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program, e.what(), program);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace cli
