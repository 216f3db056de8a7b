cmake_minimum_required(VERSION 3.25)
project(moccd VERSION 0.1.0 LANGUAGES CXX)

# Build options. Presets (CMakePresets.json) set these; defaults suit a plain host build.
option(MOCCD_BUILD_TESTS "Build the CppUTest suites and register them with CTest" ON)
option(MOCCD_BUILD_TOOLS "Build host tools (renderer, evaluation, daemon)" ON)
option(MOCCD_WERROR "Treat compiler warnings as errors" OFF)
option(MOCCD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MoccdWarnings)
include(MoccdTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

if(MOCCD_BUILD_TESTS)
  enable_testing()
  find_package(CppUTest MODULE REQUIRED)
  include(MoccdTests)
endif()

add_subdirectory(src)
add_subdirectory(hal)
if(MOCCD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(MoccdPackaging)
