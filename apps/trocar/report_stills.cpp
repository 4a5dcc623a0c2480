// The session page's scene stills for `trocar report` (see report_stills.h): the scenario at rest,
// rendered offscreen from above and through the scope, with each view's world-to-pixel projection.
#include "report_stills.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "trocar/lua/scenario.h"
#include "trocar/session/scene_still.h"

namespace trocar::app {
namespace {

// the FNV-1a content hash a session stores as scenario_hash (session/src/session.cpp)
std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : ss.str()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// DATA/scenarios/**/NAME.lua outside scenarios/lib (Lua modules such as the benchmarks share the
// drill's name); the stored name is only compared with file names, never made into a path
std::vector<std::string> scenario_candidates(const std::string& data, const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path root = fs::path(data) / "scenarios";
  if (data.empty() || !fs::is_directory(root, ec)) return out;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec) && it->path().filename() == "lib" && it->path().parent_path() == root) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(ec) && it->path().extension() == ".lua" && it->path().stem().string() == name)
      out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Loaded {
  std::string path, error;
  std::unique_ptr<lua::Scenario> scenario;
};

metrics::StillProvider make_provider(const std::string& scene, const std::string& data_arg) {
  auto cache = std::make_shared<Loaded>();
  return [scene, data_arg, cache](const metrics::SessionInfo& s,
                                  const metrics::StillRequest& r) -> Result<metrics::SceneStill> {
    if (!cache->scenario && cache->error.empty()) {
      const std::string data =
          data_arg.empty() ? lua::find_data_root(std::filesystem::current_path().string()) : data_arg;
      const std::vector<std::string> files = scene.empty() ? scenario_candidates(data, s.scenario)
                                                           : std::vector<std::string>{scene};
      if (files.empty())
        cache->error = "no scenario file named '" + s.scenario + ".lua' under " +
                       (data.empty() ? std::string("a data folder (none found; pass --data DIR)") : data + "/scenarios") +
                       "; pass --scene FILE.lua";
      for (const std::string& f : files) {
        lua::LoadOptions opt;
        opt.data_root = data_arg;
        lua::LoadResult loaded = lua::load_scenario(f, opt);
        if (!loaded.ok()) {
          cache->error = f + ": " + (loaded.problems.empty() ? "cannot load" : loaded.problems.front().text());
          continue;
        }
        // a file found by name must declare that scenario; one given with --scene is taken as is
        if (scene.empty() && loaded.scenario->info.name != s.scenario) {
          cache->error = f + " declares scenario '" + loaded.scenario->info.name + "', not '" + s.scenario + "'";
          continue;
        }
        cache->path = f;
        cache->scenario = std::move(loaded.scenario);
        break;
      }
    }
    if (!cache->scenario) return make_error("scene", cache->error);
    session::StillView v;
    v.from_above = r.view == metrics::StillRequest::View::Above;
    v.centre = Vec3{r.centre[0], r.centre[1], r.centre[2]};
    v.height_m = r.height_m;
    v.width = r.width;
    v.height = r.height;
    auto img = session::render_scene_still(*cache->scenario, v);
    if (!img.ok()) return img.error();
    metrics::SceneStill out;
    out.png = std::move(img->png);
    out.width = img->width;
    out.height = img->height;
    out.world_to_pixel = img->world_to_pixel;
    const std::string file = std::filesystem::path(cache->path).filename().string();
    out.caption = file + " at rest (t = 0 s), " + (v.from_above ? "orthographic, from above" : "the scope's view");
    if (!s.scenario_hash.empty() && file_hash(cache->path) != s.scenario_hash)
      out.caption += "; this file changed since the session ran, so the scene may differ";
    return out;
  };
}

struct Install {
  Install() { report_stills() = &make_provider; }
} install;

}  // namespace
}  // namespace trocar::app
