// Two kinds of failure (style.md): bad user input throws InputError (exit 2); a broken
// internal invariant is a PANOMAP_CHECK that throws InternalError with the location (exit 1).
#pragma once
#include <sstream>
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

// Both sides of a failed comparison, printed as pbrt's CHECK_EQ does.
template <typename A, typename B>
[[noreturn]] void check_compare_failed(const char* a_expr, const char* op, const char* b_expr,
                                       const A& a, const B& b, const char* file, int line) {
  std::ostringstream os;
  os << a_expr << " = " << a << ", " << b_expr << " = " << b;
  check_failed((std::string(a_expr) + " " + op + " " + b_expr).c_str(), file, line, os.str());
}

}  // namespace panomap

#define PANOMAP_CHECK_OP(a, op, b)                                                              \
  do {                                                                                          \
    const auto& panomap_a_ = (a);                                                               \
    const auto& panomap_b_ = (b);                                                               \
    if (!(panomap_a_ op panomap_b_))                                                            \
      ::panomap::check_compare_failed(#a, #op, #b, panomap_a_, panomap_b_, __FILE__, __LINE__); \
  } while (false)
#define PANOMAP_CHECK_EQ(a, b) PANOMAP_CHECK_OP(a, ==, b)
#define PANOMAP_CHECK_NE(a, b) PANOMAP_CHECK_OP(a, !=, b)
#define PANOMAP_CHECK_LT(a, b) PANOMAP_CHECK_OP(a, <, b)
#define PANOMAP_CHECK_LE(a, b) PANOMAP_CHECK_OP(a, <=, b)
#define PANOMAP_CHECK_GT(a, b) PANOMAP_CHECK_OP(a, >, b)
#define PANOMAP_CHECK_GE(a, b) PANOMAP_CHECK_OP(a, >=, b)

#define PANOMAP_CHECK(cond) ((cond) ? (void)0 : ::panomap::check_failed(#cond, __FILE__, __LINE__))
#define PANOMAP_CHECK_MSG(cond, msg) \
  ((cond) ? (void)0 : ::panomap::check_failed(#cond, __FILE__, __LINE__, (msg)))
