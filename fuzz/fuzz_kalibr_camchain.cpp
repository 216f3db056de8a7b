// import_kalibr_camchain on arbitrary bytes.
#include <cstdint>
#include <string>

#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"
#include "moccd/io/rig_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = moccd::fuzz::write_input("camchain.yaml", data, size);
  moccd::Rig rig;
  std::string error;
  const moccd::Status status = moccd::import_kalibr_camchain(path, rig, error);
  moccd::fuzz::check_rig_result(status, rig, error);
  return 0;
}
