// moccd-trackd: the sensor head's tracking daemon. Captures (file HAL, V4L2, libcamera where
// built), tracks, and publishes the authenticated pose stream; systemd readiness, watchdog and
// status; a status line per interval on stderr (the journal under systemd); clean stop on SIGTERM
// and SIGINT.
//
//   moccd-trackd --replay SEQUENCE_DIR [--loop N] [--config FILE] [--key FILE] [--destination ADDR:PORT]
//   moccd-trackd --config FILE [--key FILE] [--destination ADDR:PORT]
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "daemon/daemon_config.hpp"
#include "daemon/pipeline.hpp"
#include "daemon/service_loop.hpp"
#include "daemon/session.hpp"
#include "daemon/systemd_notifier.hpp"
#include "file/file_capture.hpp"
#include "moccd/io/rig_io.hpp"
#include "moccd/pose_stream.hpp"
#include "v4l2/v4l2_capture.hpp"
#ifdef MOCCD_HAVE_LIBCAMERA
#include "libcamera/libcamera_capture.hpp"
#endif

#ifdef MOCCD_TRACKD_COUNT_HEAP
// The soak build (scripts/soak.sh): the test suite's allocation counter, which replaces the malloc
// family for the whole process and counts every thread's allocations.
#include "heap_counter.hpp"
#endif

namespace {

using namespace moccd;
using namespace moccd::daemon;

struct Options {
  const char* replay = nullptr;
  const char* config = nullptr;
  const char* key = nullptr;
  const char* destination = nullptr;
  unsigned long long loop_passes = 0;  // --loop N: the replay's passes; 0: once (or file.loop)
  bool check_only = false;
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: moccd-trackd --replay SEQUENCE_DIR [--config FILE] [options]\n"
               "       moccd-trackd --config FILE [options]\n"
               "Tracks the hand-forearm limb and publishes the pose stream (docs/pose-stream.md).\n"
               "  --replay DIR          run on a recorded sequence with the file HAL (rig, person\n"
               "                        and initial pose from DIR) and exit at its end\n"
               "  --loop N              with --replay: play DIR N times over, frame 0 again after\n"
               "                        the last frame, time running on, then exit (soak runs;\n"
               "                        file.loop: true in the configuration loops for ever)\n"
               "  --config FILE         the YAML configuration (config/moccd-trackd.example.yaml)\n"
               "  --key FILE            the stream key (overrides output.key_file)\n"
               "  --destination A:PORT  where the stream goes (overrides output.destination)\n"
               "  --check-config        validate the configuration and the key, then exit\n"
               "  --help                this text\n");
}

bool parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (std::strcmp(a, "--help") == 0) {
      usage(stdout);
      std::exit(0);
    } else if (std::strcmp(a, "--check-config") == 0) {
      o.check_only = true;
    } else if (has_value && std::strcmp(a, "--replay") == 0) {
      o.replay = argv[++i];
    } else if (has_value && std::strcmp(a, "--loop") == 0) {
      const char* text = argv[++i];
      char* end = nullptr;
      errno = 0;
      o.loop_passes = std::strtoull(text, &end, 10);
      if (errno != 0 || end == text || *end != '\0' || text[0] == '-' || o.loop_passes == 0) {
        std::fprintf(stderr, "moccd-trackd: --loop needs a number of passes of at least 1, not '%s'\n", text);
        return false;
      }
    } else if (has_value && std::strcmp(a, "--config") == 0) {
      o.config = argv[++i];
    } else if (has_value && std::strcmp(a, "--key") == 0) {
      o.key = argv[++i];
    } else if (has_value && std::strcmp(a, "--destination") == 0) {
      o.destination = argv[++i];
    } else {
      std::fprintf(stderr, "moccd-trackd: bad or incomplete option '%s'\n", a);
      return false;
    }
  }
  if (o.replay == nullptr && o.config == nullptr) {
    std::fprintf(stderr, "moccd-trackd: give --replay SEQUENCE_DIR or --config FILE\n");
    return false;
  }
  if (o.loop_passes > 0 && o.replay == nullptr) {
    std::fprintf(stderr, "moccd-trackd: --loop goes with --replay\n");
    return false;
  }
  return true;
}

bool copy_into(char* out, std::size_t size, const char* value, const char* what) {
  if (std::strlen(value) >= size) {
    std::fprintf(stderr, "moccd-trackd: %s is too long\n", what);
    return false;
  }
  std::snprintf(out, size, "%s", value);
  return true;
}

