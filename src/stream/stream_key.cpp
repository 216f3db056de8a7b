// The shared key of the pose stream, read once at start. The file is small and private: a key that
// others can read is as good as published, so it is refused rather than used.
#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "moccd/pose_stream.hpp"

namespace moccd {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

}  // namespace

Status parse_stream_key(const char* text, std::size_t length, StreamKey& key, Message& error) {
  std::size_t begin = 0;
  std::size_t end = length;
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
  if (end - begin != 2 * pose_stream::kKeySize) {
    error.set("the key must be %zu hexadecimal digits, found %zu characters",
              2 * pose_stream::kKeySize, end - begin);
    return Status::kFormatError;
  }
  std::uint8_t any = 0;
  for (std::size_t i = 0; i < pose_stream::kKeySize; ++i) {
    const int hi = hex_value(text[begin + 2 * i]);
    const int lo = hex_value(text[begin + 2 * i + 1]);
    if (hi < 0 || lo < 0) {
      sodium_memzero(key.bytes, sizeof key.bytes);
      error.set("the key has a character that is not a hexadecimal digit at position %zu", 2 * i);
      return Status::kFormatError;
    }
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    any |= key.bytes[i];
  }
  if (any == 0) {
    error.set("the key is all zeros");
    return Status::kFormatError;
  }
  return Status::kOk;
}

Status load_stream_key(const char* path, StreamKey& key, Message& error) {
  if (sodium_init() < 0) {
    error.set("libsodium failed to initialise");
    return Status::kIoError;
  }
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    error.set("key file %s: %s", path, std::strerror(errno));
    return errno == ENOENT ? Status::kMissing : Status::kIoError;
  }
  struct stat info;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    error.set("key file %s: not a regular file", path);
    return Status::kInvalidArgument;
  }
  if ((info.st_mode & (S_IROTH | S_IWOTH | S_IWGRP)) != 0) {
    ::close(fd);
    error.set("key file %s: mode %04o lets others read or change the key; use chmod 0640 or 0600",
              path, static_cast<unsigned>(info.st_mode & 07777));
    return Status::kInvalidArgument;
  }
  char text[pose_stream::kMaxKeyFileBytes + 1];
  std::size_t length = 0;
  while (length < sizeof text) {
    const ssize_t n = ::read(fd, text + length, sizeof text - length);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error.set("key file %s: %s", path, std::strerror(errno));
      ::close(fd);
      sodium_memzero(text, sizeof text);
      return Status::kIoError;
    }
    if (n == 0) break;
    length += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (length > pose_stream::kMaxKeyFileBytes) {
    sodium_memzero(text, sizeof text);
    error.set("key file %s: larger than %zu bytes", path, pose_stream::kMaxKeyFileBytes);
    return Status::kFormatError;
  }
  Message why;
  const Status status = parse_stream_key(text, length, key, why);
  sodium_memzero(text, sizeof text);
  if (!ok(status)) error.set("key file %s: %s", path, why.c_str());
  return status;
}

}  // namespace moccd
