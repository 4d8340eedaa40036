// Non-throwing file tests: a name that is too long or unreadable is simply "not there", which
// the caller reports as bad input (std::filesystem's throwing overloads would escape as an
// internal error; found by fuzzing the style parser).
#pragma once
#include <filesystem>

namespace panomap {

inline bool is_file(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}
inline bool is_dir(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p, ec);
}

// The running program's file (/proc/self/exe; empty where there is none).
std::filesystem::path program_path();
// The install prefix the program runs from: <prefix>/bin/panomap-core -> <prefix>, wherever
// the prefix is. Its data and modules lie below it.
std::filesystem::path install_prefix();

}  // namespace panomap
