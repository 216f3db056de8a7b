#include "sequence_run.hpp"

#include <sys/stat.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "file/file_capture.hpp"
#include "moccd/hal/camera_screen.hpp"
#include "moccd/angles.hpp"
#include "moccd/eval/tool_input.hpp"
#include "moccd/moccd_method.hpp"
#include "method_factory.hpp"
#include "overlay.hpp"

namespace moccd {
namespace eval {

bool prepare_sequence(const std::string& dir, const EvalOptions& options, SequenceJob& job,
                      std::string& error) {
  job.dir = dir;
  while (job.dir.size() > 1 && job.dir.back() == '/') job.dir.pop_back();
  struct stat st;
  if (::stat(job.dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    error = job.dir + ": not a readable sequence folder (no such directory)";
    return false;
  }
  std::vector<GroundTruthRow> rows;
  if (!load_sequence_with_truth(job.dir, job.info, job.rig, rows, error)) return false;
  for (const GroundTruthRow& row : rows) {
    if (row.frame >= job.info.frames) break;  // rows past the last frame score nothing
    job.truth.add(row.frame, row.points);
  }
  if (options.cameras.empty()) {
    // Every camera of the rig that tracker.camera_mask (of --config or --set; default all) keeps.
    const unsigned mask = options.tracker.config().camera_mask;
    job.camera_mask = static_cast<std::uint8_t>(((1u << job.rig.camera_count) - 1u) & mask);
    if (job.camera_mask == 0) {
      error = job.dir + ": tracker.camera_mask " + std::to_string(mask) + " keeps none of the " +
              std::to_string(job.rig.camera_count) + " cameras of rig.yaml";
      return false;
    }
  } else {
    job.camera_mask = 0;
    for (const int c : options.cameras) {
      if (c >= job.rig.camera_count) {
        error = job.dir + ": --cameras asks for camera " + std::to_string(c) + " but rig.yaml has " +
                std::to_string(job.rig.camera_count) + " cameras";
        return false;
      }
      job.camera_mask = static_cast<std::uint8_t>(job.camera_mask | (1u << c));
    }
  }
  return true;
}

namespace {
// The standard deviation along a point's least certain direction, from its covariance.
double largest_sigma(const Mat3& cov) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eigen.eigenvalues()(2)));
}
}  // namespace

std::string trace_csv(const std::vector<SequenceRun>& runs) {
  std::string text =
      "sequence,frame,state,pose_valid,winner_model,rule,confirmation,separation,"
      "prediction_distance,iterations,converged,failure,cameras_used,error_p1_m,error_p2_m,"
      "error_p3_m,p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z,alpha1,beta1,alpha2,beta2,r1,r4,"
      "sigma_p1_m,sigma_p2_m,sigma_p3_m\n";
  char line[1024];
  for (const SequenceRun& run : runs) {
    for (const FrameTrace& row : run.trace) {
      const TrackOutput& o = row.out;
      char errors[96] = ",,";
      if (row.has_truth) {
        std::snprintf(errors, sizeof errors, "%.4f,%.4f,%.4f", row.error_m[0], row.error_m[1],
                      row.error_m[2]);
      }
      // The reported estimate, valid or not: where the track went, for a person to follow it.
      const LimbPoints& p = o.points;
      std::snprintf(line, sizeof line,
                    "%s,%d,%s,%d,%s,%s,%.3f,%.3f,%.3f,%d,%d,%s,%d,%s,"
                    "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                    "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                    run.score.name.c_str(), row.frame, track_state_name(o.state),
                    o.pose_valid ? 1 : 0, o.winner >= 0 ? motion_model_name(o.winner_model) : "",
                    wta_rule_name(o.rule), o.confirmation, o.separation, o.prediction_distance,
                    o.iterations, o.converged ? 1 : 0, fit_failure_name(o.failure),
                    o.cameras_used, errors, p.p1.x(), p.p1.y(), p.p1.z(), p.p2.x(), p.p2.y(),
                    p.p2.z(), p.p3.x(), p.p3.y(), p.p3.z(), o.phi[kAlpha1], o.phi[kBeta1],
                    o.phi[kAlpha2], o.phi[kBeta2], o.phi[kR1], o.phi[kR4], largest_sigma(o.point_cov[0]),
                    largest_sigma(o.point_cov[1]), largest_sigma(o.point_cov[2]));
      text += line;
    }
  }
  return text;
}

