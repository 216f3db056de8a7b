# Shared part of the ARM Linux cross toolchains. The including file sets MOCCD_TARGET_TRIPLE
# (Debian's GNU triplet), CMAKE_SYSTEM_PROCESSOR and MOCCD_QEMU (the user-mode emulator).
set(CMAKE_SYSTEM_NAME Linux)

find_program(CMAKE_CXX_COMPILER ${MOCCD_TARGET_TRIPLE}-g++ REQUIRED)
find_program(CMAKE_C_COMPILER ${MOCCD_TARGET_TRIPLE}-gcc REQUIRED)

# Debian multiarch: target libraries live in /usr/lib/<triple> and headers in /usr/include (shared)
# or /usr/include/<triple>; an explicit CMAKE_SYSROOT (a board image) takes precedence.
if(NOT CMAKE_SYSROOT)
  list(APPEND CMAKE_LIBRARY_ARCHITECTURE ${MOCCD_TARGET_TRIPLE})
  set(CMAKE_LIBRARY_ARCHITECTURE ${MOCCD_TARGET_TRIPLE})
  list(APPEND CMAKE_FIND_ROOT_PATH /usr/${MOCCD_TARGET_TRIPLE} /usr)
  list(APPEND CMAKE_PREFIX_PATH /usr/lib/${MOCCD_TARGET_TRIPLE}/cmake)
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# ctest runs the target's test binaries on the build host through qemu user-mode emulation. The
# loader under -L is the cross toolchain's; LD_LIBRARY_PATH makes it take the C library of the same
# build, not the multiarch one in /lib/<triple> (a mismatched pair hangs in the first pthread_create).
# Libraries scripts/setup.sh unpacked for the target (libcamera and its dependencies) come after.
get_filename_component(moccd_target_deps ${CMAKE_CURRENT_LIST_DIR}/../build/deps/${CMAKE_SYSTEM_PROCESSOR} ABSOLUTE)
set(CMAKE_CROSSCOMPILING_EMULATOR ${MOCCD_QEMU} -L /usr/${MOCCD_TARGET_TRIPLE}
    -E LD_LIBRARY_PATH=/usr/${MOCCD_TARGET_TRIPLE}/lib:${moccd_target_deps}/usr/lib/${MOCCD_TARGET_TRIPLE}:${moccd_target_deps}/lib/${MOCCD_TARGET_TRIPLE})
