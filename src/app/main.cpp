#include <cstdio>
#include <exception>

#include "app/cli.h"

// No exception escapes main (issue 43): run_cli turns bad input into exit 2 and its own
// failures into exit 1; whatever is left (a logger that cannot be made, say) is one line too.
int main(int argc, char** argv) {
  try {
    return panomap::run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "panomap: internal error: %s\n", e.what());
  } catch (...) {
    std::fputs("panomap: internal error\n", stderr);
  }
  return 1;
}
