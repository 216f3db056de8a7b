# 32-bit ARM hard-float boards (Cortex-A7/A9 class), Debian's g++-arm-linux-gnueabihf.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(MOCCD_TARGET_TRIPLE arm-linux-gnueabihf)
set(MOCCD_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/arm-linux-base.cmake)
