// What moccd-eval tells: the table for a person, the JSON for other tools, the histogram figure.
#pragma once

#include <string>
#include <vector>

#include "moccd/eval/histogram.hpp"
#include "moccd/eval/scoring.hpp"
#include "options.hpp"
#include "sequence_run.hpp"

namespace moccd {
namespace eval {

struct EvalReport {
  EvalOptions options;
  std::vector<int> cameras;  // cameras used (the list given, or every camera of the rigs)
  int threads = 1;
  std::vector<std::string> dirs;   // per sequence, as read
  std::vector<SequenceRun> runs;   // per sequence, in the order given
  Summary summary;                 // over the runs that completed
  double ms_per_frame = 0;         // median time of method.step() over every frame
  long frames = 0, lost_frames = 0;
  double wall_time_s = 0;
  std::string cpu;
  int cores = 0;
};

// Summary, timing and machine from the runs.
void conclude(EvalReport& report);

std::string table_text(const EvalReport& report);
std::string json_text(const EvalReport& report);
std::string plot_title(const EvalReport& report);

// SVG, or PNG when the name ends in .png.
bool write_plot(const Drawing& drawing, const std::string& path, std::string& error);
bool write_text_file(const std::string& path, const std::string& text, std::string& error);

}  // namespace eval
}  // namespace moccd
