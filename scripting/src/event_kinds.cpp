// Look-ups in the table of event kinds (trocar/lua/event_kinds.h); load time and sim.count only.
#include "trocar/lua/event_kinds.h"

namespace trocar::lua {

const EventKindInfo* find_event_handler(std::string_view handler) {
  for (const EventKindInfo& k : kEventKinds)
    if (k.handler && handler == k.handler) return &k;
  return nullptr;
}

const EventKindInfo* find_event_record(std::string_view record) {
  for (const EventKindInfo& k : kEventKinds)
    if (k.record && record == k.record) return &k;
  return nullptr;
}

const char* renamed_handler(std::string_view old_name) {
  for (const RenamedName& r : kRenamedHandlers)
    if (old_name == r.old_name) return r.new_name;
  return nullptr;
}

const char* renamed_record(std::string_view old_name) {
  for (const RenamedName& r : kRenamedRecords)
    if (old_name == r.old_name) return r.new_name;
  return nullptr;
}

}  // namespace trocar::lua
