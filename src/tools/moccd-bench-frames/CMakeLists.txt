# moccd-bench-frames: the tracker over a replayed sequence, every frame timed (the long run of
# docs/performance.md), and the loop callgrind counts instructions in. Own harness, no Google
# Benchmark, so it builds for the board too.

# Timings mean nothing under the sanitizers, and it has no tests: not built there.
if(MOCCD_SANITIZE)
  return()
endif()
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd moccd_hal_file moccd_io)
