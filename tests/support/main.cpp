// Test runner of every moccd test binary. A NaN, an overflow or a division by zero raised in a test
// fails it (IEEE754ExceptionsPlugin); a test that underflows on purpose clears FE_UNDERFLOW itself.
#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/TestRegistry.h>
#include <CppUTestExt/IEEE754ExceptionsPlugin.h>

int main(int argc, char** argv) {
  IEEE754ExceptionsPlugin ieee754;
  TestRegistry::getCurrentRegistry()->installPlugin(&ieee754);
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
