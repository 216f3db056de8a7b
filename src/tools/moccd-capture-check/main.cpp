// moccd-capture-check: runs a capture backend against real devices and prints one line
// "MOCCD_VM_RESULT <label> PASS|FAIL ..." that the VM test reads from the console.
//   moccd-capture-check v4l2 [--multiplanar] [--label L] DEV0 DEV1 DEV2
//   moccd-capture-check libcamera [--label L] [--unplug FILE=VALUE]   (after 5 sets, writes VALUE
//                                    into FILE, e.g. a sysfs unbind, and expects the loss reported)
//   moccd-capture-check control DEVICE NAME VALUE   sets one control by name (vivid's error
//                                                   injection while another program streams)
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "device_controls.hpp"
#include "v4l2_check.hpp"
#ifdef MOCCD_HAVE_LIBCAMERA
#include "with_libcamera/libcamera_check.hpp"
#endif

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s v4l2 [--multiplanar] [--label L] DEV0 DEV1 DEV2 |\n"
                 "       libcamera [--label L] [--unplug FILE=VALUE] | control DEVICE NAME VALUE\n",
                 argv[0]);
    return 2;
  }
  if (std::strcmp(argv[1], "control") == 0) {
    if (argc != 5) {
      std::fprintf(stderr, "usage: %s control DEVICE NAME VALUE\n", argv[0]);
      return 2;
    }
    moccd::tools::DeviceControls controls(argv[2]);
    const bool set = controls.set(argv[3], static_cast<std::int32_t>(std::atoi(argv[4])));
    std::printf("control %s '%s' = %s: %s\n", argv[2], argv[3], argv[4], set ? "set" : "FAILED");
    return set ? 0 : 1;
  }
  const char* label = argv[1];
  bool multiplanar = false;
  const char* unplug = nullptr;
  const char* devices[3] = {nullptr, nullptr, nullptr};
  int device_count = 0;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--multiplanar") == 0) {
      multiplanar = true;
    } else if (std::strcmp(argv[i], "--unplug") == 0 && i + 1 < argc) {
      unplug = argv[++i];
    } else if (std::strcmp(argv[i], "--label") == 0 && i + 1 < argc) {
      label = argv[++i];
    } else if (device_count < 3) {
      devices[device_count++] = argv[i];
    }
  }
  if (std::strcmp(argv[1], "v4l2") == 0) {
    moccd::tools::V4l2CheckOptions options;
    for (int c = 0; c < device_count; ++c) options.devices[c] = devices[c];
    options.expect_multiplanar = multiplanar;
    options.label = label;
    return moccd::tools::run_v4l2_check(options);
  }
#ifdef MOCCD_HAVE_LIBCAMERA
  if (std::strcmp(argv[1], "libcamera") == 0)
    return moccd::tools::run_libcamera_check(label, unplug != nullptr ? 5 : 20, unplug);
#endif
  (void)unplug;  // libcamera only
  std::printf("MOCCD_VM_RESULT %s FAIL backend not built in\n", label);
  return 2;
}
