#include "libcamera/libcamera_capture.hpp"

#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/control_ids.h>
#include <libcamera/controls.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>
#include <libcamera/version.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "moccd/hal/removed_device_node.hpp"
#include "libcamera/completed_requests.hpp"
#include "v4l2/pixel_format.hpp"

// Written against the API that Debian 12's libcamera 0.0.3 and the current releases share:
// generateConfiguration() takes a std::vector of roles (a StreamRoles in 0.0.3, converted to a
// Span<const StreamRole> later), ControlList::get() returns std::optional, FrameBuffer planes
// carry a SharedFD, and the grey formats R16 and friends are not used (0.0.3 has R8, R10, R12).
#if LIBCAMERA_VERSION_MAJOR == 0 && LIBCAMERA_VERSION_MINOR == 0 && LIBCAMERA_VERSION_PATCH < 3
#error "moccd_hal_libcamera needs libcamera 0.0.3 or later"
#endif

namespace moccd {
namespace hal {
namespace lc = libcamera;

namespace {

constexpr std::uint64_t kNsPerMs = 1000000ull;

// libcamera formats whose samples the V4L2 grey conversions read, deepest first. Raw Bayer
// samples are taken as grey (a monochrome sensor reports R8/R10/R12; a Bayer sensor's raw values
// are still its intensities); colour comes last, as luma.
struct FormatMapping {
  lc::PixelFormat format;
  std::uint32_t v4l2;
  const char* note;  // how the samples are read, for reports
};
const FormatMapping kFormats[] = {
    {lc::formats::R12, V4L2_PIX_FMT_Y12, ""},
    {lc::formats::R10, V4L2_PIX_FMT_Y10, ""},
    {lc::formats::R10_CSI2P, V4L2_PIX_FMT_Y10P, ""},
    {lc::formats::R8, V4L2_PIX_FMT_GREY, ""},
    {lc::formats::SBGGR16, V4L2_PIX_FMT_Y16, " (raw Bayer as grey)"},
    {lc::formats::SGBRG16, V4L2_PIX_FMT_Y16, " (raw Bayer as grey)"},
    {lc::formats::SGRBG16, V4L2_PIX_FMT_Y16, " (raw Bayer as grey)"},
    {lc::formats::SRGGB16, V4L2_PIX_FMT_Y16, " (raw Bayer as grey)"},
    {lc::formats::SBGGR12, V4L2_PIX_FMT_Y12, " (raw Bayer as grey)"},
    {lc::formats::SGBRG12, V4L2_PIX_FMT_Y12, " (raw Bayer as grey)"},
    {lc::formats::SGRBG12, V4L2_PIX_FMT_Y12, " (raw Bayer as grey)"},
    {lc::formats::SRGGB12, V4L2_PIX_FMT_Y12, " (raw Bayer as grey)"},
    {lc::formats::SBGGR10, V4L2_PIX_FMT_Y10, " (raw Bayer as grey)"},
    {lc::formats::SGBRG10, V4L2_PIX_FMT_Y10, " (raw Bayer as grey)"},
    {lc::formats::SGRBG10, V4L2_PIX_FMT_Y10, " (raw Bayer as grey)"},
    {lc::formats::SRGGB10, V4L2_PIX_FMT_Y10, " (raw Bayer as grey)"},
    {lc::formats::SBGGR10_CSI2P, V4L2_PIX_FMT_Y10P, " (raw Bayer as grey)"},
    {lc::formats::SGBRG10_CSI2P, V4L2_PIX_FMT_Y10P, " (raw Bayer as grey)"},
    {lc::formats::SGRBG10_CSI2P, V4L2_PIX_FMT_Y10P, " (raw Bayer as grey)"},
    {lc::formats::SRGGB10_CSI2P, V4L2_PIX_FMT_Y10P, " (raw Bayer as grey)"},
    {lc::formats::SBGGR8, V4L2_PIX_FMT_GREY, " (raw Bayer as grey)"},
    {lc::formats::SGBRG8, V4L2_PIX_FMT_GREY, " (raw Bayer as grey)"},
    {lc::formats::SGRBG8, V4L2_PIX_FMT_GREY, " (raw Bayer as grey)"},
    {lc::formats::SRGGB8, V4L2_PIX_FMT_GREY, " (raw Bayer as grey)"},
    // Colour, as luma: all that libcamera's vimc pipeline offers. RGB888 is B, G, R in memory.
    {lc::formats::RGB888, V4L2_PIX_FMT_BGR24, " (colour as luma)"},
    {lc::formats::BGR888, V4L2_PIX_FMT_RGB24, " (colour as luma)"},
};

// The device nodes libcamera's pipeline handlers hold open.
const char* const kDeviceNodes[] = {"/dev/video", "/dev/media", "/dev/v4l-subdev"};

std::uint64_t frame_interval_ns(const LibcameraCaptureConfig& config) {
  const std::uint64_t ns = static_cast<std::uint64_t>(config.interval_numerator) * 1000000000ull /
                           std::max<std::uint32_t>(1, config.interval_denominator);
  return ns != 0 ? ns : 1000000000ull / 30;
}

}  // namespace

// The libcamera objects of one start(), and the completion handling they feed.
struct LibcameraCapture::Engine final : RequestRequeue {
  struct Mapping {
    void* address = nullptr;
    std::size_t length = 0;
    const std::uint8_t* data = nullptr;
  };
  struct Camera {
    std::shared_ptr<lc::Camera> camera;
    std::unique_ptr<lc::CameraConfiguration> configuration;
    std::unique_ptr<lc::FrameBufferAllocator> allocator;
    lc::Stream* stream = nullptr;
    std::vector<std::unique_ptr<lc::Request>> requests;  // cookie: camera << 8 | index
    Mapping mappings[capacity::kMaxCaptureBuffers];
    const GreyFormat* format = nullptr;
    std::size_t stride = 0;
    int width = 0;
    int height = 0;
    bool acquired = false;
    bool running = false;
    bool rate_set = false;
    std::string id;
    char description[96] = {};
  };

