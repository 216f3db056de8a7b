// load_sequence on an arbitrary sequence.yaml next to a valid rig.yaml. A sequence it accepts must
// be usable as the documented format promises: frames >= 1, fps in (0, 10000], plausible limb
// lengths, a finite initial pose with positive radii.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"
#include "moccd/io/sequence.hpp"

namespace {
const char kRig[] =
    "version: 1\n"
    "cameras:\n"
    "  - name: cam0\n"
    "    resolution: [64, 48]\n"
    "    intrinsics: [60.0, 60.0, 31.5, 23.5]\n"
    "    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]\n"
    "    T_cam_world: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool rig_written = [] {
    moccd::fuzz::write_input("rig.yaml", reinterpret_cast<const std::uint8_t*>(kRig),
                             std::strlen(kRig));
    return true;
  }();
  (void)rig_written;
  moccd::fuzz::write_input("sequence.yaml", data, size);
  moccd::SequenceInfo info;
  moccd::Rig rig;
  std::string error;
  const moccd::Status status = moccd::load_sequence(moccd::fuzz::work_dir(), info, rig, error);
  if (!moccd::ok(status)) {
    if (error.empty()) moccd::fuzz::broken("a failed read gave no message");
    return 0;
  }
  moccd::fuzz::check_rig_result(status, rig, error);
  if (info.frames < 1 || !(info.fps > 0 && info.fps <= 10000)) moccd::fuzz::broken("frames, fps");
  if (!(info.person.forearm_length > 0 && info.person.hand_length > 0)) moccd::fuzz::broken("person");
  if (!info.init.allFinite() || !(info.init(moccd::kR1) > 0 && info.init(moccd::kR4) > 0))
    moccd::fuzz::broken("initial pose");
  if (info.name.empty() || info.camera_count != rig.camera_count) moccd::fuzz::broken("name, cameras");
  return 0;
}
