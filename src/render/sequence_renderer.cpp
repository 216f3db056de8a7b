#include "render/sequence_renderer.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "moccd/angles.hpp"
#include "moccd/io/rig_io.hpp"
#include "moccd/io/sequence.hpp"
#include "render/occluder.hpp"
#include "render/persons.hpp"
#include "render/pgm_writer.hpp"
#include "render/random.hpp"
#include "render/raycaster.hpp"
#include "render/rig_presets.hpp"
#include "render/scene_layout.hpp"
#include "render/sensor.hpp"

namespace moccd {
namespace render {
namespace {

constexpr double kDeg = kPi / 180.0;

bool make_dir(const std::string& path, std::string& error) {
  if (::mkdir(path.c_str(), 0777) == 0 || errno == EEXIST) return true;
  error = path + ": cannot create the folder";
  return false;
}

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The static part of one camera's view, shared by every frame.
struct CameraStatic {
  std::unique_ptr<CameraRays> rays;
  BackgroundView background;  // radiance after defocus, before the lens PSF
  Image background_final;     // background with the lens PSF: outside the actor's box as is
  Image flat;
};

Lighting make_lighting(std::uint64_t seed) {
  Random r(hash_key(seed, 0x11617));
  Lighting light;
  const double to_light_z = r.uniform(-0.7, -0.3);  // z, y, x: random.hpp says why
  const double to_light_y = r.uniform(-0.95, -0.6);
  const double to_light_x = r.uniform(-0.6, 0.4);
  light.to_light = Vec3(to_light_x, to_light_y, to_light_z).normalized();
  light.ambient = r.uniform(0.28, 0.4);
  light.diffuse = r.uniform(0.65, 0.8);
  return light;
}

}  // namespace

Phi phi_of(const LimbPoints& p, double r1, double r4) {
  Phi phi;
  const Vec3 u = (p.p2 - p.p1).normalized();
  const Vec3 h = (p.p3 - p.p2).normalized();
  phi << p.p1.x(), p.p1.y(), p.p1.z(), -std::asin(std::clamp(u.z(), -1.0, 1.0)), std::atan2(u.y(), u.x()),
      -std::asin(std::clamp(h.z(), -1.0, 1.0)), std::atan2(h.y(), h.x()), r1, r4;
  return phi;
}

Phi coarse_init(const Phi& truth, std::uint64_t seed) {
  Random r(hash_key(seed, 0x1417));
  Phi init = truth;
  Vec3 direction = normal_vector_zyx(r);
  direction.normalize();
  const Vec3 offset = r.uniform(0.02, 0.04) * direction;
  for (int i = 0; i < 3; ++i) init(i) += offset(i);
  for (int i = kAlpha1; i <= kBeta2; ++i) {
    const double side = r.sign();
    init(i) = wrap_angle(truth(i) + side * r.uniform(2, 5) * kDeg);
  }
  for (int i = kR1; i <= kR4; ++i) {
    const double side = r.sign();
    init(i) = truth(i) * (1 + side * r.uniform(0.05, 0.12));
  }
  return init;
}

Status render_sequence(const SequenceSpec& spec, const std::string& dir_in, const Progress& progress,
                       std::string& error) {
  std::string dir = dir_in;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (spec.frames < 1 || spec.fps <= 0 || spec.distance < 0.3 || spec.max_value < 1 || spec.max_value > 65535 ||
      spec.motion_blur < 1 || spec.threads < 1 || !(spec.motion_speed > 0 && spec.motion_speed <= kMaxMotionSpeed)) {
    error = "render: frames, fps, distance, max_value, motion_blur, threads or motion_speed out of range";
    return Status::kInvalidArgument;
  }
  RigPreset preset;
  if (!make_rig(spec.rig, spec.seed, &preset, error, spec.resolution_scale)) return Status::kInvalidArgument;
  PhotoLibrary photos;
  if (!photos.load(spec.photo_dir.empty() ? default_photo_dir() : spec.photo_dir, error)) return Status::kMissing;
  const Rig& rig = preset.rig;
  const Person person = make_person(spec.person);

  // Trajectory, shifted in depth so the limb's mean distance from the rig is the requested one.
  const Motion motion(spec.motion, spec.configuration, spec.distance, spec.motion_speed * spec.frames / spec.fps,
                      spec.seed);
  auto pose_at = [&](double time) { return motion.pose(spec.motion_speed * time); };
  std::vector<ActorPose> poses(static_cast<std::size_t>(spec.frames));
  Actor planner(person, spec.configuration);
  Vec3 limb_centre = Vec3::Zero();
  for (int pass = 0; pass < 3; ++pass) {
    double mean_distance = 0;
    limb_centre.setZero();
    for (int f = 0; f < spec.frames; ++f) {
      ActorPose& pose = poses[static_cast<std::size_t>(f)];
      if (pass == 0) pose = pose_at(f / spec.fps);
      planner.set_pose(pose);
      const LimbPoints p = planner.points();
      const Vec3 centre = (p.p1 + p.p2 + p.p3) / 3.0;
      mean_distance += centre.norm() / spec.frames;
      limb_centre += centre / spec.frames;
    }
    for (ActorPose& pose : poses) pose.elbow.z() += spec.distance - mean_distance;
  }
  // Leaving the view: the sideways shift comes on top, after the depth is set from the motion.
  const double duration = spec.frames / spec.fps;
  auto leave_offset = [&](double time) { return spec.leave_view ? leave_view_offset(time, duration, spec.distance) : 0.0; };
  for (int f = 0; f < spec.frames; ++f) poses[static_cast<std::size_t>(f)].elbow.x() += leave_offset(f / spec.fps);
  const Occluder occluder = make_occluder(spec.distance, duration);

  // Files that describe the sequence.
  if (!make_dir(dir, error)) return Status::kIoError;
  ::unlink((dir + "/" + kCompleteMarker).c_str());
  for (int c = 0; c < rig.camera_count; ++c) {
    if (!make_dir(dir + "/cam" + std::to_string(c), error)) return Status::kIoError;
  }
  if (spec.labels) {
    if (!make_dir(dir + "/labels", error)) return Status::kIoError;
    for (int c = 0; c < rig.camera_count; ++c) {
      if (!make_dir(dir + "/labels/cam" + std::to_string(c), error)) return Status::kIoError;
    }
  }
  std::vector<GroundTruthRow> truth(static_cast<std::size_t>(spec.frames));
  for (int f = 0; f < spec.frames; ++f) {
    planner.set_pose(poses[static_cast<std::size_t>(f)]);
    truth[static_cast<std::size_t>(f)] = GroundTruthRow{f, planner.points()};
  }
  SequenceInfo info;
  info.name = spec.name;
  info.frames = spec.frames;
  info.fps = spec.fps;
  info.person.forearm_length = person.forearm_length;
  info.person.hand_length = planner.declared_hand_length();
  info.init = coarse_init(phi_of(truth[0].points, planner.radius_elbow(), planner.radius_wrist()), spec.seed);
  info.configuration = configuration_name(spec.configuration);
  info.motion = motion_name(spec.motion);
  Status s = save_sequence_info(dir, info, error);
  if (ok(s)) s = save_ground_truth(dir, truth, error);
  if (ok(s)) s = save_rig(dir + "/rig.yaml", rig, error);
  if (!ok(s)) return s;
  {
    // Synchronised cameras: one trigger, a few microseconds of jitter between them.
    Random r(hash_key(spec.seed, 0x7135));
    const std::string path = dir + "/timestamps.csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      error = path + ": cannot create";
      return Status::kIoError;
    }
    std::fprintf(f, "frame,camera,t_ns\n");
    const long long base = 1000000000LL;
    for (int frame = 0; frame < spec.frames; ++frame) {
      for (int c = 0; c < rig.camera_count; ++c) {
        const long long t = base + std::llround(frame * 1e9 / spec.fps) + std::llround(8000 * r.normal());
        std::fprintf(f, "%d,%d,%lld\n", frame, c, t);
      }
    }
    if (std::fclose(f) != 0) {
      error = path + ": write failed";
      return Status::kIoError;
    }
  }

