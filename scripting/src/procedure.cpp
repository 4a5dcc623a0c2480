// ProcedureRunner: the step state machine and the handler dispatch (see procedure.h).
#include "trocar/lua/procedure.h"

#include <cmath>
#include <cstdio>

#include <lua.hpp>

#include "sim_binding.h"

namespace trocar::lua {

namespace {

// one event as handlers see it: plain pointers into world-owned names, valid during dispatch
struct EventView {
  const char* instrument = nullptr;
  const char* tissue = nullptr;
  const char* step = nullptr;
  const char* message = nullptr;
  double time = 0.0;
  double value = 0.0;         // force (N) or strain
  double threshold = 0.0;
  int nodes = -1;
  int spring = -1;
  int index = -1;             // step number (1-based)
  const Vec3* tip = nullptr;
};

struct DispatchArgs {
  const EventView* views = nullptr;
  int count = 0;
  const std::vector<LuaRef>* handlers = nullptr;
  const char* value_name = nullptr;  // "force" or "strain"
};

void set_string(lua_State* L, const char* key, const char* v) {
  if (!v) return;
  lua_pushstring(L, v);
  lua_setfield(L, -2, key);
}

// builds the event array and calls every handler with it; runs inside Sandbox::call's pcall
int dispatch_trampoline(lua_State* L) {
  const auto* a = static_cast<const DispatchArgs*>(lua_touserdata(L, 1));
  lua_createtable(L, a->count, 0);
  const int arr = lua_gettop(L);
  for (int i = 0; i < a->count; ++i) {
    const EventView& e = a->views[i];
    lua_createtable(L, 0, 6);
    lua_pushnumber(L, e.time);
    lua_setfield(L, -2, "time");
    set_string(L, "instrument", e.instrument);
    set_string(L, "tissue", e.tissue);
    set_string(L, "step", e.step);
    set_string(L, "message", e.message);
    if (e.nodes >= 0) {
      lua_pushinteger(L, e.nodes);
      lua_setfield(L, -2, "nodes");
    }
    if (e.spring >= 0) {
      lua_pushinteger(L, e.spring + 1);
      lua_setfield(L, -2, "spring");
    }
    if (e.index >= 0) {
      lua_pushinteger(L, e.index);
      lua_setfield(L, -2, "index");
    }
    if (a->value_name) {
      lua_pushnumber(L, e.value);
      lua_setfield(L, -2, a->value_name);
      if (e.threshold > 0) {
        lua_pushnumber(L, e.threshold);
        lua_setfield(L, -2, "threshold");
      }
    }
    if (e.tip) {
      lua_createtable(L, 3, 0);
      for (int k = 0; k < 3; ++k) {
        lua_pushnumber(L, (*e.tip)[k]);
        lua_rawseti(L, -2, k + 1);
      }
      lua_setfield(L, -2, "tip");
    }
    lua_rawseti(L, arr, i + 1);
  }
  for (const LuaRef& h : *a->handlers) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, h.ref);
    lua_pushvalue(L, arr);
    lua_call(L, 1, 0);
  }
  return 0;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out;
}

// "[   1.23 s] " prefix of every printed line
std::string stamp(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "[%7.2f s] ", t);
  return buf;
}

}  // namespace

ProcedureRunner::ProcedureRunner(Scenario& scenario, World& world, Printer print)
    : scenario_(scenario), world_(world), print_(std::move(print)) {
  detail::set_runner(scenario_.sandbox().state(), this);
}

ProcedureRunner::~ProcedureRunner() { detail::set_runner(scenario_.sandbox().state(), nullptr); }

void ProcedureRunner::print(const std::string& line) {
  if (print_) print_(line);
}

std::string ProcedureRunner::current_step_name() const {
  if (current_ < 0 || current_ >= static_cast<int>(scenario_.procedure.steps.size())) return "";
  return scenario_.procedure.steps[static_cast<std::size_t>(current_)].name;
}

