#include "trocar/bench/assets.h"

#include <cstdlib>
#include <fstream>

namespace trocar::bench {

std::string asset_path(const std::string& relative) {
  if (const char* env = std::getenv("TROCAR_SOURCE_DIR"); env && *env)
    return std::string(env) + "/" + relative;
#ifdef TROCAR_SOURCE_DIR
  {
    const std::string p = std::string(TROCAR_SOURCE_DIR) + "/" + relative;
    if (std::ifstream(p).good()) return p;
  }
#endif
  std::string prefix;
  for (int up = 0; up < 5; ++up) {
    const std::string p = prefix + relative;
    if (std::ifstream(p).good()) return p;
    prefix += "../";
  }
  return relative;
}

}  // namespace trocar::bench
