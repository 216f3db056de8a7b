#include "fuzz_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace moccd {
namespace fuzz {
namespace {

std::string make_work_dir() {
  struct stat info;
  const bool shm = ::stat("/dev/shm", &info) == 0 && S_ISDIR(info.st_mode);
  std::string pattern = shm ? "/dev/shm/moccd_fuzz_XXXXXX" : "/tmp/moccd_fuzz_XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) {
    std::perror("fuzz: mkdtemp");
    std::abort();
  }
  return pattern;
}

std::string& dir_storage() {
  static std::string dir;
  return dir;
}

void remove_work_dir() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_storage(), ignored);
}

}  // namespace

const std::string& work_dir() {
  std::string& dir = dir_storage();
  if (dir.empty()) {
    dir = make_work_dir();
    std::atexit(remove_work_dir);
  }
  return dir;
}

std::string write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::string path = work_dir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace fuzz
}  // namespace moccd
