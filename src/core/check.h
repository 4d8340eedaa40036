// Two kinds of failure (style.md): bad user input throws InputError (exit 2); a broken
// internal invariant is a PANOMAP_CHECK that throws InternalError with the location (exit 1).
#pragma once
#include <stdexcept>
#include <string>

namespace panomap {

// Bad input: the message names the file, key or value and says what would be right.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void check_failed(const char* expr, const char* file, int line,
                               const std::string& detail = {});

}  // namespace panomap

#define PANOMAP_CHECK(cond) ((cond) ? (void)0 : ::panomap::check_failed(#cond, __FILE__, __LINE__))
#define PANOMAP_CHECK_MSG(cond, msg) \
  ((cond) ? (void)0 : ::panomap::check_failed(#cond, __FILE__, __LINE__, (msg)))