std::string bank_trace_csv(const std::vector<SequenceRun>& runs) {
  std::string text =
      "sequence,frame,instance,model,won,usable,start_error_p1_m,start_error_p2_m,"
      "start_error_p3_m,fit_error_p1_m,fit_error_p2_m,fit_error_p3_m,confirmation,separation,"
      "distance,iterations\n";
  char line[512];
  for (const SequenceRun& run : runs) {
    for (const BankTrace& b : run.bank) {
      char errors[160] = ",,,,,";
      if (b.has_truth) {
        std::snprintf(errors, sizeof errors, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", b.start_error_m[0],
                      b.start_error_m[1], b.start_error_m[2], b.fit_error_m[0], b.fit_error_m[1],
                      b.fit_error_m[2]);
      }
      std::snprintf(line, sizeof line, "%s,%d,%d,%s,%d,%d,%s,%.3f,%.3f,%.3f,%d\n",
                    run.score.name.c_str(), b.frame, b.instance, motion_model_name(b.model),
                    b.won ? 1 : 0, b.usable ? 1 : 0, errors, b.confirmation, b.separation,
                    b.distance, b.iterations);
      text += line;
    }
  }
  return text;
}

namespace {

// Appends one BankTrace per instance of the tracker's bank for the frame just stepped.
void add_bank_rows(const Tracker& tracker, int frame, int winner, const LimbPoints* truth,
                   std::vector<BankTrace>& rows) {
  const TrackerConfig& config = tracker.config();
  const PhiCov prior = config.prior_sigma.cwiseProduct(config.prior_sigma).asDiagonal();
  const Eigen::LDLT<PhiCov> factor(prior);
  for (int i = 0; i < tracker.instance_count(); ++i) {
    const MoccdResult& r = tracker.instance(i).result();
    BankTrace b;
    b.frame = frame;
    b.instance = i;
    b.model = config.models[i];
    b.won = i == winner;
    b.usable = r.usable();
    b.confirmation = r.confirmation;
    b.separation = r.separation;
    b.iterations = r.iterations;
    const Phi delta = phi_difference(r.mean, tracker.start_of(i));
    b.distance = std::sqrt(std::max<Real>(0, delta.dot(factor.solve(delta))));
    b.has_truth = truth != nullptr;
    if (truth != nullptr) {
      const LimbPoints start = limb_points(tracker.start_of(i), tracker.person());
      const LimbPoints fit = limb_points(r.mean, tracker.person());
      b.start_error_m[0] = (start.p1 - truth->p1).norm();
      b.start_error_m[1] = (start.p2 - truth->p2).norm();
      b.start_error_m[2] = (start.p3 - truth->p3).norm();
      b.fit_error_m[0] = (fit.p1 - truth->p1).norm();
      b.fit_error_m[1] = (fit.p2 - truth->p2).norm();
      b.fit_error_m[2] = (fit.p3 - truth->p3).norm();
    }
    rows.push_back(b);
  }
}

}  // namespace