std::string ProcedureRunner::context(const char* what) const {
  char t[48];
  std::snprintf(t, sizeof t, "t = %.3f s", world_.time());
  std::string c = what;
  if (current_ >= 0) c += " during step '" + current_step_name() + "'";
  return c + ", " + t;
}

void ProcedureRunner::emit(const std::string& type, const std::string& payload_json) {
  events_.push_back(RunEvent{world_.time(), type, payload_json});
  ++counts_[type];
}

std::uint64_t ProcedureRunner::event_count(const std::string& type) const {
  auto it = counts_.find(type);
  return it == counts_.end() ? 0 : it->second;
}

std::vector<RunEvent> ProcedureRunner::take_events() {
  std::vector<RunEvent> out;
  out.swap(events_);
  return out;
}

void ProcedureRunner::show_hint(const std::string& text) {
  print(stamp(world_.time()) + "  hint: " + text);
  emit("hint", "{\"step\":\"" + json_escape(current_step_name()) + "\",\"text\":\"" + json_escape(text) + "\"}");
}

void ProcedureRunner::request_failure(const std::string& message, bool critical) {
  if (pending_failure_) return;
  pending_failure_ = true;
  pending_critical_ = critical;
  pending_message_ = message;
}

Result<void> ProcedureRunner::call_ref(const LuaRef& ref, int nargs, int nresults, const char* what) {
  lua_State* L = scenario_.sandbox().state();
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref.ref);
  if (nargs > 0) lua_insert(L, -nargs - 1);
  scenario_.sandbox().set_time(world_.time());
  return scenario_.sandbox().call(nargs, nresults, context(what));
}

Result<bool> ProcedureRunner::condition(const LuaRef& ref, const char* what) {
  Result<void> r = call_ref(ref, 0, 1, what);
  if (!r.ok()) return r.error();
  lua_State* L = scenario_.sandbox().state();
  const bool v = lua_toboolean(L, -1) != 0;
  lua_pop(L, 1);
  return v;
}

Result<void> ProcedureRunner::dispatch(HandlerKind kind, int count, void* views) {
  const auto& handlers = scenario_.procedure.handlers[static_cast<int>(kind)];
  if (handlers.empty() || count == 0) return {};
  DispatchArgs args;
  args.views = static_cast<const EventView*>(views);
  args.count = count;
  args.handlers = &handlers;
  if (kind == HandlerKind::kForce) args.value_name = "force";
  if (kind == HandlerKind::kStrain) args.value_name = "strain";
  lua_State* L = scenario_.sandbox().state();
  lua_pushcfunction(L, dispatch_trampoline);
  lua_pushlightuserdata(L, &args);
  scenario_.sandbox().set_time(world_.time());
  const std::string what = std::string("in on_") + handler_name(kind);
  return scenario_.sandbox().call(1, 0, context(what.c_str()));
}

