// The daemon's pipeline: a capture thread, a tracking thread (optionally with worker threads for
// the MOCCD instances), and an output thread, joined by fixed single-producer single-consumer rings.
//
//   capture --frames(1)--> tracking --poses(8)--> output --UDP--> controller
//      ^-------returns(4)-----'
//
// Frame sets stay in the capture source's pool: the rings carry pointers, and the tracking thread
// hands each set back through the return ring so that only the capture thread touches the source.
// A frame set arriving while the frame ring is full is dropped and counted (lockstep replays wait
// instead). Everything is allocated and every thread created in init() and start(); the steady
// state allocates nothing.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "daemon/daemon_config.hpp"
#include "daemon/event_signal.hpp"
#include "daemon/latency_histogram.hpp"
#include "daemon/pose_sender.hpp"
#include "daemon/spsc_ring.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/camera_screen.hpp"
#include "moccd/pose_stream.hpp"
#include "moccd/tracker.hpp"

namespace moccd {
namespace daemon {

inline constexpr std::size_t kFrameRingDepth = 1;   // one set waiting while one is tracked
inline constexpr std::size_t kReturnRingDepth = capacity::kFramePoolSlots;
inline constexpr std::size_t kPoseRingDepth = 8;

// Counters and the latest state, readable from any thread while the pipeline runs.
struct PipelineSnapshot {
  std::uint64_t frames_captured = 0;  // sets the source delivered
  std::uint64_t frames_dropped = 0;   // sets dropped because the tracker was busy
  std::uint64_t frames_tracked = 0;
  std::uint64_t incomplete_sets = 0;  // sets with a camera missing
  std::uint64_t frozen_images = 0;    // camera images left out because they repeated the last one
  std::uint64_t skewed_images = 0;    // ... because they were stamped apart from the others
  std::uint64_t unstructured_images = 0;  // ... because they had no spatial structure
  std::uint64_t source_dropped = 0;   // frames the source itself lost (CaptureStats)
  std::uint64_t stamps_ahead = 0;     // live sets stamped later than acquired (latency from acquisition)
  std::uint64_t capture_errors = 0;
  std::uint64_t poses_published = 0;  // datagrams with a tracking result
  std::uint64_t alerts_sent = 0;      // datagrams saying lost because of a stall or a camera
  std::uint64_t pose_ring_drops = 0;  // results the output thread could not take
  std::uint64_t send_failures = 0;
  std::uint64_t sequence = 0;         // last sequence number sent
  std::uint8_t state = 2;             // TrackState of the last published pose
  LatencySummary latency;
};

class Pipeline {
 public:
  Pipeline() = default;
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // live_timestamps: the source's timestamps are this machine's CLOCK_MONOTONIC (cameras), so the
  // latency is measured from capture; otherwise (replays) from the moment the set was acquired.
  Status init(const DaemonConfig& config, hal::CaptureSource& source, bool live_timestamps,
              const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
              const StreamKey& key, std::uint64_t session, Message& error);

  // Test seam: called on the tracking thread with each frame set's index before it is tracked.
  // Tests block in it to stall the tracking thread for real (tests/daemon). Set before start().
  using TrackingHook = void (*)(void* context, std::uint64_t frame_index);
  void set_tracking_hook(TrackingHook hook, void* context) {
    tracking_hook_ = hook;
    tracking_hook_context_ = context;
  }

  // The camera screen's skew tolerance in force (health.max_skew_ms, or the source's pairing
  // tolerance once the source knows it).
  std::uint64_t screen_max_skew_ns() const { return screen_.config().max_skew_ns; }

  // Starts the source and creates the threads.
  Status start(Message& error);

  // Asks every thread to finish: the capture thread stops acquiring, the rest drains, and the
  // output thread sends the session's last datagram (alert shutdown).
  void request_stop();

  // Notified once when the output thread has sent its last datagram (end of a replay or a stop).
  EventSignal& finished_signal() { return finished_; }
  bool finished() const { return finished_flag_.load(std::memory_order_acquire); }

