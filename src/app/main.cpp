#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "app/cli.h"

namespace {

// glibc's malloc advises huge pages (2 MB) for the memory it maps when its tunable
// glibc.malloc.hugetlb is 1, and it reads the tunables only when a program starts. A run maps
// and frees gigabytes of buffers (GDAL's warp chunks, the surface, the stages' pictures); with
// 4 KB pages each one costs a page fault per 4 KB, which on a virtual machine is dear: the
// poster took 0.86x the time with it, the DEM's warp half (issue 44). So the program starts
// itself once more with the tunable set, unless it is set already (by that start, or by the
// user, whose choice stands). Where it cannot (no /proc), it goes on as it is.
void with_huge_malloc_pages(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  const std::string before = tunables ? tunables : "";
  const std::string with =
      before.empty() ? "glibc.malloc.hugetlb=1" : before + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", with.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  if (tunables)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

}  // namespace

// No exception escapes main (issue 43): run_cli turns bad input into exit 2 and its own
// failures into exit 1; whatever is left (a logger that cannot be made, say) is one line too.
int main(int argc, char** argv) {
  with_huge_malloc_pages(argv);
  try {
    return panomap::run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "panomap: internal error: %s\n", e.what());
  } catch (...) {
    std::fputs("panomap: internal error\n", stderr);
  }
  return 1;
}
