# libFuzzer targets (preset `fuzz`; scripts/fuzz.sh builds and runs them). Only clang has
# libFuzzer; with another compiler this folder adds nothing. The preset compiles the whole project
# with -fsanitize=fuzzer-no-link,address,undefined, so the libraries report coverage and memory or
# UB errors; each target here links the fuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz: ${CMAKE_CXX_COMPILER_ID} has no libFuzzer; fuzz targets not built (use the fuzz preset)")
  return()
endif()

add_library(moccd_fuzz_support STATIC fuzz_file.cpp)
target_link_libraries(moccd_fuzz_support PUBLIC moccd PRIVATE moccd_build_flags)
target_include_directories(moccd_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(moccd_fuzz_target NAME)
  add_executable(${NAME} ${NAME}.cpp ${ARGN})
  target_link_libraries(${NAME} PRIVATE moccd_build_flags moccd_fuzz_support)
  target_link_options(${NAME} PRIVATE -fsanitize=fuzzer)
endfunction()

moccd_fuzz_target(fuzz_pgm_reader)
target_link_libraries(fuzz_pgm_reader PRIVATE moccd_hal_file)
foreach(target IN ITEMS fuzz_rig_yaml fuzz_opencv_calibration fuzz_kalibr_camchain fuzz_sequence_yaml
                        fuzz_groundtruth_csv)
  moccd_fuzz_target(${target})
  target_link_libraries(${target} PRIVATE moccd_io)
endforeach()
if(TARGET moccd_daemon)
  moccd_fuzz_target(fuzz_daemon_config)
  target_link_libraries(fuzz_daemon_config PRIVATE moccd_daemon)
endif()
moccd_fuzz_target(fuzz_pose_stream)
find_library(SODIUM_LIBRARY sodium REQUIRED)
target_link_libraries(fuzz_pose_stream PRIVATE moccd_stream ${SODIUM_LIBRARY})
moccd_fuzz_target(fuzz_tracker_step ${PROJECT_SOURCE_DIR}/tests/support/synthetic_views.cpp)
target_include_directories(fuzz_tracker_step PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
