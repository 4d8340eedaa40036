// A minimal JSON writer for the --stats report (objects, arrays, numbers, strings).
#pragma once
#include <fmt/format.h>
#include <cmath>
#include <string>
#include <vector>

namespace panomap {

class Json {
 public:
  Json& begin_object(const std::string& key = {}) {
    open(key, '{');
    return *this;
  }
  Json& begin_array(const std::string& key = {}) {
    open(key, '[');
    return *this;
  }
  Json& end() {
    char c = stack_.back() == '{' ? '}' : ']';
    stack_.pop_back();
    first_.pop_back();
    out_ += c;
    return *this;
  }
  Json& value(const std::string& key, double v) {
    prefix(key);
    out_ += std::isfinite(v) ? fmt::format("{:.6g}", v) : "null";
    return *this;
  }
  Json& value(const std::string& key, int64_t v) {
    prefix(key);
    out_ += std::to_string(v);
    return *this;
  }
  Json& value(const std::string& key, int v) { return value(key, int64_t(v)); }
  Json& value(const std::string& key, const std::string& v) {
    prefix(key);
    out_ += quote(v);
    return *this;
  }
  Json& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  const std::string& str() const { return out_; }
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') {
        q += '\\';
        q += ch;
      } else if (static_cast<unsigned char>(ch) < 0x20)
        q += fmt::format("\\u{:04x}", int(ch));
      else
        q += ch;
    }
    return q + "\"";
  }

 private:
  void prefix(const std::string& key) {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
    }
    if (!key.empty() && !stack_.empty() && stack_.back() == '{') out_ += quote(key) + ":";
  }
  void open(const std::string& key, char c) {
    prefix(key);
    out_ += c;
    stack_.push_back(c);
    first_.push_back(true);
  }
  std::string out_;
  std::vector<char> stack_;
  std::vector<bool> first_;
};

}  // namespace panomap
