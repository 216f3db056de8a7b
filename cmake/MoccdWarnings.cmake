# Compiler flags every moccd target gets: warnings high, optionally fatal, optional sanitizers.
add_library(moccd_build_flags INTERFACE)
target_compile_options(moccd_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wcast-align -Wformat=2 -Wimplicit-fallthrough -Wmissing-declarations
  $<$<BOOL:${MOCCD_WERROR}>:-Werror>)
if(MOCCD_SANITIZE)
  # -O1 as the sanitizers' documentation advises: at -O0 Eigen's expression templates run tens of
  # times slower (a tracker frame took about a second), which made the sanitizer run the longest
  # part of CI. The checks are the same; asserts stay on (Debug: no NDEBUG). The host-debug preset
  # compiles with clang (CMakePresets.json): with the sanitizers it compiles this code base in about
  # half GCC's CPU time (Eigen's templates), while the host and cross builds stay on GCC.
  target_compile_options(moccd_build_flags INTERFACE -O1
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(moccd_build_flags INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(moccd_build_flags INTERFACE MOCCD_SANITIZE=1)
endif()
if(MOCCD_BUILD_TESTS)
  # Second guard of the no-heap contract: Eigen asserts if it allocates while a test forbids it.
  target_compile_definitions(moccd_build_flags INTERFACE EIGEN_RUNTIME_NO_MALLOC)
endif()
