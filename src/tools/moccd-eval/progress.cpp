#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace moccd {
namespace eval {

Progress::Progress(long total_frames, int total_sequences)
    : total_frames_(total_frames > 0 ? total_frames : 1),
      total_sequences_(total_sequences),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::update(long frames_done, int sequences_done) {
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(200)) return;
  } else {
    // A line per tenth of the work.
    const int decile = static_cast<int>(10 * frames_done / total_frames_);
    if (decile == last_decile_) return;
    last_decile_ = decile;
  }
  last_draw_ = now;
  draw(frames_done, sequences_done, false);
}

void Progress::finish(long frames_done, int sequences_done) {
  // Off a terminal the last line may already say 100 %.
  if (!terminal_ && last_decile_ == static_cast<int>(10 * frames_done / total_frames_)) return;
  draw(frames_done, sequences_done, true);
}

void Progress::draw(long frames_done, int sequences_done, bool final) {
  const double share = static_cast<double>(frames_done) / total_frames_;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    const int filled = static_cast<int>(share * kWidth + 0.5);
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    std::fprintf(stderr, "\r[%s] %3.0f %%  %ld/%ld frames  %d/%d sequences  %.0f s ", bar,
                 100 * share, frames_done, total_frames_, sequences_done, total_sequences_, seconds);
    if (final) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "moccd-eval: %3.0f %%, %ld/%ld frames, %d/%d sequences, %.0f s\n",
                 100 * share, frames_done, total_frames_, sequences_done, total_sequences_, seconds);
  }
  std::fflush(stderr);
}

}  // namespace eval
}  // namespace moccd
