// ViewFrame filling, the triple buffer and tissue colours: see view_frame.h.
#include "trocar/viewer/view_frame.h"

#include <cmath>

namespace trocar::viewer {

void fill_frame_from_world(const World& world, InstrumentId instrument, ViewFrame& frame) {
  world.fill_render_snapshot(frame.snapshot);
  frame.hud.time = world.time();
  frame.hud.force = 0.0;
  frame.hud.force_threshold = 0.0;
  if (world.is_valid(instrument)) {
    frame.hud.force = norm(world.instrument_force(instrument));
    for (const InstrumentDef& d : world.def().instruments)
      if (d.name == world.name(instrument)) frame.hud.force_threshold = d.force_threshold;
  }
}

void FrameBuffer::publish() {
  slots_[back_].serial = ++serial_;
  // swap back <-> middle, marking the middle fresh
  const unsigned old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
  back_ = old & ~kFresh;
}

bool FrameBuffer::acquire() {
  if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
  const unsigned old = middle_.exchange(front_, std::memory_order_acq_rel);
  front_ = old & ~kFresh;
  return true;
}

namespace {
bool has(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }
void set(double rgb[3], double r, double g, double b) {
  rgb[0] = r;
  rgb[1] = g;
  rgb[2] = b;
}
}  // namespace

void tissue_colour(const std::string& name, int index, double rgb[3]) {
  if (has(name, "periton") || has(name, "flap") || has(name, "sheet")) return set(rgb, 0.93, 0.72, 0.66);
  if (has(name, "wall") || has(name, "muscle")) return set(rgb, 0.72, 0.22, 0.20);
  if (has(name, "fat")) return set(rgb, 0.95, 0.82, 0.38);
  if (has(name, "vein")) return set(rgb, 0.25, 0.30, 0.65);
  if (has(name, "vessel") || has(name, "artery") || has(name, "epigastric")) return set(rgb, 0.60, 0.05, 0.08);
  if (has(name, "nerve") || has(name, "cord") || has(name, "vas")) return set(rgb, 0.95, 0.92, 0.80);
  if (has(name, "mesh")) return set(rgb, 0.85, 0.90, 0.95);
  static const double palette[4][3] = {{0.85, 0.55, 0.50}, {0.75, 0.40, 0.35}, {0.90, 0.75, 0.55}, {0.65, 0.50, 0.60}};
  const double* p = palette[static_cast<unsigned>(index) % 4u];
  set(rgb, p[0], p[1], p[2]);
}

}  // namespace trocar::viewer
