// Writes small sequences into a temporary folder, so the file HAL tests know every byte they read.
#pragma once

#include <cstdint>
#include <string>

namespace moccd {
namespace test {

// A fresh folder under /tmp, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& relative) const { return path_ + "/" + relative; }

 private:
  std::string path_;
};

void write_text(const std::string& path, const std::string& text);
void write_bytes(const std::string& path, const std::string& bytes);

// The sample a test image holds at (x, y) of camera c in frame f, below maxval.
std::uint16_t test_sample(int frame, int camera, int x, int y, int maxval);

// A PGM of test_sample values; `comment` goes into the header when not empty.
void write_test_pgm(const std::string& path, int frame, int camera, int width, int height,
                    int maxval, const std::string& comment = "");

struct SmallSequence {
  int frames = 5;
  int cameras = 3;
  int width = 8;
  int height = 6;
  int maxval = 255;
  double fps = 25;
  bool timestamps = false;  // write timestamps.csv with recorded_time()
};

// Recorded time of (frame, camera) written to timestamps.csv: 40 ms apart with a per-camera lag.
std::int64_t recorded_time(int frame, int camera);

// Writes sequence.yaml, rig.yaml, camN/NNNNNN.pgm (and timestamps.csv) into dir.
void write_small_sequence(const std::string& dir, const SmallSequence& s);

}  // namespace test
}  // namespace moccd