  // Static views, one camera per thread.
  const Lighting light = make_lighting(spec.seed);
  LayoutParameters layout;
  layout.distance = spec.distance;
  layout.limb_centre = limb_centre;
  layout.seed = spec.seed;
  const StaticScene scene = make_scene(layout, photos);
  const SensorModel sensor;
  std::vector<CameraStatic> views(static_cast<std::size_t>(rig.camera_count));
  for (int c = 0; c < rig.camera_count; ++c) {
    CameraStatic& v = views[static_cast<std::size_t>(c)];
    v.rays = std::make_unique<CameraRays>(rig.cameras[c]);
    v.background = BackgroundView{Image(v.rays->width(), v.rays->height()), Image(v.rays->width(), v.rays->height())};
  }
  {
    // Bands of rows of every camera, shared by the threads.
    constexpr int kBand = 16;
    std::vector<std::pair<int, int>> bands;
    for (int c = 0; c < rig.camera_count; ++c)
      for (int y = 0; y < views[static_cast<std::size_t>(c)].rays->height(); y += kBand) bands.emplace_back(c, y);
    std::atomic<std::size_t> next_band{0};
    auto band_worker = [&] {
      for (std::size_t b = next_band++; b < bands.size(); b = next_band++) {
        CameraStatic& v = views[static_cast<std::size_t>(bands[b].first)];
        render_background_rows(scene, *v.rays, light, 2, bands[b].second,
                               std::min(bands[b].second + kBand, v.rays->height()), v.background);
      }
    };
    std::vector<std::thread> workers;
    for (int t = 0; t < spec.threads; ++t) workers.emplace_back(band_worker);
    for (std::thread& t : workers) t.join();
  }
  for (int c = 0; c < rig.camera_count; ++c) {
    CameraStatic& v = views[static_cast<std::size_t>(c)];
    // Defocus of the background (focused on the limb, the wall is 1.3-1.8 m further).
    gaussian_blur(v.background.radiance, 0.45);
    v.background_final = v.background.radiance;
    gaussian_blur(v.background_final, sensor.psf_sigma);
    v.flat = flat_field(v.rays->width(), v.rays->height(), preset.response[c], sensor,
                        hash_key(spec.seed, static_cast<std::uint64_t>(c)));
  }

