// `panomap`: starts the program, panomap-core beside it, with glibc's malloc asking for huge
// pages (issue 44). glibc reads its tunables only when a process starts, so they are set
// here, in a program that loads no library but the C one; panomap-core itself loads 150
// (GDAL's, Pango's, Embree's), and restarting it would pay that twice.
//
// With glibc.malloc.hugetlb=1 the memory malloc maps (GDAL's warp buffers, the stages'
// containers) comes in 2 MB pages: one fault where there were 512, and on a virtual machine a
// fault is dear. The poster took 0.9 s less with it (the DEM's warp 0.86 -> 0.45 s), the
// preview 0.17 s less; the pixels are the same. A user's own GLIBC_TUNABLES stands, and
// glibc that does not know the tunable ignores it.
#include <unistd.h>

#include <string.h>  // memrchr
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// Only the C library, so that this program starts in a millisecond (no libstdc++ to load).
int main(int, char** argv) {
  static const char kCore[] = "panomap-core";
  char core[PATH_MAX + sizeof kCore];
  const ssize_t n = readlink("/proc/self/exe", core, PATH_MAX);
  const char* slash = n > 0 ? static_cast<const char*>(memrchr(core, '/', size_t(n))) : nullptr;
  if (slash) std::memcpy(core + (slash + 1 - core), kCore, sizeof kCore);
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (!tunables || !std::strstr(tunables, "glibc.malloc.hugetlb")) {
    static const char kHuge[] = "glibc.malloc.hugetlb=1";
    const size_t len = tunables ? std::strlen(tunables) : 0;
    char* v = static_cast<char*>(std::malloc(len + sizeof kHuge + 1));
    if (v) {
      std::snprintf(v, len + sizeof kHuge + 1, "%s%s%s", len ? tunables : "", len ? ":" : "",
                    kHuge);
      setenv("GLIBC_TUNABLES", v, 1);
    }
  }
  if (slash)
    execv(core, argv);
  else
    execvp(kCore, argv);  // no /proc: the PATH's
  std::fprintf(stderr, "panomap: internal error: could not start %s (%s); reinstall panomap\n",
               slash ? core : kCore, std::strerror(errno));
  return 1;
}
