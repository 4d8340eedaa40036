#include "core/check.h"

namespace panomap {

void check_failed(const char* expr, const char* file, int line, const std::string& detail) {
  std::string msg = std::string("internal error: check failed: ") + expr + " at " + file + ":" +
                    std::to_string(line);
  if (!detail.empty()) msg += " (" + detail + ")";
  throw InternalError(msg);
}

}  // namespace panomap