Result<void> ProcedureRunner::dispatch_world_events() {
  const StepEvents ev = world_.events();
  std::vector<EventView> v;
  auto iname = [&](InstrumentId id) { return world_.name(id).c_str(); };
  auto tname = [&](TissueId id) { return world_.name(id).c_str(); };
  char payload[256];

  v.clear();
  for (const ContactBeginEvent& e : ev.contact_begin) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.tissue = tname(e.tissue);
    x.nodes = e.node_count;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"tissue\":\"%s\",\"nodes\":%d}",
                  x.instrument, x.tissue, e.node_count);
    emit("contact_begin", payload);
  }
  if (auto r = dispatch(HandlerKind::kContact, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const ContactEndEvent& e : ev.contact_end) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.tissue = tname(e.tissue);
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"tissue\":\"%s\"}", x.instrument, x.tissue);
    emit("contact_end", payload);
  }
  if (auto r = dispatch(HandlerKind::kContactEnd, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const GraspEvent& e : ev.grasp) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.tissue = tname(e.tissue);
    x.nodes = e.node_count;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"tissue\":\"%s\",\"nodes\":%d}",
                  x.instrument, x.tissue, e.node_count);
    emit("grasp", payload);
  }
  if (auto r = dispatch(HandlerKind::kGrasp, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const ReleaseEvent& e : ev.release) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.tissue = tname(e.tissue);
    x.nodes = e.node_count;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"tissue\":\"%s\",\"nodes\":%d}",
                  x.instrument, x.tissue, e.node_count);
    emit("release", payload);
  }
  if (auto r = dispatch(HandlerKind::kRelease, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const GraspMissedEvent& e : ev.grasp_missed) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.tip = &e.tip;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"x\":%.6f,\"y\":%.6f,\"z\":%.6f}",
                  x.instrument, e.tip.x, e.tip.y, e.tip.z);
    emit("grasp_missed", payload);
  }
  if (auto r = dispatch(HandlerKind::kGraspMissed, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const StrainOverLimitEvent& e : ev.strain_over_limit) {
    EventView x;
    x.tissue = tname(e.tissue);
    x.spring = e.spring;
    x.value = e.strain;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"tissue\":\"%s\",\"spring\":%d,\"strain\":%.6f}",
                  x.tissue, e.spring, e.strain);
    emit("tissue_damage", payload);
  }
  if (auto r = dispatch(HandlerKind::kStrain, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  v.clear();
  for (const ForceOverThresholdEvent& e : ev.force_over_threshold) {
    EventView x;
    x.instrument = iname(e.instrument);
    x.value = e.force;
    x.threshold = e.threshold;
    x.time = e.time;
    v.push_back(x);
    std::snprintf(payload, sizeof payload, "{\"instrument\":\"%s\",\"force\":%.6f,\"threshold\":%.6f}",
                  x.instrument, e.force, e.threshold);
    emit("force_over_threshold", payload);
  }
  if (auto r = dispatch(HandlerKind::kForce, static_cast<int>(v.size()), v.data()); !r.ok()) return r;

  // the engine's step guard (docs/stability.md): logged with the session, no Lua handler
  for (const TissueGuardEvent& e : ev.guard) {
    std::snprintf(payload, sizeof payload, "{\"tissue\":\"%s\",\"action\":\"%s\",\"cause\":%u}",
                  tname(e.tissue), guard_action_name(e.action), static_cast<unsigned>(e.cause));
    emit("tissue_guard", payload);
  }

  if (!scenario_.procedure.handlers[static_cast<int>(HandlerKind::kTick)].empty()) {
    EventView x;
    x.time = world_.time();
    if (auto r = dispatch(HandlerKind::kTick, 1, &x); !r.ok()) return r;
  }
  return {};
}

Result<void> ProcedureRunner::start() {
  if (scenario_.procedure.steps.empty()) {
    finished_ = true;
    return {};
  }
  return begin_step(0);
}

Result<void> ProcedureRunner::begin_step(int index) {
  current_ = index;
  const StepDef& st = scenario_.procedure.steps[static_cast<std::size_t>(index)];
  step_t0_ = world_.time();
  hold_since_ = -1.0;
  hints_shown_ = 0;
  next_check_ = step_t0_;
  const int n = static_cast<int>(scenario_.procedure.steps.size());
  print(stamp(step_t0_) + "step " + std::to_string(index + 1) + "/" + std::to_string(n) +
        " '" + st.name + "' started" + (attempts_ > 1 ? " (attempt " + std::to_string(attempts_) + ")" : "") +
        ": " + st.instruction);
  emit("step_begin", "{\"step\":\"" + json_escape(st.name) + "\",\"index\":" + std::to_string(index + 1) +
                         ",\"attempt\":" + std::to_string(attempts_) + "}");
  if (st.on_start.valid())
    if (auto r = call_ref(st.on_start, 0, 0, "in on_start"); !r.ok()) return r;
  EventView x;
  x.step = st.name.c_str();
  x.index = index + 1;
  x.time = world_.time();
  if (auto r = dispatch(HandlerKind::kStepStart, 1, &x); !r.ok()) return r;
  return handle_pending_failure();
}

Result<void> ProcedureRunner::end_step(bool completed, bool skipped, const std::string& failure,
                                       bool critical) {
  const StepDef& st = scenario_.procedure.steps[static_cast<std::size_t>(current_)];
  const double t = world_.time();
  char dur[32];
  std::snprintf(dur, sizeof dur, "%.2f s", t - step_t0_);
  const std::string head = stamp(t) + "step " + std::to_string(current_ + 1) + " '" + st.name + "' ";

  if (completed) {
    print(head + "completed in " + dur);
    emit("step_end", "{\"step\":\"" + json_escape(st.name) + "\",\"completed\":true}");
    if (st.on_complete.valid())
      if (auto r = call_ref(st.on_complete, 0, 0, "in on_complete"); !r.ok()) return r;
    EventView x;
    x.step = st.name.c_str();
    x.index = current_ + 1;
    x.time = t;
    if (auto r = dispatch(HandlerKind::kStepComplete, 1, &x); !r.ok()) return r;
  } else if (skipped) {
    print(head + "skipped (optional): " + failure);
    emit("step_end", "{\"step\":\"" + json_escape(st.name) + "\",\"completed\":false,\"skipped\":true}");
  } else {
    print(head + (critical ? "FAILED (critical): " : "failed: ") + failure);
    emit("step_failed", "{\"step\":\"" + json_escape(st.name) + "\",\"message\":\"" + json_escape(failure) +
                            "\",\"critical\":" + (critical ? "true" : "false") + "}");
    EventView x;
    x.step = st.name.c_str();
    x.index = current_ + 1;
    x.message = failure.c_str();
    x.time = t;
    if (auto r = dispatch(HandlerKind::kStepFailed, 1, &x); !r.ok()) return r;
    // a repeatable step starts over (not after a critical failure)
    if (!critical && st.repeatable && attempts_ < st.max_attempts) {
      ++attempts_;
      return begin_step(current_);
    }
  }
  outcomes_.push_back(StepOutcome{st.name, step_t0_, t, completed, skipped, attempts_,
                                  completed || skipped ? "" : failure});
  if (!completed && !skipped) {
    required_failed_ = true;
    reasons_.push_back(std::string(critical ? "critical error" : "step failed") + " in step '" + st.name +
                       "': " + failure);
  }
  if (critical) {
    critical_ = true;
    return finish("stopped after a critical error");
  }
  attempts_ = 1;
  if (current_ + 1 < static_cast<int>(scenario_.procedure.steps.size())) return begin_step(current_ + 1);
  current_ = -1;
  finished_ = true;
  print(stamp(t) + "procedure finished");
  EventView x;
  x.time = t;
  return dispatch(HandlerKind::kFinish, 1, &x);
}

Result<void> ProcedureRunner::handle_pending_failure() {
  if (!pending_failure_ || finished_ || current_ < 0) {
    pending_failure_ = false;
    return {};
  }
  pending_failure_ = false;
  return end_step(false, false, pending_message_, pending_critical_);
}

Result<void> ProcedureRunner::after_step() {
  if (finished_) return {};
  auto fail_script = [&](const Error& e) -> Result<void> {
    finished_ = true;
    reasons_.push_back("script error: " + e.message());
    emit("script_error", "{\"message\":\"" + json_escape(e.message()) + "\"}");
    return e;
  };
  if (auto r = dispatch_world_events(); !r.ok()) return fail_script(r.error());
  if (auto r = handle_pending_failure(); !r.ok()) return fail_script(r.error());
  if (finished_ || current_ < 0) return {};

  const double t = world_.time();
  if (t + 1e-12 < next_check_) return {};
  next_check_ = t + scenario_.procedure.check_interval;
  const StepDef& st = scenario_.procedure.steps[static_cast<std::size_t>(current_)];
  const double elapsed = t - step_t0_;

  // hints due
  while (hints_shown_ < st.hints.size() && st.hints[hints_shown_].after <= elapsed)
    show_hint(st.hints[hints_shown_++].text);

  // failure conditions
  for (const FailureDef& f : st.failures) {
    Result<bool> r = condition(f.when, "in a fail condition");
    if (!r.ok()) return fail_script(r.error());
    if (*r) {
      if (auto e = end_step(false, false, f.message, f.critical); !e.ok()) return fail_script(e.error());
      return {};
    }
  }
  if (auto r = handle_pending_failure(); !r.ok()) return fail_script(r.error());
  if (finished_ || current_ < 0) return {};

  // done condition, with hold time
  Result<bool> done = condition(st.done, "in the done condition");
  if (!done.ok()) return fail_script(done.error());
  if (*done) {
    if (hold_since_ < 0.0) hold_since_ = t;
    if (t - hold_since_ + 1e-9 >= st.hold) {
      if (auto e = end_step(true, false, "", false); !e.ok()) return fail_script(e.error());
      return {};
    }
  } else if (hold_since_ >= 0.0) {
    if (st.hold > 0.0) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "held for %.2f s of %.2f s; hold again", t - hold_since_, st.hold);
      show_hint(buf);
    }
    hold_since_ = -1.0;
  }

  // time limit
  if (st.time_limit > 0.0 && elapsed > st.time_limit) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "time limit of %.1f s exceeded", st.time_limit);
    if (auto e = end_step(false, st.optional, buf, false); !e.ok()) return fail_script(e.error());
  }
  return {};
}