  std::unique_ptr<lc::CameraManager> manager;
  // The manager's list; every reference must be gone before the manager stops.
  std::vector<std::shared_ptr<lc::Camera>> listed;
  Camera cameras[capacity::kMaxCameras];
  int count = 0;
  CompletedRequests completed_requests;

  // libcamera's thread: what the backend reads of a finished request, copied.
  void completed(lc::Request* request) {
    const std::uint64_t c = request->cookie() >> 8;
    if (c >= static_cast<std::uint64_t>(count)) return;
    const Camera& cam = cameras[c];
    RequestOutcome outcome;
    outcome.buffer = static_cast<int>(request->cookie() & 0xff);
    const lc::FrameBuffer* buffer = request->findBuffer(cam.stream);
    if (request->status() == lc::Request::RequestCancelled || buffer == nullptr ||
        buffer->metadata().status == lc::FrameMetadata::FrameCancelled) {
      outcome.kind = RequestOutcome::Kind::kCancelled;
    } else {
      const lc::FrameMetadata& meta = buffer->metadata();
      outcome.kind = meta.status == lc::FrameMetadata::FrameSuccess ? RequestOutcome::Kind::kFrame
                                                                    : RequestOutcome::Kind::kFrameError;
      outcome.sequence = meta.sequence;
      const std::optional<std::int64_t> sensor = request->metadata().get(lc::controls::SensorTimestamp);
      outcome.timestamp_ns = sensor ? static_cast<std::uint64_t>(*sensor) : meta.timestamp;
      outcome.bytes_used = meta.planes().empty() ? 0 : meta.planes()[0].bytesused;
    }
    completed_requests.complete(static_cast<int>(c), outcome);
  }

