// moccd-recv: receives the pose stream on a UDP port, verifies every datagram (layout, checksum,
// HMAC, replay window), prints one line per pose or records CSV, and reports the datagrams it
// rejected by reason. It is the daemon's test peer and a reference for the controller's side.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "moccd/pose_stream.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Options {
  const char* address = "127.0.0.1";
  int port = 47800;
  const char* key_file = nullptr;
  const char* csv_file = nullptr;
  const char* raw_file = nullptr;
  const char* port_file = nullptr;
  long count = 0;         // stop after this many accepted poses; 0: never
  long idle_ms = 0;       // stop after this long without any datagram; 0: never
  bool quiet = false;
  bool stop_on_shutdown = false;
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: moccd-recv --key FILE [--address ADDR] [--port N] [--csv FILE]\n"
               "                  [--raw FILE] [--port-file FILE] [--count N] [--idle-ms N]\n"
               "                  [--until-shutdown] [--quiet]\n"
               "Receives and verifies the moccd pose stream (docs/pose-stream.md).\n"
               "  --key FILE        shared key: 64 hex digits, not readable by others\n"
               "  --address ADDR    IPv4 address to bind (default 127.0.0.1)\n"
               "  --port N          UDP port (default 47800; 0 picks a free one)\n"
               "  --port-file FILE  write the bound port to FILE once listening\n"
               "  --csv FILE        record accepted poses as CSV\n"
               "  --raw FILE        append accepted datagrams verbatim\n"
               "  --count N         exit after N accepted poses\n"
               "  --idle-ms N       exit after N ms without a datagram\n"
               "  --until-shutdown  exit after the daemon's shutdown datagram\n"
               "  --quiet           no line per pose\n"
               "On exit (also SIGINT/SIGTERM) a summary line goes to stderr.\n");
}

bool parse_long(const char* text, long min, long max, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < min || v > max) return false;
  out = v;
  return true;
}

bool parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    long v = 0;
    if (std::strcmp(a, "--help") == 0) {
      usage(stdout);
      std::exit(0);
    } else if (std::strcmp(a, "--quiet") == 0) {
      o.quiet = true;
    } else if (std::strcmp(a, "--until-shutdown") == 0) {
      o.stop_on_shutdown = true;
    } else if (has_value && std::strcmp(a, "--key") == 0) {
      o.key_file = argv[++i];
    } else if (has_value && std::strcmp(a, "--address") == 0) {
      o.address = argv[++i];
    } else if (has_value && std::strcmp(a, "--csv") == 0) {
      o.csv_file = argv[++i];
    } else if (has_value && std::strcmp(a, "--raw") == 0) {
      o.raw_file = argv[++i];
    } else if (has_value && std::strcmp(a, "--port-file") == 0) {
      o.port_file = argv[++i];
    } else if (has_value && std::strcmp(a, "--port") == 0 && parse_long(argv[i + 1], 0, 65535, v)) {
      o.port = static_cast<int>(v);
      ++i;
    } else if (has_value && std::strcmp(a, "--count") == 0 && parse_long(argv[i + 1], 0, 1L << 40, v)) {
      o.count = v;
      ++i;
    } else if (has_value && std::strcmp(a, "--idle-ms") == 0 && parse_long(argv[i + 1], 0, 1L << 30, v)) {
      o.idle_ms = v;
      ++i;
    } else {
      std::fprintf(stderr, "moccd-recv: bad or incomplete option '%s'\n", a);
      return false;
    }
  }
  if (o.key_file == nullptr) {
    std::fprintf(stderr, "moccd-recv: --key FILE is required\n");
    return false;
  }
  return true;
}

std::uint64_t monotonic_ns() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

const char* state_name(std::uint8_t state) {
  switch (state) {
    case 0: return "tracking";
    case 1: return "degraded";
    default: return "lost";
  }
}

const char* alert_name(std::uint8_t alert) {
  switch (static_cast<moccd::StreamAlert>(alert)) {
    case moccd::StreamAlert::kNone: return "none";
    case moccd::StreamAlert::kTrackingStalled: return "stalled";
    case moccd::StreamAlert::kCameraLost: return "camera_lost";
    case moccd::StreamAlert::kShutdown: return "shutdown";
  }
  return "unknown";
}

void write_csv_header(FILE* f) {
  std::fprintf(f,
               "session,sequence,frame,capture_ns,publish_ns,state,pose_valid,alert,"
               "p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z,");
  for (int i = 0; i < 9; ++i) std::fprintf(f, "phi%d,", i);
  for (int i = 1; i <= 3; ++i) std::fprintf(f, "var_p%d_x,var_p%d_y,var_p%d_z,", i, i, i);
  std::fprintf(f,
               "confirmation,separation,prediction_distance,camera_mask,cameras_used,winner,"
               "iterations,converged,bad_frames\n");
}

