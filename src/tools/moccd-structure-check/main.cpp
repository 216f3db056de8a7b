// moccd-structure-check [--min-correlation R] SEQUENCE_DIR...
// Reads every image of every camera of the sequences and reports, per camera, how many images
// the camera screen would leave out for lack of structure (hal::has_structure with the threshold)
// and the smallest and median of the images' largest tile correlation. Exit 1 when any image
// would be left out, 2 on a read error.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "file/pgm_reader.hpp"
#include "moccd/hal/image_structure.hpp"
#include "moccd/io/sequence.hpp"

using namespace moccd;

int main(int argc, char** argv) {
  double threshold = hal::kDefaultMinTileCorrelation;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--min-correlation") == 0 && i + 1 < argc) {
      threshold = std::atof(argv[++i]);
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "usage: moccd-structure-check [--min-correlation R] SEQUENCE_DIR...\n");
      return 2;
    } else {
      dirs.emplace_back(argv[i]);
    }
  }
  if (dirs.empty()) {
    std::fprintf(stderr, "usage: moccd-structure-check [--min-correlation R] SEQUENCE_DIR...\n");
    return 2;
  }
  long total = 0, rejected = 0;
  double overall_min = 1;
  std::printf("threshold %.3f, tile %d px\n", threshold, hal::kStructureTile);
  std::printf("%-32s cam images rejected min_corr median_corr\n", "sequence");
  for (const std::string& dir : dirs) {
    SequenceInfo info;
    Rig rig;
    std::string error;
    if (!ok(load_sequence(dir, info, rig, error))) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 2;
    }
    for (int c = 0; c < rig.camera_count; ++c) {
      const CameraIntrinsics& camera = rig.cameras[c].intrinsics();
      std::vector<std::uint16_t> pixels(static_cast<std::size_t>(camera.width) * camera.height);
      ImageBuffer buffer{pixels.data(), camera.width, camera.height, camera.width, 255};
      std::vector<double> correlations;
      int camera_rejected = 0;
      for (int f = 0; f < info.frames; ++f) {
        char name[64];
        std::snprintf(name, sizeof name, "/cam%d/%06d.pgm", c, f);
        const std::string path = dir + name;
        Message message;
        if (!ok(hal::read_pgm(path.c_str(), buffer, message))) {
          std::fprintf(stderr, "%s\n", message.c_str());
          return 2;
        }
        const ImageView view = buffer.view();
        correlations.push_back(hal::max_tile_correlation(view));
        if (!hal::has_structure(view, threshold)) ++camera_rejected;
      }
      std::sort(correlations.begin(), correlations.end());
      const double median = correlations[correlations.size() / 2];
      overall_min = std::min(overall_min, correlations.front());
      std::printf("%-32s %3d %6zu %8d %8.4f %11.4f\n", info.name.c_str(), c, correlations.size(), camera_rejected,
                  correlations.front(), median);
      total += static_cast<long>(correlations.size());
      rejected += camera_rejected;
    }
  }
  std::printf("images %ld, rejected %ld, smallest largest-tile correlation %.4f\n", total, rejected, overall_min);
  return rejected == 0 ? 0 : 1;
}