SequenceRun run_sequence(const SequenceJob& job, const EvalOptions& options,
                         std::atomic<long>& frames_done) {
  SequenceRun run;
  SequenceScorer scorer(job.info.name);
  const auto finish = [&](const std::string& error) {
    run.error = error;
    run.score = scorer.result();
    return run;
  };

  hal::FileCaptureConfig config;
  config.sequence_dir = job.dir;
  config.camera_mask = job.camera_mask;
  // Large (a frame pool and its bookkeeping): on the heap, one per running sequence.
  auto capture = std::make_unique<hal::FileCapture>(config);
  if (!ok(capture->init_status()) || !ok(capture->start())) {
    return finish(job.dir + ": " + capture->last_error().c_str());
  }
  // As the daemon's pipeline: the screen's defaults, its skew tolerance the file HAL's pairing.
  hal::CameraScreen screen(hal::CameraScreenConfig{}, *capture);
  hal::ScreenedSet screened;

  std::string error;
  std::unique_ptr<TrackingMethod> method = make_method(options, error);
  if (method == nullptr) return finish(error);
  if (!ok(method->init(job.rig, job.info.person, job.info.init, job.camera_mask, error))) {
    return finish(job.dir + ": " + method->name() + " init failed: " + error);
  }

  std::unique_ptr<OverlayWriter> overlay;
  if (!options.overlay_dir.empty()) {
    overlay = std::make_unique<OverlayWriter>(options.overlay_dir, job.info.name, job.rig,
                                              job.info.person,
                                              options.tracker.config().moccd.hand_outline);
    if (!overlay->ready(error)) return finish(error);
  }

  run.step_ms.reserve(static_cast<std::size_t>(job.info.frames));
  std::uint64_t errors_seen = 0;
  for (;;) {
    const hal::FrameSet* set = nullptr;
    const Status got = capture->acquire(&set, 1000);
    if (got == Status::kEndOfStream) break;
    if (!ok(got)) {
      capture->stop();
      return finish(job.dir + ": " + capture->last_error().c_str());
    }
    if (capture->stats().errors > errors_seen) {
      run.missing_images += static_cast<int>(capture->stats().errors - errors_seen);
      errors_seen = capture->stats().errors;
      if (run.first_missing.empty()) run.first_missing = capture->last_error().c_str();
    }
    // A camera left out by the screen reaches the method as a missing one, and the method's time
    // is that of the cameras kept.
    screen.screen(*set, screened);
    run.skewed_images += screened.skewed;
    run.frozen_images += screened.frozen;
    run.unstructured_images += screened.unstructured;
    const ImageView* images = screened.images;
    TrackOutput out;
    const auto t0 = std::chrono::steady_clock::now();
    const Status stepped = method->step(set->frame_index, screened.timestamp_ns, images, out);
    const auto t1 = std::chrono::steady_clock::now();
    run.step_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (!ok(stepped)) {
      capture->release(set);
      capture->stop();
      return finish(job.dir + ": frame " + std::to_string(set->frame_index) + ": " +
                    method->name() + " step failed (" + status_name(stepped) + ")");
    }
    const int frame = static_cast<int>(set->frame_index);
    const LimbPoints* truth = job.truth.at(frame);
    scorer.add_frame(out.points, out.pose_valid, truth);
    if (!options.trace_file.empty()) {
      FrameTrace row;
      row.frame = frame;
      row.out = out;
      row.has_truth = truth != nullptr;
      if (truth != nullptr) {
        row.error_m[0] = (out.points.p1 - truth->p1).norm();
        row.error_m[1] = (out.points.p2 - truth->p2).norm();
        row.error_m[2] = (out.points.p3 - truth->p3).norm();
      }
      run.trace.push_back(row);
    }
    if (!options.bank_trace_file.empty()) {
      // parse_options allows --bank-trace with --method moccd only.
      const auto* moccd = dynamic_cast<const MoccdMethod*>(method.get());
      if (moccd != nullptr) add_bank_rows(moccd->tracker(), frame, out.winner, truth, run.bank);
    }
    if (overlay != nullptr && frame % options.overlay_every == 0) {
      if (!overlay->write(frame, images, job.camera_mask, out, truth, error)) {
        capture->release(set);
        capture->stop();
        return finish(error);
      }
      run.overlays_written += overlay->cameras_written();
    }
    capture->release(set);
    frames_done.fetch_add(1, std::memory_order_relaxed);
  }
  capture->stop();
  run.score = scorer.result();
  return run;
}

}  // namespace eval
}  // namespace moccd
