# One library per source folder: every .cpp in DIR is compiled into NAME. New files need no CMake
# edit, so parallel work on different folders does not collide in build files.
function(moccd_folder_library NAME DIR)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${DIR}/*.cpp)
  if(NOT sources)
    # A folder that has only headers so far still names its dependencies.
    add_library(${NAME} INTERFACE)
    target_link_libraries(${NAME} INTERFACE ${ARG_PUBLIC})
    return()
  endif()
  add_library(${NAME} STATIC ${sources})
  target_link_libraries(${NAME} PUBLIC ${ARG_PUBLIC} PRIVATE moccd_build_flags ${ARG_PRIVATE})
  set_target_properties(${NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# One executable per folder, named after the folder (src/tools/moccd-render -> moccd-render).
function(moccd_folder_executable DIR)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  get_filename_component(name ${DIR} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${DIR}/*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE moccd_build_flags ${ARG_LIBS})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# Precompiled headers (CI time): Eigen and the standard headers most files include, parsed once
# for many files instead of once a file. Building the header costs about 7 s of CPU and saves
# about 1 s a file, so only the test binaries (one header for all, tests/CMakeLists.txt) and the
# renderer (15 files) use it; the other libraries came out even or slower with a header each.
set(MOCCD_PCH_HEADERS <Eigen/Dense> <algorithm> <cmath> <cstdint> <cstdio> <cstring> <memory>
    <string> <vector>)