int fail(const char* what, const char* why) {
  std::fprintf(stderr, "moccd-trackd: %s: %s\n", what, why);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse_options(argc, argv, options)) {
    usage(stderr);
    return 2;
  }

  // Everything below until the pipeline starts is init: parse, validate, open, allocate.
  std::unique_ptr<DaemonConfig> config(new DaemonConfig);
  Message error;
  if (options.config != nullptr && !ok(load_daemon_config(options.config, *config, error)))
    return fail("configuration", error.c_str());
  const bool replay = options.replay != nullptr;
  if (replay) {
    config->hal = HalKind::kFile;
    if (!copy_into(config->sequence_dir, sizeof config->sequence_dir, options.replay, "--replay")) return 2;
  }
  if (options.key != nullptr && !copy_into(config->key_file, sizeof config->key_file, options.key, "--key"))
    return 2;
  if (options.destination != nullptr &&
      !copy_into(config->destination, sizeof config->destination, options.destination, "--destination"))
    return 2;
  if (!ok(validate_daemon_config(*config, replay, error))) return fail("configuration", error.c_str());

  StreamKey key;
  if (!ok(load_stream_key(config->key_file, key, error))) return fail("stream key", error.c_str());

  // The capture source, and with it the rig, person and initial pose.
  std::unique_ptr<hal::CaptureSource> source;
  std::unique_ptr<Rig> rig(new Rig);
  PersonDimensions person = config->person;
  Phi initial_pose = config->initial_pose;
  bool live_timestamps = false;
  if (config->hal == HalKind::kFile) {
    hal::FileCaptureConfig file;
    file.sequence_dir = config->sequence_dir;
    file.playback = config->pacing == Pacing::kRecordedRate ? hal::PlaybackMode::kRecordedRate
                                                            : hal::PlaybackMode::kAsFastAsPossible;
    file.loop = config->loop;
    if (options.loop_passes > 0) {
      file.loop = true;
      file.passes = options.loop_passes;
    }
    file.faults = config->faults;
    auto capture = std::make_unique<hal::FileCapture>(file);
    if (!ok(capture->init_status())) return fail("sequence", capture->last_error().c_str());
    *rig = capture->rig();
    person = capture->sequence().person;
    initial_pose = capture->sequence().init;
    source = std::move(capture);
  } else {
    std::string why;
    Status rig_status = Status::kOk;
    switch (config->rig_format) {
      case RigFormat::kRigYaml: rig_status = load_rig(config->rig_file, *rig, why); break;
      case RigFormat::kKalibr: rig_status = import_kalibr_camchain(config->rig_file, *rig, why); break;
      case RigFormat::kOpenCv: {
        OpenCvImportOptions import;
        import.board_view = config->opencv_board_view;
        for (int c = 0; c < config->opencv_file_count && ok(rig_status); ++c)
          rig_status = import_opencv_calibration(config->opencv_files[c], *rig, why, import);
        break;
      }
    }
    if (!ok(rig_status)) return fail("rig", why.c_str());
#ifdef MOCCD_HAVE_LIBCAMERA
    if (config->hal == HalKind::kLibcamera)
      source = std::make_unique<hal::LibcameraCapture>(config->libcamera);
#endif
    if (!source) source = std::make_unique<hal::V4l2Capture>(config->v4l2);
    live_timestamps = true;  // V4L2 timestamps and libcamera's SensorTimestamp are CLOCK_MONOTONIC
  }

  std::uint64_t session = 0;
  if (!ok(next_session(options.check_only ? nullptr : config->session_file, session, error)))
    return fail("session", error.c_str());

  // Signals arrive through a signalfd, so every thread created below inherits the blocked mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigprocmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);
  const int signal_fd = signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);
  if (signal_fd < 0) return fail("signalfd", std::strerror(errno));

  std::unique_ptr<Pipeline> pipeline(new Pipeline);
  if (!ok(pipeline->init(*config, *source, live_timestamps, *rig, person, initial_pose, key, session, error)))
    return fail("init", error.c_str());
  if (options.check_only) {
    std::printf("moccd-trackd: configuration valid (hal %s, %d cameras, destination %s)\n",
                hal_kind_name(config->hal), rig->camera_count, config->destination);
    return 0;
  }

  SystemdNotifier notifier;
  notifier.init();
  if (!ok(pipeline->start(error))) return fail("start", error.c_str());
#ifdef MOCCD_TRACKD_COUNT_HEAP
  // Init is over: from here to the end of the run nothing may allocate, in any thread.
  moccd::test::HeapCounter heap;
#endif
  std::fprintf(stderr, "moccd-trackd: running: hal %s, %d cameras, %d filters%s, max skew %.1f ms, session %" PRIu64
               ", stream to %s\n",
               hal_kind_name(config->hal), rig->camera_count, config->tracker.model_count,
               config->parallel_instances ? " in parallel" : "",
               static_cast<double>(pipeline->screen_max_skew_ns()) / 1e6, session, config->destination);
  notifier.ready();

  run_service(*pipeline, notifier, signal_fd, config->status_interval_ms, stderr);
  char line[512];
  pipeline->format_status(line, sizeof line);
  const PipelineSnapshot s = pipeline->snapshot();
  // The status line's drops split by where they happened: a set the busy tracker could not take,
  // a result the output thread could not take.
  std::fprintf(stderr,
               "moccd-trackd: summary: %s last_sequence=%" PRIu64 " latency_samples=%" PRIu64
               " set_drops=%" PRIu64 " result_drops=%" PRIu64 "\n",
               line, s.sequence, s.latency.count, s.frames_dropped, s.pose_ring_drops);
  close(signal_fd);
#ifdef MOCCD_TRACKD_COUNT_HEAP
  const std::uint64_t allocations = heap.allocations();
  std::fprintf(stderr, "moccd-trackd: heap allocations after init: %" PRIu64 "\n", allocations);
  if (allocations != 0) return 3;
#endif
  return 0;
}
