// holds_removed_file: a file this process holds open and that was then removed is found by its
// path's prefix, and only while it is held and only once it is removed.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "moccd/hal/removed_device_node.hpp"

#include <CppUTest/TestHarness.h>

using moccd::hal::holds_removed_file;

TEST_GROUP(RemovedDeviceNode){};

TEST(RemovedDeviceNode, FoundOnlyWhileHeldAfterItsRemovalAndByItsPrefix) {
  const std::string prefix = "/tmp/moccd_removed_node_" + std::to_string(getpid());
  const std::string path = prefix + "_video0";
  const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0600);
  CHECK(fd >= 0);
  const char* const mine[] = {"/dev/video", prefix.c_str()};
  const char* const others[] = {"/dev/video", "/tmp/moccd_removed_other_"};
  CHECK_FALSE(holds_removed_file(mine, 2));  // held, still there
  CHECK(unlink(path.c_str()) == 0);
  CHECK(holds_removed_file(mine, 2));        // held, removed
  CHECK_FALSE(holds_removed_file(mine, 1));  // not among the prefixes asked for
  CHECK_FALSE(holds_removed_file(others, 2));
  close(fd);
  CHECK_FALSE(holds_removed_file(mine, 2));  // no longer held
}
