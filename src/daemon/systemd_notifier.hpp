// The daemon's side of systemd's service protocol (Type=notify): readiness, watchdog keep-alives,
// a status text and the stopping notice, through libsystemd's sd_notify. Outside systemd (no
// NOTIFY_SOCKET) every call does nothing, so the same binary runs by hand and in tests.
#pragma once

#include <cstdint>

namespace moccd {
namespace daemon {

class SystemdNotifier {
 public:
  // Reads WATCHDOG_USEC (and WATCHDOG_PID) once, at init.
  void init();

  // Interval at which watchdog() must be called: half of WATCHDOG_USEC; 0 when there is no watchdog.
  std::uint64_t watchdog_interval_ns() const { return watchdog_interval_ns_; }

  void ready();
  void watchdog();
  void status(const char* text);
  void stopping();

  // Datagrams systemd accepted and refused (sd_notify's result), for the summary.
  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }

 private:
  void send(const char* state);

  std::uint64_t watchdog_interval_ns_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t failed_ = 0;
};

}  // namespace daemon
}  // namespace moccd
