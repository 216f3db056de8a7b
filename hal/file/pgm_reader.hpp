// Binary PGM (P5) reading with POSIX calls into storage the caller owns: no heap, so the file HAL
// can read every frame of a replay after start(). 8-bit (maxval < 256) and 16-bit big-endian
// (maxval up to 65535) samples both arrive as 16-bit samples with the file's maxval.
#pragma once

#include "moccd/image.hpp"
#include "moccd/status.hpp"

namespace moccd {
namespace hal {

// Reads `path` into `out`, whose width and height are what the image must have (the camera's
// resolution) and whose stride must equal its width. On success out.max_value is the file's
// maxval. Errors name the file and what is wrong:
//   kMissing      the file does not exist
//   kIoError      it cannot be opened or read
//   kFormatError  bad header, wrong size, truncated or oversized data, a sample above maxval
// On any error the contents of `out` are unspecified and must not be used.
Status read_pgm(const char* path, ImageBuffer& out, Message& error);

}  // namespace hal
}  // namespace moccd
