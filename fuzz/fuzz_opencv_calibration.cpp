// import_opencv_calibration on arbitrary bytes, once with the camera frame as the world and once
// with the board of view 1 as the world (the extrinsic_parameters path).
#include <cstdint>
#include <string>

#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"
#include "moccd/io/rig_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = moccd::fuzz::write_input("camera.yml", data, size);
  for (int board_view : {-1, 1}) {
    moccd::Rig rig;
    moccd::OpenCvImportOptions options;
    options.board_view = board_view;
    std::string error;
    const moccd::Status status = moccd::import_opencv_calibration(path, rig, error, options);
    moccd::fuzz::check_rig_result(status, rig, error);
  }
  return 0;
}
