// Binary PGM (P5) writing: 8-bit when max_value < 256, else 16-bit big-endian (the PGM standard).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace moccd {
namespace render {

bool write_pgm(const std::string& path, int width, int height, int max_value,
               const std::vector<std::uint16_t>& samples, std::string& error);
bool write_pgm8(const std::string& path, int width, int height, const std::vector<std::uint8_t>& samples,
                std::string& error);

}  // namespace render
}  // namespace moccd
