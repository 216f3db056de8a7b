#include "sequence_fixture.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "moccd/io/sequence.hpp"

namespace moccd {
namespace test {

TempDir::TempDir() {
  char pattern[] = "/tmp/moccd_test_XXXXXX";
  const char* made = ::mkdtemp(pattern);
  if (made == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = made;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

void write_text(const std::string& path, const std::string& text) { write_bytes(path, text); }

std::uint16_t test_sample(int frame, int camera, int x, int y, int maxval) {
  const long v = 977L * frame + 131L * camera + 17L * x + 263L * y + 5;
  return static_cast<std::uint16_t>(v % (maxval + 1));
}

void write_test_pgm(const std::string& path, int frame, int camera, int width, int height,
                    int maxval, const std::string& comment) {
  std::string bytes = "P5\n";
  if (!comment.empty()) bytes += "# " + comment + "\n";
  bytes += std::to_string(width) + " " + std::to_string(height) + "\n" + std::to_string(maxval) +
           "\n";
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint16_t v = test_sample(frame, camera, x, y, maxval);
      if (maxval < 256) {
        bytes += static_cast<char>(v);
      } else {
        bytes += static_cast<char>(v >> 8);
        bytes += static_cast<char>(v & 0xFF);
      }
    }
  }
  write_bytes(path, bytes);
}

std::int64_t recorded_time(int frame, int camera) {
  return 5000000000LL + 40000000LL * frame + 250000LL * camera;
}

void write_small_sequence(const std::string& dir, const SmallSequence& s) {
  std::string rig = "version: 1\ncameras:\n";
  for (int c = 0; c < s.cameras; ++c) {
    const double tx = -0.1 * c;
    char text[1024];
    std::snprintf(text, sizeof text,
                  "  - name: cam%d\n"
                  "    resolution: [%d, %d]\n"
                  "    intrinsics: [20.0, 20.0, %.1f, %.1f]\n"
                  "    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]\n"
                  "    T_cam_world: [1, 0, 0, %.3f,\n"
                  "                  0, 1, 0, 0,\n"
                  "                  0, 0, 1, 0,\n"
                  "                  0, 0, 0, 1]\n",
                  c, s.width, s.height, (s.width - 1) / 2.0, (s.height - 1) / 2.0, tx);
    rig += text;
  }
  write_text(dir + "/rig.yaml", rig);
  char sequence[1024];
  std::snprintf(sequence, sizeof sequence,
                "version: 1\nname: small\nframes: %d\nfps: %g\nforearm_length: 0.27\n"
                "hand_length: 0.19\ninit: [0.1, -0.05, 1.2, 0.05, 1.7, 0.02, 1.65, 0.045, 0.042]\n"
                "configuration: fist\nmotion: screw\n",
                s.frames, s.fps);
  write_text(dir + "/sequence.yaml", sequence);
  for (int c = 0; c < s.cameras; ++c) {
    for (int f = 0; f < s.frames; ++f) {
      char name[64];
      frame_image_path("", c, f, name, sizeof name);
      write_test_pgm(dir + name, f, c, s.width, s.height, s.maxval);
    }
  }
  if (s.timestamps) {
    std::string csv = "frame,camera,t_ns\n";
    for (int f = 0; f < s.frames; ++f) {
      for (int c = 0; c < s.cameras; ++c) {
        csv += std::to_string(f) + "," + std::to_string(c) + "," +
               std::to_string(recorded_time(f, c)) + "\n";
      }
    }
    write_text(dir + "/timestamps.csv", csv);
  }
}

}  // namespace test
}  // namespace moccd
