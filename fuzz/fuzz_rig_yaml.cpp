// load_rig (the project's rig.yaml) on arbitrary bytes: it must return a status, never crash, and
// on failure leave no cameras and say why.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"
#include "moccd/io/rig_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = moccd::fuzz::write_input("rig.yaml", data, size);
  moccd::Rig rig;
  std::string error;
  const moccd::Status status = moccd::load_rig(path, rig, error);
  moccd::fuzz::check_rig_result(status, rig, error);
  return 0;
}
