# Timing of the geometry chain the optimiser calls every iteration: contour, samples and Jacobians
# for three cameras (Google Benchmark). Figures in docs/geometry-performance.md.
find_package(benchmark REQUIRED)
moccd_folder_executable(${CMAKE_CURRENT_SOURCE_DIR} LIBS moccd benchmark::benchmark)
