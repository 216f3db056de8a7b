#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "file/pgm_reader.hpp"
#include "sequence_fixture.hpp"

#include <CppUTest/TestHarness.h>

using moccd::ImageBuffer;
using moccd::Message;
using moccd::Status;
using moccd::hal::read_pgm;
using moccd::test::TempDir;
using moccd::test::test_sample;
using moccd::test::write_bytes;
using moccd::test::write_test_pgm;

TEST_GROUP(PgmReader) {
  TempDir dir;
  std::vector<std::uint16_t> storage = std::vector<std::uint16_t>(7 * 5, 0xABCD);
  Message error;

  ImageBuffer buffer(int w = 7, int h = 5) {
    storage.assign(static_cast<std::size_t>(w * h), 0xABCD);
    ImageBuffer b;
    b.pixels = storage.data();
    b.width = w;
    b.height = h;
    b.stride = w;
    return b;
  }

  void check_error(const std::string& path, Status expected, const char* words) {
    ImageBuffer b = buffer();
    const Status s = read_pgm(path.c_str(), b, error);
    LONGS_EQUAL(static_cast<int>(expected), static_cast<int>(s));
    CHECK_TRUE(std::strstr(error.c_str(), path.c_str()) != nullptr);
    if (std::strstr(error.c_str(), words) == nullptr) FAIL(error.c_str());
  }
};

TEST(PgmReader, Reads8BitWithCommentsExactly) {
  const std::string path = dir.file("a.pgm");
  write_test_pgm(path, 3, 1, 7, 5, 255, "written by a test # with a hash");
  ImageBuffer b = buffer();
  LONGS_EQUAL(0, static_cast<int>(read_pgm(path.c_str(), b, error)));
  LONGS_EQUAL(255, b.max_value);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) LONGS_EQUAL(test_sample(3, 1, x, y, 255), b.at(x, y));
}

TEST(PgmReader, Reads16BitBigEndianExactly) {
  const std::string path = dir.file("b.pgm");
  write_test_pgm(path, 9, 2, 7, 5, 65535);
  ImageBuffer b = buffer();
  LONGS_EQUAL(0, static_cast<int>(read_pgm(path.c_str(), b, error)));
  LONGS_EQUAL(65535, b.max_value);
  bool above_255 = false;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      LONGS_EQUAL(test_sample(9, 2, x, y, 65535), b.at(x, y));
      above_255 = above_255 || b.at(x, y) > 255;
    }
  }
  CHECK_TRUE(above_255);  // the byte order was really exercised
}

TEST(PgmReader, Reads12BitWithCommentsBetweenEveryField) {
  std::string bytes = "P5 #c1\n7#c2\n 5\n#c3\n4095\n";
  for (int i = 0; i < 35; ++i) {
    const int v = (i * 117) % 4096;
    bytes += static_cast<char>(v >> 8);
    bytes += static_cast<char>(v & 0xFF);
  }
  write_bytes(dir.file("c.pgm"), bytes);
  ImageBuffer b = buffer();
  LONGS_EQUAL(0, static_cast<int>(read_pgm(dir.file("c.pgm").c_str(), b, error)));
  LONGS_EQUAL(4095, b.max_value);
  for (int i = 0; i < 35; ++i) LONGS_EQUAL((i * 117) % 4096, storage[static_cast<std::size_t>(i)]);
}

TEST(PgmReader, ReadsAnImageLargerThanTheHeaderBuffer) {
  const std::string path = dir.file("big.pgm");
  write_test_pgm(path, 1, 0, 640, 480, 255);
  ImageBuffer b = buffer(640, 480);
  LONGS_EQUAL(0, static_cast<int>(read_pgm(path.c_str(), b, error)));
  LONGS_EQUAL(test_sample(1, 0, 639, 479, 255), b.at(639, 479));
  LONGS_EQUAL(test_sample(1, 0, 0, 0, 255), b.at(0, 0));
  LONGS_EQUAL(test_sample(1, 0, 300, 200, 255), b.at(300, 200));
}

TEST(PgmReader, MissingFile) { check_error(dir.file("none.pgm"), Status::kMissing, "cannot open"); }

TEST(PgmReader, TruncatedData) {
  const std::string path = dir.file("t.pgm");
  write_test_pgm(path, 0, 0, 7, 5, 255);
  ::truncate(path.c_str(), 20);
  check_error(path, Status::kFormatError, "truncated");
}

TEST(PgmReader, WrongSize) {
  const std::string path = dir.file("w.pgm");
  write_test_pgm(path, 0, 0, 8, 5, 255);
  check_error(path, Status::kFormatError, "resolution is 7x5");
}

TEST(PgmReader, AsciiPgmIsRejected) {
  const std::string path = dir.file("p2.pgm");
  write_bytes(path, "P2\n7 5\n255\n0 0 0\n");
  check_error(path, Status::kFormatError, "P5");
}

TEST(PgmReader, HeaderWithoutMaxval) {
  const std::string path = dir.file("h.pgm");
  write_bytes(path, "P5\n7 5\n");
  check_error(path, Status::kFormatError, "bad PGM header");
}

TEST(PgmReader, GarbageInHeader) {
  const std::string path = dir.file("g.pgm");
  write_bytes(path, "P5\n7 x5\n255\n" + std::string(35, 'a'));
  check_error(path, Status::kFormatError, "bad PGM header");
}

TEST(PgmReader, MaxvalOutOfRange) {
  const std::string path = dir.file("m.pgm");
  write_bytes(path, "P5\n7 5\n0\n" + std::string(35, 'a'));
  check_error(path, Status::kFormatError, "maxval 0");
}

TEST(PgmReader, TrailingBytes) {
  const std::string path = dir.file("x.pgm");
  write_bytes(path, "P5\n7 5\n255\n" + std::string(36, 'a'));
  check_error(path, Status::kFormatError, "1 bytes after the pixel data");
}

TEST(PgmReader, SampleAboveMaxval) {
  std::string bytes = "P5\n7 5\n1023\n";
  for (int i = 0; i < 35; ++i) bytes += std::string(i == 12 ? "\x04\x00" : "\x01\x00", 2);
  write_bytes(dir.file("s.pgm"), bytes);
  check_error(dir.file("s.pgm"), Status::kFormatError, "sample 12 is 1024");
}

// Found by fuzz_pgm_reader: 8-bit data was widened without the check the 16-bit path has, so a
// file with maxval 1 and a sample of 135 was accepted.
TEST(PgmReader, SampleAboveMaxvalIn8BitData) {
  std::string bytes = "P5\n7 5\n1\n";
  for (int i = 0; i < 35; ++i) bytes += static_cast<char>(i == 20 ? 135 : i % 2);
  write_bytes(dir.file("s.pgm"), bytes);
  check_error(dir.file("s.pgm"), Status::kFormatError, "sample 20 is 135, above maxval 1");
}

TEST(PgmReader, DirectoryInsteadOfFile) {
  write_bytes(dir.file("d/x"), "");
  check_error(dir.file("d"), Status::kIoError, "not a regular file");
}
