// Effects registry: the optional scene systems (bleeding, cautery, smoke, irrigation).
//
// A scene builds only the effects it declares with effects{ ... }; an effect it does not declare
// is never constructed and costs nothing per step. Effect implementations register a factory here
// by name (the [effects] work adds real ones); the scenario loader checks declared names against
// the registry (unknown names are errors with a suggestion), and build_effects() constructs exactly
// the declared ones.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "trocar/result.h"

namespace trocar {
class World;
}

namespace trocar::lua {

/// One running effect. step() runs on the script/physics thread after World::step.
class EffectSystem {
 public:
  virtual ~EffectSystem();
  virtual const char* name() const = 0;
  virtual void step(World& world, double dt) = 0;
};

using EffectSettings = std::map<std::string, double>;
using EffectFactory =
    std::function<Result<std::unique_ptr<EffectSystem>>(const EffectSettings& settings)>;

struct EffectInfo {
  std::string name;
  std::string summary;
  std::vector<std::string> settings;  // setting names the factory accepts
  EffectFactory factory;
};

/// Registers (or replaces) an effect by name.
void register_effect(EffectInfo info);
/// Registered names, sorted.
std::vector<std::string> effect_names();
const EffectInfo* find_effect(const std::string& name);

/// How many systems of each effect were constructed in this process (a test hook: an undeclared
/// effect must stay at zero).
std::uint64_t effect_construction_count(const std::string& name);

struct EffectDecl;
/// Builds the declared effects in declaration order; the error names the effect.
Result<std::vector<std::unique_ptr<EffectSystem>>> build_effects(const std::vector<EffectDecl>& declared);

}  // namespace trocar::lua
