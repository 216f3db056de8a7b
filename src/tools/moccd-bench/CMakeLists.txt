# moccd-bench: the benchmark suite of issue 10 (Google Benchmark). The geometry chain, the MOCCD
# (fit, one iteration, cost against work), tracker frames of every filter variant, the instances on
# two threads, the reference methods and the file HAL, on a rendered sequence given with
# --sequence=DIR. scripts/bench.sh runs it and writes docs/performance.md.

# Timings mean nothing under the sanitizers, and it has no tests: not built there.
if(MOCCD_SANITIZE)
  return()
endif()
find_package(benchmark REQUIRED)
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR}
  LIBS moccd moccd_hal_file moccd_io moccd_reference benchmark::benchmark Threads::Threads)