  bool requeue(int camera, int buffer) override {
    Camera& cam = cameras[camera];
    if (buffer < 0 || buffer >= static_cast<int>(cam.requests.size())) return false;
    lc::Request* request = cam.requests[static_cast<std::size_t>(buffer)].get();
    request->reuse(lc::Request::ReuseBuffers);
    return cam.camera->queueRequest(request) >= 0;
  }
};

namespace {
// The engine stop() could not tear down, if any (see there): never freed.
LibcameraCapture::Engine* g_kept_engine = nullptr;
}  // namespace

LibcameraCapture::LibcameraCapture(const LibcameraCaptureConfig& config) : config_(config) {
  if (config_.camera_count < 1) config_.camera_count = 1;
  if (config_.camera_count > capacity::kMaxCameras) config_.camera_count = capacity::kMaxCameras;
}

LibcameraCapture::~LibcameraCapture() { stop(); }

const char* LibcameraCapture::stream_description(int camera) const {
  return engine_ ? engine_->cameras[camera].description : "";
}
const char* LibcameraCapture::camera_id(int camera) const {
  return engine_ ? engine_->cameras[camera].id.c_str() : "";
}
bool LibcameraCapture::frame_rate_set(int camera) const {
  return engine_ && engine_->cameras[camera].rate_set;
}

Status LibcameraCapture::start() {
  stop();
  if (g_kept_engine != nullptr) {
    error_.set("libcamera: a camera removed while streaming is kept (see stop()); libcamera allows "
               "no second camera manager in this process");
    return Status::kUnsupported;
  }
  stats_ = CaptureStats{};
  engine_ = std::make_unique<Engine>();
  Engine& e = *engine_;
  e.manager = std::make_unique<lc::CameraManager>();
  if (e.manager->start() < 0) {
    error_.set("libcamera: the camera manager does not start");
    engine_.reset();
    return Status::kIoError;
  }
  e.listed = e.manager->cameras();
  const std::vector<std::shared_ptr<lc::Camera>>& available = e.listed;
  std::size_t next_unnamed = 0;
  e.count = config_.camera_count;
  int widths[capacity::kMaxCameras] = {};
  int heights[capacity::kMaxCameras] = {};
  for (int c = 0; c < e.count; ++c) {
    Engine::Camera& cam = e.cameras[c];
    if (config_.camera_ids[c][0] != '\0') {
      cam.camera = e.manager->get(config_.camera_ids[c]);
    } else if (next_unnamed < available.size()) {
      cam.camera = available[next_unnamed++];
    }
    if (!cam.camera) {
      error_.set("libcamera: camera %d (%s) not found among %zu", c,
                 config_.camera_ids[c][0] != '\0' ? config_.camera_ids[c] : "any",
                 available.size());
      stop();
      return Status::kDeviceLost;
    }
    cam.id = cam.camera->id();
    if (cam.camera->acquire() < 0) {
      error_.set("%s: cannot acquire the camera (in use?)", cam.id.c_str());
      stop();
      return Status::kIoError;
    }
    cam.acquired = true;
    // Raw first (the sensor's own samples); pipelines without a raw stream offer a processed one.
    std::vector<lc::StreamRole> roles{lc::StreamRole::Raw};
    cam.configuration = cam.camera->generateConfiguration(roles);
    if (!cam.configuration || cam.configuration->size() != 1) {
      roles = {lc::StreamRole::VideoRecording};
      cam.configuration = cam.camera->generateConfiguration(roles);
    }
    if (!cam.configuration || cam.configuration->size() != 1) {
      error_.set("%s: no raw stream configuration", cam.id.c_str());
      stop();
      return Status::kUnsupported;
    }
    lc::StreamConfiguration& stream = cam.configuration->at(0);
    const FormatMapping* chosen = nullptr;
    const std::vector<lc::PixelFormat> offered = stream.formats().pixelformats();
    for (const FormatMapping& m : kFormats) {
      for (const lc::PixelFormat& f : offered) {
        if (chosen == nullptr && f == m.format) chosen = &m;
      }
    }
    if (chosen == nullptr) {
      error_.set("%s: offers no grey or raw format this backend reads", cam.id.c_str());
      stop();
      return Status::kUnsupported;
    }
    stream.pixelFormat = chosen->format;
    if (config_.width > 0 && config_.height > 0) {
      stream.size = lc::Size(static_cast<unsigned>(config_.width),
                             static_cast<unsigned>(config_.height));
    }
    stream.bufferCount = static_cast<unsigned>(config_.buffers_per_camera);
    const lc::Size asked = stream.size;
    if (cam.configuration->validate() == lc::CameraConfiguration::Invalid ||
        stream.pixelFormat != chosen->format || stream.size != asked) {
      error_.set("%s: refused %s %s, offers %s %s", cam.id.c_str(), chosen->format.toString().c_str(),
                 asked.toString().c_str(), stream.pixelFormat.toString().c_str(),
                 stream.size.toString().c_str());
      stop();
      return Status::kFormatError;
    }
    if (cam.camera->configure(cam.configuration.get()) < 0) {
      error_.set("%s: configure failed", cam.id.c_str());
      stop();
      return Status::kFormatError;
    }
    cam.stream = stream.stream();
    cam.format = find_grey_format(chosen->v4l2);
    cam.stride = stream.stride;
    cam.width = static_cast<int>(stream.size.width);
    cam.height = static_cast<int>(stream.size.height);
    std::snprintf(cam.description, sizeof cam.description, "%s %dx%d, %u bytes a line%s",
                  chosen->format.toString().c_str(), cam.width, cam.height,
                  static_cast<unsigned>(cam.stride), chosen->note);
    if (cam.width > capacity::kMaxImageWidth || cam.height > capacity::kMaxImageHeight) {
      error_.set("%s: %dx%d exceeds the image capacity", cam.id.c_str(), cam.width, cam.height);
      stop();
      return Status::kInvalidArgument;
    }

    cam.allocator = std::make_unique<lc::FrameBufferAllocator>(cam.camera);
    if (cam.allocator->allocate(cam.stream) < 0) {
      error_.set("%s: cannot allocate frame buffers", cam.id.c_str());
      stop();
      return Status::kIoError;
    }
    const auto& buffers = cam.allocator->buffers(cam.stream);
    const std::size_t n = std::min<std::size_t>(buffers.size(), capacity::kMaxCaptureBuffers);
    for (std::size_t i = 0; i < n; ++i) {
      const lc::FrameBuffer::Plane& plane = buffers[i]->planes().front();
      Engine::Mapping& m = cam.mappings[i];
      m.length = static_cast<std::size_t>(plane.offset) + plane.length;
      m.address = mmap(nullptr, m.length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
      if (m.address == MAP_FAILED) {
        m.address = nullptr;
        error_.set("%s: cannot map frame buffer %zu: %s", cam.id.c_str(), i, std::strerror(errno));
        stop();
        return Status::kIoError;
      }
      m.data = static_cast<const std::uint8_t*>(m.address) + plane.offset;
      std::unique_ptr<lc::Request> request =
          cam.camera->createRequest((static_cast<std::uint64_t>(c) << 8) | i);
      if (!request || request->addBuffer(cam.stream, buffers[i].get()) < 0) {
        error_.set("%s: cannot create request %zu", cam.id.c_str(), i);
        stop();
        return Status::kIoError;
      }
      cam.requests.push_back(std::move(request));
    }
    widths[c] = cam.width;
    heights[c] = cam.height;
    cam.camera->requestCompleted.connect(engine_.get(), &Engine::completed);
    Engine* engine = engine_.get();
    cam.camera->disconnected.connect(&cam, [engine, c]() { engine->completed_requests.disconnect(c); });
  }

  const std::uint64_t interval_ns = frame_interval_ns(config_);
  rules_ = pairing_rules_with_defaults(config_.pairing, config_.tolerance_ns, config_.partner_timeout_ns,
                                       config_.min_cameras_per_set, e.count, interval_ns);
  const Status status = pool_.allocate(e.count, widths, heights, error_);
  if (!ok(status)) {
    stop();
    return status;
  }
  RequestCamera streams[capacity::kMaxCameras];
  for (int c = 0; c < e.count; ++c) {
    const Engine::Camera& cam = e.cameras[c];
    streams[c].id = cam.id.c_str();
    streams[c].format = cam.format;
    streams[c].stride = cam.stride;
    streams[c].buffer_count = static_cast<int>(cam.requests.size());
    for (int i = 0; i < streams[c].buffer_count; ++i) streams[c].buffers[i] = cam.mappings[i].data;
  }
  e.completed_requests.reset(e.count, streams, rules_, config_.camera_timeout_ms, pool_, e);

  // Start every camera, then queue: free-running sensors start as close together as libcamera
  // allows.
  for (int c = 0; c < e.count; ++c) {
    Engine::Camera& cam = e.cameras[c];
    lc::ControlList controls(cam.camera->controls());
    if (config_.interval_numerator != 0 &&
        cam.camera->controls().find(&lc::controls::FrameDurationLimits) !=
            cam.camera->controls().end()) {
      const std::int64_t us = static_cast<std::int64_t>(interval_ns / 1000u);
      const std::array<std::int64_t, 2> limits{us, us};
      controls.set(lc::controls::FrameDurationLimits, lc::Span<const std::int64_t, 2>(limits));
      cam.rate_set = true;
    }
    if (cam.camera->start(&controls) < 0) {
      error_.set("%s: cannot start", cam.id.c_str());
      stop();
      return Status::kIoError;
    }
    cam.running = true;
  }
  for (int c = 0; c < e.count; ++c) {
    Engine::Camera& cam = e.cameras[c];
    for (std::unique_ptr<lc::Request>& request : cam.requests) {
      if (cam.camera->queueRequest(request.get()) < 0) {
        error_.set("%s: cannot queue a request", cam.id.c_str());
        stop();
        return Status::kIoError;
      }
    }
  }
  e.completed_requests.started();
  e.listed.clear();
  return Status::kOk;
}

// libcamera 0.0.3 cannot stop a camera whose device went away while requests were queued on it:
// STREAMOFF fails with ENODEV, the queued buffers never come back, and PipelineHandler::stop()
// asserts that none is left (pipeline_handler.cpp:343: the process aborts). libcamera learns of a
// removal only through udev's hotplug events; without them the backend tells it by a device node
// libcamera holds that is gone and a camera that completes no request. Nor can such a camera be
// destroyed unstopped: its pipeline's IPA thread still runs, and destroying a running thread ends
// the process (std::terminate). So the engine holding it is kept, never freed, until the process
// exits; the other cameras are stopped as usual. A kept engine's camera manager is the process's
// one (libcamera allows no second): start() then refuses.
void LibcameraCapture::stop() {
  if (!engine_) return;
  Engine& e = *engine_;
  const bool node_removed =
      holds_removed_file(kDeviceNodes, static_cast<int>(sizeof kDeviceNodes / sizeof kDeviceNodes[0]));
  const std::uint64_t silence_ns = 4 * frame_interval_ns(config_) + 100 * kNsPerMs;
  bool keep = false;
  for (int c = 0; c < capacity::kMaxCameras; ++c) {
    Engine::Camera& cam = e.cameras[c];
    if (!cam.camera) continue;
    if (cam.running && !e.completed_requests.can_stop(c, node_removed, silence_ns)) {
      keep = true;
      ++stats_.errors;
      error_.set("%s: removed while streaming; libcamera cannot stop it, so it is kept until the "
                 "process exits", cam.id.c_str());
      continue;
    }
    if (cam.running) cam.camera->stop();  // completes what is queued as cancelled
    cam.camera->requestCompleted.disconnect(engine_.get());
    cam.camera->disconnected.disconnect(&cam);
    cam.requests.clear();
    for (Engine::Mapping& m : cam.mappings) {
      if (m.address != nullptr) munmap(m.address, m.length);
      m = Engine::Mapping{};
    }
    if (cam.allocator && cam.stream != nullptr) cam.allocator->free(cam.stream);
    cam.allocator.reset();
    if (cam.acquired) cam.camera->release();
    cam.configuration.reset();
    cam.camera.reset();
  }
  if (keep) {
    g_kept_engine = engine_.release();
    return;
  }
  e.listed.clear();
  if (e.manager) e.manager->stop();
  engine_.reset();
}

void LibcameraCapture::release(const FrameSet* frames) { pool_.give_back(frames); }

Status LibcameraCapture::acquire(const FrameSet** frames, int timeout_ms) {
  if (frames == nullptr || !engine_) {
    error_.set("libcamera: acquire %s", engine_ ? "without an output" : "before start");
    return Status::kInvalidArgument;
  }
  return engine_->completed_requests.acquire(frames, timeout_ms, error_, stats_);
}

}  // namespace hal
}  // namespace moccd
