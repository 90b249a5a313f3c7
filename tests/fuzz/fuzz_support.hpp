#pragma once
// Shared by the fuzz targets: the input as a file (the readers take paths, as users call them),
// and the one rule every reader keeps: bad input ends in a tooluse::Error, nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "tooluse/core/error.hpp"

namespace tooluse::fuzz {

/// A path of this process's own (libFuzzer's -jobs and -fork run several) with the extension the
/// reader dispatches on.
inline std::string input_path(std::string_view extension) {
  static const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
  return (dir / ("tooluse_fuzz_" + std::to_string(getpid()) + std::string(extension))).string();
}

inline std::string write_input(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  const std::string path = input_path(extension);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
  return path;
}

/// Runs a read; a tooluse::Error is the expected answer to bad input and is dropped, anything
/// else (another exception type, a crash, a sanitizer report) is a finding. An error message
/// must be one line: it is what the user sees.
template <class Read>
void expect_only_tooluse_errors(Read&& read) {
  try {
    read();
  } catch (const tooluse::Error& e) {
    const std::string_view what = e.what();
    if (what.empty() || what.find('\n') != std::string_view::npos) {
      std::fprintf(stderr, "error message is empty or spans lines: '%s'\n", e.what());
      std::abort();
    }
  }
}

/// A property a successful read must have.
inline void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "fuzz property broken: %s\n", what);
  std::abort();
}

}  // namespace tooluse::fuzz