  // Frames: every (frame, camera) is one task.
  const int total = spec.frames * rig.camera_count;
  std::atomic<int> next{0}, done{0};
  std::mutex error_mutex;
  std::string first_error;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    Actor actor(person, spec.configuration);
    std::vector<std::uint16_t> samples;
    std::vector<std::uint8_t> labels;
    for (int task = next++; task < total; task = next++) {
      const int frame = task / rig.camera_count, c = task % rig.camera_count;
      const CameraStatic& v = views[static_cast<std::size_t>(c)];
      const Camera& camera = rig.cameras[c];
      const int w = v.rays->width(), h = v.rays->height();
      Image composite = v.background.radiance;
      PixelBox box{w, h, 0, 0};
      if (spec.labels) labels.assign(static_cast<std::size_t>(w) * h, 0);
      // Motion blur: average the actor over time samples within the exposure, centred on the
      // frame time (which is the time of the ground truth).
      Image accumulated;
      for (int k = 0; k < spec.motion_blur; ++k) {
        ActorPose pose = poses[static_cast<std::size_t>(frame)];
        if (spec.motion_blur > 1) {
          const double dt = spec.exposure_time * ((k + 0.5) / spec.motion_blur - 0.5);
          pose = pose_at(frame / spec.fps + dt);
          pose.elbow.z() = poses[static_cast<std::size_t>(frame)].elbow.z() +
                           (pose.elbow.z() - pose_at(frame / spec.fps).elbow.z());
          pose.elbow.x() += leave_offset(frame / spec.fps + dt);
        }
        actor.set_pose(pose);
        const PixelBox b = actor_box(actor, camera);
        Image layer = v.background.radiance;
        const bool centre_sample = k == spec.motion_blur / 2;
        render_actor(actor, *v.rays, v.background, light, b, layer, spec.labels && centre_sample ? &labels : nullptr);
        if (spec.motion_blur == 1) {
          composite = std::move(layer);
        } else {
          if (k == 0) accumulated = Image(w, h);
          for (std::size_t i = 0; i < layer.pixels.size(); ++i) accumulated.pixels[i] += layer.pixels[i] / spec.motion_blur;
        }
        box = PixelBox{std::min(box.x0, b.x0), std::min(box.y0, b.y0), std::max(box.x1, b.x1), std::max(box.y1, b.y1)};
      }
      if (spec.motion_blur > 1) composite = std::move(accumulated);
      if (spec.occluder) {
        // The pole at the frame time, over limb and scene (it is nearer than both).
        const PixelBox b = paint_occluder(occluder, frame / spec.fps, *v.rays, light, composite,
                                          spec.labels ? &labels : nullptr);
        if (!b.empty())
          box = PixelBox{std::min(box.x0, b.x0), std::min(box.y0, b.y0), std::max(box.x1, b.x1), std::max(box.y1, b.y1)};
      }
      Image lens = v.background_final;
      const int margin = static_cast<int>(std::ceil(3 * sensor.psf_sigma)) + 1;
      if (!box.empty()) {
        const PixelBox grown{std::max(0, box.x0 - margin), std::max(0, box.y0 - margin), std::min(w, box.x1 + margin),
                             std::min(h, box.y1 + margin)};
        gaussian_blur_box(composite, lens, sensor.psf_sigma, grown);
      }
      expose(lens, v.flat, preset.response[c], sensor, spec.max_value,
             hash_key(spec.seed, static_cast<std::uint64_t>(frame), static_cast<std::uint64_t>(c), 0x5E50),
             samples);
      char name[64];
      frame_image_path("", c, frame, name, sizeof name);
      std::string message;
      bool written = write_pgm(dir + name, w, h, spec.max_value, samples, message);
      if (written && spec.labels) written = write_pgm8(dir + "/labels" + name, w, h, labels, message);
      if (!written) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = message;
        failed = true;
      }
      ++done;
    }
  };
  std::vector<std::thread> workers;
  for (int t = 0; t < spec.threads; ++t) workers.emplace_back(worker);
  while (done.load() < total) {
    if (progress) progress(done.load(), total);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (failed.load()) break;
  }
  for (std::thread& t : workers) t.join();
  if (progress) progress(done.load(), total);
  if (!first_error.empty()) {
    error = first_error;
    return Status::kIoError;
  }
  const std::string marker = dir + "/" + kCompleteMarker;
  std::FILE* f = std::fopen(marker.c_str(), "w");
  if (f == nullptr || std::fprintf(f, "%s seed %llu frames %d\n", spec.name.c_str(),
                                   static_cast<unsigned long long>(spec.seed), spec.frames) < 0 ||
      std::fclose(f) != 0) {
    error = marker + ": cannot write the completion marker";
    return Status::kIoError;
  }
  return Status::kOk;
}

}  // namespace render
}  // namespace moccd
