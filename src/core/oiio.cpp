#include "core/oiio.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include "core/check.h"
#include "core/fs.h"

namespace panomap::oiio {
namespace fs = std::filesystem;
namespace {

const Api& open_module() {
  std::vector<fs::path> tried;
  if (const char* env = std::getenv("PANOMAP_OIIO_MODULE"); env && *env) {
    tried.emplace_back(env);
  } else {
    // A build folder: beside the program. Installed: <prefix>/lib/<arch>/panomap.
    tried.push_back(program_path().parent_path() / "panomap-oiio.so");
    tried.push_back(install_prefix() / PANOMAP_INSTALL_LIBDIR / "panomap" / "panomap-oiio.so");
  }
  std::string why;
  for (const fs::path& p : tried) {
    if (!is_file(p)) continue;
    // RTLD_LOCAL: OpenImageIO's symbols stay the module's, none binds over the program's.
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      why = dlerror();
      break;
    }
    using Entry = const Api* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "panomap_oiio_api"));
    const Api* a = entry ? entry() : nullptr;
    if (!a || a->abi != kAbi) {
      why = p.string() + " is from another version of panomap";
      break;
    }
    return *a;  // never closed: its functions are used until the process ends
  }
  if (why.empty()) {
    why = "not found at " + tried.front().string();
    for (size_t i = 1; i < tried.size(); ++i) why += " nor " + tried[i].string();
  }
  throw InternalError("OpenImageIO's module panomap-oiio.so could not be opened (" + why +
                      "); reinstall panomap");
}

}  // namespace

const Api& api() {
  static const Api& a = open_module();  // C++ makes the first call's initialisation thread-safe
  return a;
}

}  // namespace panomap::oiio