void write_csv_row(FILE* f, const moccd::PoseDatagram& p) {
  std::fprintf(f, "%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%s,%d,%s,",
               p.session, p.sequence, p.frame_index, p.capture_ns, p.publish_ns,
               state_name(p.state), p.pose_valid ? 1 : 0, alert_name(p.alert));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) std::fprintf(f, "%.17g,", p.points[i][j]);
  for (int i = 0; i < 9; ++i) std::fprintf(f, "%.17g,", p.phi[i]);
  // Diagonal of each point covariance: xx, yy, zz of the upper triangle xx xy xz yy yz zz.
  for (int i = 0; i < 3; ++i)
    std::fprintf(f, "%.17g,%.17g,%.17g,", p.point_cov[i][0], p.point_cov[i][3], p.point_cov[i][5]);
  std::fprintf(f, "%.17g,%.17g,%.17g,%u,%u,%d,%u,%d,%" PRIu32 "\n", p.confirmation, p.separation,
               p.prediction_distance, p.camera_mask, p.cameras_used, p.winner, p.iterations,
               p.converged ? 1 : 0, p.bad_frames);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_options(argc, argv, o)) {
    usage(stderr);
    return 2;
  }
  moccd::StreamKey key;
  moccd::Message error;
  if (!moccd::ok(moccd::load_stream_key(o.key_file, key, error))) {
    std::fprintf(stderr, "moccd-recv: %s\n", error.c_str());
    return 1;
  }

  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(o.port));
  if (inet_pton(AF_INET, o.address, &addr.sin_addr) != 1) {
    std::fprintf(stderr, "moccd-recv: '%s' is not an IPv4 address\n", o.address);
    return 2;
  }
  const int sock = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (sock < 0 || bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "moccd-recv: cannot bind %s:%d: %s\n", o.address, o.port, std::strerror(errno));
    return 1;
  }
  socklen_t len = sizeof addr;
  getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len);
  const int bound_port = ntohs(addr.sin_port);
  std::fprintf(stderr, "moccd-recv: listening on %s:%d\n", o.address, bound_port);
  if (o.port_file != nullptr) {
    // Written to a temporary name and renamed, so a reader never sees a partial number.
    char tmp[600];
    std::snprintf(tmp, sizeof tmp, "%s.tmp", o.port_file);
    FILE* f = std::fopen(tmp, "w");
    if (f == nullptr || std::fprintf(f, "%d\n", bound_port) < 0 || std::fclose(f) != 0 ||
        std::rename(tmp, o.port_file) != 0) {
      std::fprintf(stderr, "moccd-recv: cannot write %s\n", o.port_file);
      return 1;
    }
  }
  FILE* csv = nullptr;
  if (o.csv_file != nullptr) {
    csv = std::fopen(o.csv_file, "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "moccd-recv: cannot write %s: %s\n", o.csv_file, std::strerror(errno));
      return 1;
    }
    write_csv_header(csv);
  }
  FILE* raw = nullptr;
  if (o.raw_file != nullptr && (raw = std::fopen(o.raw_file, "ab")) == nullptr) {
    std::fprintf(stderr, "moccd-recv: cannot write %s: %s\n", o.raw_file, std::strerror(errno));
    return 1;
  }

  struct sigaction action{};
  action.sa_handler = on_signal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  moccd::StreamVerifier verifier(key);
  // Larger than any valid datagram; MSG_TRUNC reports the real size of a longer one.
  std::uint8_t buffer[2048];
  long accepted = 0;
  std::uint64_t gaps = 0;
  std::uint64_t last_session = 0, last_sequence = 0;
  std::uint64_t last_datagram = monotonic_ns();
  bool saw_shutdown = false;
  while (!g_stop && !(o.count > 0 && accepted >= o.count) && !(o.stop_on_shutdown && saw_shutdown)) {
    pollfd pfd{sock, POLLIN, 0};
    const int ready = poll(&pfd, 1, 100);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) {
      if (o.idle_ms > 0 && monotonic_ns() - last_datagram > static_cast<std::uint64_t>(o.idle_ms) * 1000000ull)
        break;
      continue;
    }
    const ssize_t n = recv(sock, buffer, sizeof buffer, MSG_TRUNC);
    if (n < 0) continue;
    last_datagram = monotonic_ns();
    moccd::PoseDatagram pose;
    const moccd::StreamReject reason = verifier.verify(buffer, static_cast<std::size_t>(n), pose);
    if (reason != moccd::StreamReject::kNone) {
      if (!o.quiet) std::printf("rejected %s (%zd bytes)\n", moccd::stream_reject_name(reason), n);
      continue;
    }
    if (accepted > 0 && pose.session == last_session && pose.sequence != last_sequence + 1) ++gaps;
    last_session = pose.session;
    last_sequence = pose.sequence;
    ++accepted;
    saw_shutdown = pose.alert == static_cast<std::uint8_t>(moccd::StreamAlert::kShutdown);
    if (!o.quiet) {
      std::printf("seq=%" PRIu64 " frame=%" PRIu64 " state=%s valid=%d alert=%s "
                  "p1=(%.4f,%.4f,%.4f) p2=(%.4f,%.4f,%.4f) p3=(%.4f,%.4f,%.4f) conf=%.3f "
                  "latency_ms=%.3f\n",
                  pose.sequence, pose.frame_index, state_name(pose.state), pose.pose_valid ? 1 : 0,
                  alert_name(pose.alert), pose.points[0][0], pose.points[0][1], pose.points[0][2],
                  pose.points[1][0], pose.points[1][1], pose.points[1][2], pose.points[2][0],
                  pose.points[2][1], pose.points[2][2], pose.confirmation,
                  static_cast<double>(pose.publish_ns - pose.capture_ns) * 1e-6);
    }
    if (csv != nullptr) write_csv_row(csv, pose);
    if (raw != nullptr) std::fwrite(buffer, 1, moccd::pose_stream::kDatagramSize, raw);
  }
  std::fflush(stdout);
  if (csv != nullptr) std::fclose(csv);
  if (raw != nullptr) std::fclose(raw);
  close(sock);

  std::fprintf(stderr, "moccd-recv: accepted=%ld gaps=%" PRIu64 " rejected=%" PRIu64, accepted, gaps,
               verifier.rejected());
  for (int r = 1; r < static_cast<int>(moccd::StreamReject::kCount); ++r) {
    const auto reason = static_cast<moccd::StreamReject>(r);
    std::fprintf(stderr, " %s=%" PRIu64, moccd::stream_reject_name(reason), verifier.count(reason));
  }
  std::fprintf(stderr, " last_sequence=%" PRIu64 "\n", last_sequence);
  return 0;
}
