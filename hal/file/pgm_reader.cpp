#include "pgm_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace moccd {
namespace hal {
namespace {

// A header longer than this (long comment blocks) is rejected rather than read in pieces.
constexpr std::size_t kHeaderBytes = 4096;

// Closes the descriptor on every return path.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Reads until `size` bytes arrived or the file ends; returns the count or -1 on an error.
long read_fully(int fd, unsigned char* buffer, std::size_t size) {
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd, buffer + got, size - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  return static_cast<long>(got);
}

// Header tokens: whitespace and '#' comments (to the end of the line) separate them.
struct HeaderCursor {
  const unsigned char* data;
  std::size_t size;
  std::size_t pos = 0;

  bool skip_separators() {
    while (pos < size) {
      const unsigned char c = data[pos];
      if (c == '#') {
        while (pos < size && data[pos] != '\n' && data[pos] != '\r') ++pos;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos;
      } else {
        return true;
      }
    }
    return false;
  }

  // A decimal number of at most 9 digits (nothing in a PGM header is larger).
  bool number(long* value) {
    if (!skip_separators()) return false;
    long v = 0;
    int digits = 0;
    while (pos < size && data[pos] >= '0' && data[pos] <= '9') {
      if (++digits > 9) return false;
      v = v * 10 + (data[pos] - '0');
      ++pos;
    }
    *value = v;
    return digits > 0;
  }
};

}  // namespace

Status read_pgm(const char* path, ImageBuffer& out, Message& error) {
  if (out.pixels == nullptr || out.width < 1 || out.height < 1 || out.stride != out.width) {
    error.set("%s: destination buffer is not a contiguous image", path);
    return Status::kInvalidArgument;
  }
  FileDescriptor fd(::open(path, O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    const int e = errno;
    error.set("%s: cannot open: %s", path, std::strerror(e));
    return e == ENOENT ? Status::kMissing : Status::kIoError;
  }
  struct stat st;
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
    error.set("%s: not a regular file", path);
    return Status::kIoError;
  }

  unsigned char header[kHeaderBytes];
  const long header_got = read_fully(fd.get(), header, sizeof header);
  if (header_got < 0) {
    error.set("%s: read failed: %s", path, std::strerror(errno));
    return Status::kIoError;
  }
  HeaderCursor cursor{header, static_cast<std::size_t>(header_got)};
  if (header_got < 2 || header[0] != 'P' || header[1] != '5') {
    error.set("%s: not a binary PGM (magic must be P5)", path);
    return Status::kFormatError;
  }
  cursor.pos = 2;
  long width = 0, height = 0, maxval = 0;
  if (!cursor.number(&width) || !cursor.number(&height) || !cursor.number(&maxval)) {
    error.set("%s: bad PGM header (width, height, maxval expected)", path);
    return Status::kFormatError;
  }
  // Exactly one whitespace character separates maxval from the samples.
  if (cursor.pos >= cursor.size || !(header[cursor.pos] == ' ' || header[cursor.pos] == '\n' ||
                                     header[cursor.pos] == '\r' || header[cursor.pos] == '\t')) {
    error.set("%s: bad PGM header (no whitespace after maxval)", path);
    return Status::kFormatError;
  }
  ++cursor.pos;
  if (maxval < 1 || maxval > 65535) {
    error.set("%s: maxval %ld outside 1..65535", path, maxval);
    return Status::kFormatError;
  }
  if (width != out.width || height != out.height) {
    error.set("%s: image is %ldx%ld, the camera's resolution is %dx%d", path, width, height,
              out.width, out.height);
    return Status::kFormatError;
  }

  const std::size_t bytes_per_sample = maxval < 256 ? 1 : 2;
  const std::size_t samples = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t data_bytes = samples * bytes_per_sample;
  const std::size_t expected_size = cursor.pos + data_bytes;
  const std::size_t file_size = static_cast<std::size_t>(st.st_size);
  if (file_size < expected_size) {
    error.set("%s: truncated: %zu bytes of pixel data, %zu expected", path,
              file_size > cursor.pos ? file_size - cursor.pos : 0, data_bytes);
    return Status::kFormatError;
  }
  if (file_size > expected_size) {
    error.set("%s: %zu bytes after the pixel data (wrong size or several images)", path,
              file_size - expected_size);
    return Status::kFormatError;
  }

  // The raw bytes go into the front of the destination and are widened in place.
  unsigned char* bytes = reinterpret_cast<unsigned char*>(out.pixels);
  const std::size_t in_header = static_cast<std::size_t>(header_got) - cursor.pos;
  const std::size_t from_header = in_header < data_bytes ? in_header : data_bytes;
  std::memcpy(bytes, header + cursor.pos, from_header);
  const std::size_t rest = data_bytes - from_header;
  const long rest_got = rest > 0 ? read_fully(fd.get(), bytes + from_header, rest) : 0;
  if (rest_got < 0) {
    error.set("%s: read failed: %s", path, std::strerror(errno));
    return Status::kIoError;
  }
  if (static_cast<std::size_t>(rest_got) != rest) {
    error.set("%s: truncated while reading (file changed?)", path);
    return Status::kFormatError;
  }

  if (bytes_per_sample == 1) {
    // Back to front, so no byte is overwritten before it is widened.
    for (std::size_t i = samples; i-- > 0;) {
      const unsigned char v = bytes[i];
      if (v > maxval) {
        error.set("%s: sample %zu is %u, above maxval %ld", path, i, v, maxval);
        return Status::kFormatError;
      }
      out.pixels[i] = v;
    }
  } else {
    for (std::size_t i = 0; i < samples; ++i) {
      const std::uint16_t v = static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1]);
      if (v > maxval) {
        error.set("%s: sample %zu is %u, above maxval %ld", path, i, v, maxval);
        return Status::kFormatError;
      }
      out.pixels[i] = v;
    }
  }
  out.max_value = static_cast<std::uint16_t>(maxval);
  return Status::kOk;
}

}  // namespace hal
}  // namespace moccd
