#include "render/pgm_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace moccd {
namespace render {

bool write_pgm(const std::string& path, int width, int height, int max_value,
               const std::vector<std::uint16_t>& samples, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    error = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  std::fprintf(f, "P5\n%d %d\n%d\n", width, height, max_value);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  std::vector<unsigned char> bytes(max_value < 256 ? n : 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (max_value < 256) {
      bytes[i] = static_cast<unsigned char>(samples[i]);
    } else {
      bytes[2 * i] = static_cast<unsigned char>(samples[i] >> 8);
      bytes[2 * i + 1] = static_cast<unsigned char>(samples[i] & 0xFF);
    }
  }
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !written) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

bool write_pgm8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& samples,
                std::string& error) {
  std::vector<std::uint16_t> wide(samples.begin(), samples.end());
  return write_pgm(path, width, height, 255, wide, error);
}

}  // namespace render
}  // namespace moccd
