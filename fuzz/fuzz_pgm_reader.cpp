// The file HAL's PGM reader on arbitrary bytes. The destination is a 32x24 camera (the seeds have
// that size, so the fuzzer gets past the size check into the sample data); a successful read must
// leave every sample within the file's maxval.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "file/pgm_reader.hpp"
#include "fuzz_file.hpp"

namespace {
constexpr int kWidth = 32;
constexpr int kHeight = 24;
std::uint16_t pixels[kWidth * kHeight];
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = moccd::fuzz::write_input("image.pgm", data, size);
  moccd::ImageBuffer image{pixels, kWidth, kHeight, kWidth, 255};
  moccd::Message error;
  if (moccd::ok(moccd::hal::read_pgm(path.c_str(), image, error))) {
    for (std::uint16_t v : pixels) {
      if (v > image.max_value) {
        std::fprintf(stderr, "sample %u above maxval %u\n", v, image.max_value);
        std::abort();
      }
    }
  } else if (error.empty()) {
    std::fprintf(stderr, "read_pgm failed without a message\n");
    std::abort();
  }
  return 0;
}
