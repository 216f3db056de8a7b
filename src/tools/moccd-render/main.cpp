// moccd-render: renders benchmark sequences in the shared format (docs: dataset-format.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "render/benchmark_suite.hpp"
#include "render/contact_sheet.hpp"
#include "render/sequence_renderer.hpp"

namespace {

using moccd::render::SequenceSpec;

void usage() {
  std::fprintf(stderr,
      "usage: moccd-render --out DIR [--suite standard|short|validation|occlusion|ranking --sequence NAME] [options]\n"
      "       moccd-render --list [--suite standard|short|validation|occlusion|ranking]\n"
      "Renders one sequence into DIR: a suite entry (--suite, --sequence) or a custom one.\n"
      "  --configuration C   outstretched | fist | cup | wrench | pointing   (default fist)\n"
      "  --motion M          screw | depth | lateral | pointing              (default screw)\n"
      "  --person P          1..4 (default 1)          --distance D  metres (default 1.2)\n"
      "  --frames N          (default 120)             --fps F       (default 15)\n"
      "  --speed S           the motion S times as fast, same frame rate (default 1, at most 8)\n"
      "  --seed S            (default 1)               --name N      (default: folder name)\n"
      "  --rig R             digiclops | stereo | mono | wide | pinhole (default digiclops)\n"
      "  --scale S           sensor scale (default 1: 640x480; 0.5: 320x240, same field of view)\n"
      "  --motion-blur K     time samples per exposure (default 1: none)\n"
      "  --bits B            8, 10, 12 or 16 bits per sample (default 8)\n"
      "  --labels            also write labels/camN/NNNNNN.pgm (0 scene, 1 torso, 2 upper arm,\n"
      "                      3 forearm, 4 hand, 5 held object)\n"
      "  --occluder          a pole crosses the view in front of the limb (middle half)\n"
      "  --leave-view        the person moves out of the view and back (30 to 75 %% of it)\n"
      "  --threads T         (default: hardware threads, at most 2)\n"
      "  --photos DIR        background photographs (default opencv-doc's examples/data)\n"
      "  --contact-sheet F   where to write the contact sheet (default DIR/contact_sheet.png)\n"
      "  --no-contact-sheet\n");
}

void print_progress(const std::string& name, int done, int total, double seconds) {
  const int width = 30;
  const int filled = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r%-26s [%.*s%*s] %3d%%  %d/%d images  %.0f s", name.c_str(), filled,
               "##############################", width - filled, "", total > 0 ? 100 * done / total : 100, done,
               total, seconds);
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, suite_name = "standard", sequence, contact_sheet;
  bool list = false, sheet = true, from_suite = false;
  SequenceSpec spec;
  spec.threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  auto need = [&](int& i) -> const char* {
    if (i + 1 >= argc) {
      std::fprintf(stderr, "moccd-render: %s needs a value\n", argv[i]);
      std::exit(2);
    }
    return argv[++i];
  };
  std::vector<std::pair<std::string, std::string>> options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--list") {
      list = true;
    } else if (a == "--labels") {
      spec.labels = true;
    } else if (a == "--occluder") {
      spec.occluder = true;
    } else if (a == "--leave-view") {
      spec.leave_view = true;
    } else if (a == "--no-contact-sheet") {
      sheet = false;
    } else if (a == "--out") {
      out = need(i);
    } else if (a == "--suite") {
      suite_name = need(i);
      from_suite = true;
    } else if (a == "--sequence") {
      sequence = need(i);
      from_suite = true;
    } else if (a == "--contact-sheet") {
      contact_sheet = need(i);
    } else if (a.rfind("--", 0) == 0) {
      options.emplace_back(a, need(i));
    } else {
      std::fprintf(stderr, "moccd-render: unexpected argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  std::vector<SequenceSpec> suite;
  if (!moccd::render::suite_by_name(suite_name, &suite)) {
    std::fprintf(stderr, "moccd-render: unknown suite '%s' (standard, short, validation, occlusion, ranking)\n", suite_name.c_str());
    return 2;
  }
  if (list) {
    for (const SequenceSpec& s : suite) std::printf("%s %d\n", s.name.c_str(), s.frames);
    return 0;
  }
  if (out.empty()) {
    usage();
    return 2;
  }
  if (from_suite) {
    bool found = false;
    for (const SequenceSpec& s : suite) {
      if (s.name == sequence) {
        const int threads = spec.threads;
        const bool labels = spec.labels;
        spec = s;
        spec.threads = threads;
        spec.labels = labels;
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "moccd-render: no sequence '%s' in suite '%s' (see --list)\n", sequence.c_str(),
                   suite_name.c_str());
      return 2;
    }
  } else {
    std::string base = out;
    while (base.size() > 1 && base.back() == '/') base.pop_back();
    spec.name = base.substr(base.find_last_of('/') + 1);
  }
  for (const auto& [key, value] : options) {
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool numeric = end != value.c_str() && *end == '\0';
    bool good = true;
    if (key == "--configuration") {
      good = moccd::render::parse_configuration(value, &spec.configuration);
    } else if (key == "--motion") {
      good = moccd::render::parse_motion(value, &spec.motion);
    } else if (key == "--person") {
      good = numeric && number >= 1 && number <= 4;
      spec.person = static_cast<int>(number) - 1;
    } else if (key == "--distance") {
      good = numeric && number >= 0.4 && number <= 5;
      spec.distance = number;
    } else if (key == "--frames") {
      good = numeric && number >= 1 && number <= 100000;
      spec.frames = static_cast<int>(number);
    } else if (key == "--fps") {
      good = numeric && number > 0 && number <= 1000;
      spec.fps = number;
    } else if (key == "--speed") {
      good = numeric && number > 0 && number <= moccd::render::kMaxMotionSpeed;
      spec.motion_speed = number;
    } else if (key == "--seed") {
      good = numeric && number >= 0;
      spec.seed = std::strtoull(value.c_str(), nullptr, 10);
    } else if (key == "--name") {
      spec.name = value;
    } else if (key == "--rig") {
      spec.rig = value;
    } else if (key == "--scale") {
      good = numeric && number >= 0.1 && number <= 2;
      spec.resolution_scale = number;
    } else if (key == "--motion-blur") {
      good = numeric && number >= 1 && number <= 16;
      spec.motion_blur = static_cast<int>(number);
    } else if (key == "--bits") {
      good = numeric && (number == 8 || number == 10 || number == 12 || number == 16);
      spec.max_value = (1 << static_cast<int>(number)) - 1;
    } else if (key == "--threads") {
      good = numeric && number >= 1 && number <= 64;
      spec.threads = static_cast<int>(number);
    } else if (key == "--photos") {
      spec.photo_dir = value;
    } else {
      std::fprintf(stderr, "moccd-render: unknown option %s\n", key.c_str());
      usage();
      return 2;
    }
    if (!good) {
      std::fprintf(stderr, "moccd-render: bad value '%s' for %s\n", value.c_str(), key.c_str());
      return 2;
    }
  }

  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::string error;
  const moccd::Status s = moccd::render::render_sequence(
      spec, out, [&](int done, int total) { print_progress(spec.name, done, total, seconds()); }, error);
  std::fprintf(stderr, "\n");
  if (!moccd::ok(s)) {
    std::fprintf(stderr, "moccd-render: %s\n", error.c_str());
    return 1;
  }
  if (sheet) {
    if (contact_sheet.empty()) contact_sheet = out + "/contact_sheet.png";
    if (!moccd::ok(moccd::render::make_contact_sheet(out, contact_sheet, 4, error))) {
      std::fprintf(stderr, "moccd-render: %s\n", error.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "%s: %d frames x %s in %.1f s\n", spec.name.c_str(), spec.frames, spec.rig.c_str(),
               seconds());
  return 0;
}