Result<void> ProcedureRunner::finish(const std::string& reason) {
  if (current_ >= 0 && !finished_) {
    const StepDef& st = scenario_.procedure.steps[static_cast<std::size_t>(current_)];
    if (!critical_) {
      outcomes_.push_back(StepOutcome{st.name, step_t0_, world_.time(), false, false, attempts_, reason});
      required_failed_ = required_failed_ || !st.optional;
      if (!st.optional) reasons_.push_back("step '" + st.name + "' not completed: " + reason);
    }
    for (std::size_t i = static_cast<std::size_t>(current_) + 1; i < scenario_.procedure.steps.size(); ++i) {
      const StepDef& rest = scenario_.procedure.steps[i];
      outcomes_.push_back(StepOutcome{rest.name, world_.time(), world_.time(), false, false, 0, "not reached"});
      if (!rest.optional && !critical_) {
        required_failed_ = true;
        reasons_.push_back("step '" + rest.name + "' not reached");
      }
    }
  }
  if (finished_) return {};
  current_ = -1;
  finished_ = true;
  print(stamp(world_.time()) + "procedure ended: " + reason);
  EventView x;
  x.time = world_.time();
  return dispatch(HandlerKind::kFinish, 1, &x);
}

Result<std::vector<std::pair<std::string, double>>> ProcedureRunner::scenario_metrics() {
  std::vector<std::pair<std::string, double>> out;
  lua_State* L = scenario_.sandbox().state();
  for (const MetricRuleDef& m : scenario_.scoring.metrics) {
    if (!m.value.valid()) continue;
    const std::string what = "in the value of metric '" + m.metric + "'";
    Result<void> r = call_ref(m.value, 0, 1, what.c_str());
    if (!r.ok()) return r.error();
    const bool num = lua_type(L, -1) == LUA_TNUMBER;
    const double v = num ? lua_tonumber(L, -1) : 0.0;
    lua_pop(L, 1);
    if (!num) return make_error("", "metric '" + m.metric + "': value() must return a number");
    out.emplace_back(m.metric, v);
  }
  return out;
}

}  // namespace trocar::lua
