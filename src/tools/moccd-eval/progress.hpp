// Progress on stderr while sequences run: a bar redrawn in place on a terminal, otherwise an
// occasional line (logs and CI stay readable).
#pragma once

#include <chrono>

namespace moccd {
namespace eval {

class Progress {
 public:
  Progress(long total_frames, int total_sequences);
  // Called often; draws at most a few times a second.
  void update(long frames_done, int sequences_done);
  void finish(long frames_done, int sequences_done);

 private:
  void draw(long frames_done, int sequences_done, bool final);

  long total_frames_;
  int total_sequences_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
};

}  // namespace eval
}  // namespace moccd
