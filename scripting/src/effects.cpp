// Effects registry and the built-in placeholder entries.
//
// The four effect names the scenario language knows are registered here with placeholder systems
// that only count their steps: the physical models arrive with the [effects] work, which replaces
// these factories through register_effect(). The registry and the "declared only" rule are what
// this file provides now.
#include "trocar/lua/effects.h"

#include <algorithm>
#include <mutex>

#include "trocar/lua/scenario.h"

namespace trocar::lua {

EffectSystem::~EffectSystem() = default;

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, EffectInfo> effects;
  std::map<std::string, std::uint64_t> constructed;
};

class PlaceholderEffect final : public EffectSystem {
 public:
  explicit PlaceholderEffect(std::string name) : name_(std::move(name)) {}
  const char* name() const override { return name_.c_str(); }
  void step(World&, double) override { ++steps_; }

 private:
  std::string name_;
  std::uint64_t steps_ = 0;
};

EffectInfo placeholder(const char* name, const char* summary, std::vector<std::string> settings) {
  EffectInfo info;
  info.name = name;
  info.summary = summary;
  info.settings = std::move(settings);
  const std::string n = name;
  info.factory = [n](const EffectSettings&) -> Result<std::unique_ptr<EffectSystem>> {
    return std::unique_ptr<EffectSystem>(std::make_unique<PlaceholderEffect>(n));
  };
  return info;
}

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    for (EffectInfo info :
         {placeholder("bleeding", "blood sources and pooling (placeholder until [effects])",
                      {"rate", "max_volume"}),
          placeholder("cautery", "burn damage and coagulation (placeholder until [effects])",
                      {"power"}),
          placeholder("smoke", "cautery smoke and visibility (placeholder until [effects])",
                      {"density", "decay"}),
          placeholder("irrigation", "irrigation and suction (placeholder until [effects])",
                      {"flow"})})
      reg->effects[info.name] = std::move(info);
    return reg;
  }();
  return *r;
}

}  // namespace

void register_effect(EffectInfo info) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const std::string name = info.name;
  r.effects[name] = std::move(info);
}

std::vector<std::string> effect_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, info] : r.effects) names.push_back(name);
  return names;
}

const EffectInfo* find_effect(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.effects.find(name);
  return it == r.effects.end() ? nullptr : &it->second;
}

std::uint64_t effect_construction_count(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.constructed.find(name);
  return it == r.constructed.end() ? 0 : it->second;
}

Result<std::vector<std::unique_ptr<EffectSystem>>> build_effects(
    const std::vector<EffectDecl>& declared) {
  std::vector<std::unique_ptr<EffectSystem>> out;
  for (const EffectDecl& d : declared) {
    const EffectInfo* info = find_effect(d.name);
    if (!info) return make_error("effect '" + d.name + "'", "not registered");
    auto sys = info->factory(d.settings);
    if (!sys.ok()) return make_error("effect '" + d.name + "'", sys.error().message());
    {
      Registry& r = registry();
      std::lock_guard<std::mutex> lock(r.mutex);
      ++r.constructed[d.name];
    }
    out.push_back(std::move(sys.value()));
  }
  return out;
}

}  // namespace trocar::lua
