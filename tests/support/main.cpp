// Test runner of every moccd test binary. A NaN, an overflow or a division by zero raised in a test
// fails it (IEEE754ExceptionsPlugin); a test that underflows on purpose clears FE_UNDERFLOW itself.
// CppUTest's leak-checking operator new and delete run under its lock: the renderer, the daemon and
// the capture tests allocate on worker threads, and the unlocked bookkeeping is corrupted by that
// now and then (tests/foundation/test_threaded_allocations.cpp).
#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>
#include <CppUTest/TestRegistry.h>
#include <CppUTestExt/IEEE754ExceptionsPlugin.h>

int main(int argc, char** argv) {
  MemoryLeakWarningPlugin::turnOnThreadSafeNewDeleteOverloads();
  IEEE754ExceptionsPlugin ieee754;
  TestRegistry::getCurrentRegistry()->installPlugin(&ieee754);
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