  // Waits for every thread and stops the source. Call after request_stop() or finished().
  void join();

  PipelineSnapshot snapshot() const;

  // True when the tracking and output threads have both turned (looked for work or finished an
  // item) within the stall timeout: the condition for a watchdog keep-alive. A frame that takes
  // long on a slow machine is no hang; a thread stuck longer than the stall timeout is.
  bool alive() const;

  // One status line: frames, drops, state, latency.
  void format_status(char* out, std::size_t size) const;

 private:
  struct PoseItem {
    PoseDatagram pose;
    std::uint64_t start_ns = 0;  // capture (live) or acquisition time, for the latency
    bool end = false;
  };

  void capture_loop();
  void tracking_loop();
  void output_loop();
  void worker_loop(int instance);
  void track(const hal::FrameSet& set, std::uint64_t acquired_ns, PoseItem& item);
  void release_returned();
  void publish(PoseDatagram& pose);
  void send_alert(StreamAlert alert, std::uint64_t now_ns);
  Status follow_pairing(Message& error);

  DaemonConfig config_;
  hal::CaptureSource* source_ = nullptr;
  bool live_timestamps_ = false;
  bool lockstep_ = false;  // file HAL paced in lockstep: capture and tracking wait, never drop
  Tracker tracker_;
  hal::CameraScreen screen_;  // tracking thread only
  hal::ScreenedSet screened_;
  PoseSender sender_;
  std::uint64_t session_ = 0;
  std::uint64_t stall_ns_ = 0;
  TrackingHook tracking_hook_ = nullptr;
  void* tracking_hook_context_ = nullptr;

  struct FrameItem {
    const hal::FrameSet* set = nullptr;  // nullptr: the stream ended
    std::uint64_t acquired_ns = 0;
  };
  SpscRing<FrameItem, kFrameRingDepth> frames_;
  SpscRing<const hal::FrameSet*, kReturnRingDepth> returns_;
  SpscRing<PoseItem, kPoseRingDepth> poses_;
  EventSignal frames_signal_;   // frames_ got an item
  EventSignal space_signal_;    // frames_ lost an item (lockstep capture waits on it)
  EventSignal poses_signal_;    // poses_ got an item
  EventSignal finished_;

  std::thread capture_thread_, tracking_thread_, output_thread_;
  std::thread workers_[capacity::kMaxFilters];
  int worker_count_ = 0;

  // Parallel measure(): the tracking thread opens a round, each worker measures its instance.
  std::mutex round_mutex_;
  std::condition_variable round_start_, round_done_;
  std::uint64_t round_ = 0;
  int round_pending_ = 0;
  bool workers_quit_ = false;
  const ImageView* round_images_ = nullptr;

  std::atomic<bool> stop_{false};
  std::atomic<bool> tracking_done_{false};
  std::atomic<bool> finished_flag_{false};
  std::atomic<bool> camera_alert_{false};
  std::atomic<std::uint64_t> last_arrival_ns_{0};  // last set delivered, or a lockstep wait
  std::atomic<std::uint64_t> tracking_turn_ns_{0}, output_turn_ns_{0};  // last turn, monotonic

  // Counters (see PipelineSnapshot).
  std::atomic<std::uint64_t> frames_captured_{0}, frames_dropped_{0}, frames_tracked_{0},
      incomplete_sets_{0}, frozen_images_{0}, skewed_images_{0}, unstructured_images_{0}, source_dropped_{0},
      stamps_ahead_{0}, capture_errors_{0}, poses_published_{0}, alerts_sent_{0}, pose_ring_drops_{0},
      send_failures_{0}, sequence_{0};
  std::atomic<std::uint8_t> state_{2};
  LatencyHistogram latency_;

  // Output thread only.
  std::uint64_t last_result_ns_ = 0;
  std::uint64_t last_alert_ns_ = 0;
  std::uint64_t last_frame_index_ = 0;
  std::uint64_t last_capture_ns_ = 0;
  bool started_ = false;
};

std::uint64_t monotonic_ns();

}  // namespace daemon
}  // namespace moccd
