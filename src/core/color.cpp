#include "core/color.h"

#include <cstdio>

namespace panomap {

bool parse_hex_color(const std::string& text, Rgb& out) {
  if (text.size() != 7 || text[0] != '#') return false;
  unsigned v = 0;
  for (size_t i = 1; i < 7; ++i) {
    char c = text[i];
    unsigned d;
    if (c >= '0' && c <= '9')
      d = unsigned(c - '0');
    else if (c >= 'a' && c <= 'f')
      d = unsigned(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F')
      d = unsigned(c - 'A' + 10);
    else
      return false;
    v = v * 16 + d;
  }
  out = {((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f};
  return true;
}

std::string to_hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", to_u8(c.r), to_u8(c.g), to_u8(c.b));
  return buf;
}

}  // namespace panomap
