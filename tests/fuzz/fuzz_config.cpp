// libFuzzer target: scene/style TOML parsing through the key registry. Any input must either
// apply or throw InputError; nothing else (no crash, no other exception).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "app/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/panomap_fuzz_config_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  panomap::Config c;
  try {
    panomap::apply_file(c, path);
  } catch (const panomap::InputError&) {
  }
  // The same bytes as a --set value.
  try {
    panomap::apply_set(c,
                       "camera.tilt_deg=" + std::string(reinterpret_cast<const char*>(data), size));
  } catch (const panomap::InputError&) {
  }
  return 0;
}
