// ViewFrame: what the viewer draws in one frame (the engine's RenderSnapshot plus the HUD), and
// FrameBuffer, the lock-free hand-over from the simulation thread to the render thread.
//
// The simulation thread fills a frame between physics steps and publishes it; the render thread
// takes the newest published frame whenever it draws. Nobody holds a lock during a physics step,
// and neither side waits for the other (a triple buffer: one slot being written, one being read,
// one holding the newest complete frame).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "trocar/render_snapshot.h"
#include "trocar/world.h"

namespace trocar::viewer {

/// Heads-up display contents. Units: s, N.
struct HudInfo {
  std::string title;                   // scenario title
  std::string step_name;               // current procedure step ("" when none)
  std::string instruction;             // its instruction for the trainee
  double time = 0.0;                   // s, elapsed simulated time
  double force = 0.0;                  // N, |force| on the driven instrument
  double force_threshold = 0.0;        // N, the instrument's threshold (0 = no mark)
  std::vector<std::string> messages;   // newest last: hints, "excess force", "tear", ...
  bool finished = false;               // the session has ended: show the score card
  std::vector<std::string> score_card; // lines of the score card
};

struct ViewFrame {
  RenderSnapshot snapshot;
  HudInfo hud;
  std::uint64_t serial = 0;            // increases with every publish
};

/// Fills frame.snapshot from the world and the force part of the HUD from `instrument`
/// (|force| and force_threshold). Reuses the frame's capacity.
void fill_frame_from_world(const World& world, InstrumentId instrument, ViewFrame& frame);

/// Single-producer single-consumer triple buffer of ViewFrames.
class FrameBuffer {
 public:
  /// The slot the producer may fill (owned by the producer until publish()).
  ViewFrame& back() { return slots_[back_]; }
  /// Makes back() the newest frame and hands the producer another slot. Wait-free.
  void publish();
  /// Takes the newest published frame if there is one the consumer has not seen; returns false
  /// (and leaves front() as it was) otherwise. Wait-free.
  bool acquire();
  /// The consumer's current frame.
  const ViewFrame& front() const { return slots_[front_]; }
  /// Whether a published frame is waiting for the consumer.
  bool has_new() const { return (middle_.load(std::memory_order_acquire) & kFresh) != 0; }

 private:
  static constexpr unsigned kFresh = 4u;  // bit in middle_: the middle slot holds an unseen frame
  ViewFrame slots_[3];
  unsigned back_ = 0, front_ = 1;
  std::atomic<unsigned> middle_{2};
  std::uint64_t serial_ = 0;
};

/// Default display colour of a tissue (RGB 0..1) from its name, e.g. peritoneum pale pink,
/// abdominal wall muscle red, fat yellow, vessels dark red, nerves ivory; others from a palette.
void tissue_colour(const std::string& name, int index, double rgb[3]);

}  // namespace trocar::viewer
