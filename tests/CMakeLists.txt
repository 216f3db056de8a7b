# Shared runner and test utilities (allocation counter, floating-point trap plugin).
add_library(moccd_test_support STATIC support/main.cpp support/heap_counter.cpp
            support/synthetic_views.cpp)
target_link_libraries(moccd_test_support PUBLIC CppUTest::CppUTestExt CppUTest::CppUTest moccd Threads::Threads
                      PRIVATE moccd_build_flags)
target_include_directories(moccd_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_precompile_headers(moccd_test_support PRIVATE ${MOCCD_PCH_HEADERS})
# Under clang's AddressSanitizer (preset host-debug) CppUTest turns its per-test leak detection off
# itself, its operator new would clash with the runtime's, and says so in a #warning (an error
# here). Said off explicitly; LeakSanitizer checks every test process at its exit instead, and the
# host preset keeps CppUTest's per-test detection.
if(MOCCD_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_definitions(moccd_test_support PUBLIC CPPUTEST_MEM_LEAK_DETECTION_DISABLED)
endif()
# Builds whose tests run many times slower than the optimised host build (the sanitizers; an
# emulator running cross-built tests) run the shorter loops of support/test_length.hpp.
if(MOCCD_SANITIZE OR CMAKE_CROSSCOMPILING_EMULATOR)
  target_compile_definitions(moccd_test_support PUBLIC MOCCD_SHORT_TESTS=1)
endif()

# Reference libraries nobody here wrote, for tests only: GSL (Akima), OpenCV (projectPoints). They
# are host packages (Debian does not make them co-installable for arm64), so the tests that use
# them sit in folders marked HOST_ONLY.
set(reference_libs "")
if(NOT CMAKE_CROSSCOMPILING)
  find_package(GSL REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core calib3d imgproc imgcodecs)
  set(reference_libs GSL::gsl ${OpenCV_LIBS})
endif()

# Every folder of tests/ but support/ is one test binary with all project libraries.
set(project_libs moccd moccd_io moccd_hal_common)
foreach(optional IN ITEMS moccd_hal_file moccd_hal_v4l2 moccd_hal_libcamera moccd_render moccd_reference moccd_eval moccd_stream
                         moccd_daemon)
  if(TARGET ${optional})
    list(APPEND project_libs ${optional})
  endif()
endforeach()
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  get_filename_component(area ${dir} NAME)
  # tests/libcamera needs the libcamera backend, built only where libcamera-dev is installed.
  if(area STREQUAL "libcamera" AND NOT TARGET moccd_hal_libcamera)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND NOT area STREQUAL "support" AND NOT area STREQUAL "data")
    moccd_test_folder(${dir} LIBS ${project_libs} ${reference_libs})
  endif()
endforeach()
# After the test groups: the longest tests start first under ctest -j (see the file).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)
