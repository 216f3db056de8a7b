// How long a test's loops run. The optimised host build runs the long versions; the builds whose
// tests run many times slower (sanitizers: host-debug; an emulator: aarch64 under qemu) define
// MOCCD_SHORT_TESTS (tests/CMakeLists.txt) and run fewer frames or trials, asserting the same
// properties on them. Every long loop still runs in the host preset.
#pragma once

namespace moccd {
namespace test {

#if defined(MOCCD_SHORT_TESTS)
inline constexpr bool kShortTests = true;
#else
inline constexpr bool kShortTests = false;
#endif

// `full` in the host build, `short_count` in the slow builds.
constexpr int test_count(int full, int short_count) { return kShortTests ? short_count : full; }

}  // namespace test
}  // namespace moccd
