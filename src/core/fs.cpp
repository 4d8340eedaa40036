#include "core/fs.h"

namespace panomap {
namespace fs = std::filesystem;

fs::path program_path() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec);
}

fs::path install_prefix() {
  fs::path prefix = program_path().parent_path();
  for (const auto& part : fs::path(PANOMAP_INSTALL_BINDIR))
    if (!part.empty()) prefix = prefix.parent_path();
  return prefix;
}

}  // namespace panomap
