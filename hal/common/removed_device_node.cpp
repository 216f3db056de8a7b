#include "moccd/hal/removed_device_node.hpp"

#include <dirent.h>
#include <unistd.h>

#include <cstring>

namespace moccd {
namespace hal {

bool holds_removed_file(const char* const* prefixes, int prefix_count) {
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return false;
  // The kernel names a descriptor of an unlinked file "<path> (deleted)".
  static const char kDeleted[] = " (deleted)";
  const std::size_t deleted_length = sizeof kDeleted - 1;
  bool found = false;
  while (!found) {
    const dirent* entry = readdir(dir);
    if (entry == nullptr) break;
    if (entry->d_name[0] == '.') continue;
    char target[512];
    const ssize_t n = readlinkat(dirfd(dir), entry->d_name, target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    const std::size_t length = static_cast<std::size_t>(n);
    if (length <= deleted_length || std::strcmp(target + length - deleted_length, kDeleted) != 0) continue;
    for (int p = 0; p < prefix_count && !found; ++p)
      found = std::strncmp(target, prefixes[p], std::strlen(prefixes[p])) == 0;
  }
  closedir(dir);
  return found;
}

}  // namespace hal
}  // namespace moccd
