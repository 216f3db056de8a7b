# Test registration: one CTest entry per CppUTest group. The groups are listed after each build by
# running the binary with -lg (through CMAKE_CROSSCOMPILING_EMULATOR in cross builds, so qemu runs
# aarch64 tests on the host), in the way gtest_discover_tests does for GoogleTest.
function(moccd_discover_test_groups TARGET)
  set(list_file "${CMAKE_CURRENT_BINARY_DIR}/${TARGET}_groups.cmake")
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${TARGET}_include.cmake")
  string(REPLACE ";" "|" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  add_custom_command(TARGET ${TARGET} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${TARGET}> "-DEMULATOR=${emulator}"
            -DOUT=${list_file} -DPREFIX=${TARGET} -DWORKDIR=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/DiscoverTestGroups.cmake
    VERBATIM)
  file(WRITE ${include_file}
    "if(EXISTS \"${list_file}\")\n  include(\"${list_file}\")\nelse()\n"
    "  add_test(${TARGET}_NOT_BUILT ${TARGET}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

# One test binary per folder under tests/ (tests/geometry -> moccd_test_geometry), linked with the
# shared runner in tests/support. A folder holding a file named HOST_ONLY (tests that need host-only
# reference libraries such as OpenCV) is skipped in cross builds.
function(moccd_test_folder DIR)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  get_filename_component(area ${DIR} NAME)
  if(CMAKE_CROSSCOMPILING AND EXISTS ${DIR}/HOST_ONLY)
    return()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${DIR}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target moccd_test_${area})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE moccd_build_flags moccd_test_support ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE MOCCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One precompiled header for all test binaries (same flags), built with the test runner's.
  target_precompile_headers(${target} REUSE_FROM moccd_test_support)
  moccd_discover_test_groups(${target})
endfunction()
