// The sequence format (docs: dataset-format.md): sequence.yaml, rig.yaml and groundtruth.csv of a
// recorded or rendered sequence. Init-time only: these calls allocate.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "moccd/limb_model.hpp"
#include "moccd/rig.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

struct SequenceInfo {
  std::string dir;   // the sequence folder as given, without a trailing '/'
  std::string name;
  int frames = 0;
  double fps = 0;
  PersonDimensions person{};  // forearm_length, hand_length
  Phi init = Phi::Zero();   // coarse initialisation at frame 0 (not the ground truth)
  std::string configuration, motion;  // descriptive only, may be empty
  int camera_count = 0;     // cameras of rig.yaml
};

struct GroundTruthRow {
  int frame = 0;
  LimbPoints points;
};

// Reads and validates sequence.yaml and rig.yaml of `dir` (a trailing '/' is allowed). Errors
// name the file, the key or line, and what is wrong.
Status load_sequence(const std::string& dir, SequenceInfo& info, Rig& rig, std::string& error);

// Reads groundtruth.csv of `dir`. Rows may be sparse (frames without ground truth are left out)
// but frame numbers must increase strictly.
Status load_ground_truth(const std::string& dir, std::vector<GroundTruthRow>& rows,
                         std::string& error);

// Writers used by the renderer and by recording tools: sequence.yaml, groundtruth.csv.
Status save_sequence_info(const std::string& dir, const SequenceInfo& info, std::string& error);
Status save_ground_truth(const std::string& dir, const std::vector<GroundTruthRow>& rows,
                         std::string& error);

// Paths of the files of a sequence folder (a trailing '/' of dir is dropped).
std::string sequence_file(const std::string& dir, const char* file_name);

// The image of camera `camera` at frame `frame`: dir + "/cam<camera>/<frame, six digits>.pgm" (dir
// "" gives the name inside the folder, with its leading '/'). Written into out[size] without
// allocating, as the file HAL reads a frame; false when it did not fit.
bool frame_image_path(const char* dir, int camera, int frame, char* out, std::size_t size);

}  // namespace moccd
