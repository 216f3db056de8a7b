// The file formats read at init are read from paths, so a fuzz input reaches them through a file:
// one private folder per fuzzing process (in /dev/shm when there is one, to keep the disk out of
// the loop), removed at exit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace moccd {
namespace fuzz {

// The process's folder, created on first use.
const std::string& work_dir();

// Writes `size` bytes to work_dir()/name and returns the path; aborts if that fails (a harness
// problem, not a finding).
std::string write_input(const char* name, const std::uint8_t* data, std::size_t size);

}  // namespace fuzz
}  // namespace moccd
