#include "daemon/systemd_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <cstdio>

namespace moccd {
namespace daemon {

void SystemdNotifier::init() {
  std::uint64_t usec = 0;
  // > 0: a watchdog is configured for this process (WATCHDOG_PID, when set, is ours).
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_interval_ns_ = usec * 1000 / 2;
}

void SystemdNotifier::send(const char* state) {
  // 0: no NOTIFY_SOCKET (not under systemd); < 0: the socket refused.
  const int result = sd_notify(0, state);
  if (result > 0) ++sent_;
  if (result < 0) ++failed_;
}

void SystemdNotifier::ready() { send("READY=1"); }
void SystemdNotifier::watchdog() { send("WATCHDOG=1"); }
void SystemdNotifier::stopping() { send("STOPPING=1"); }

void SystemdNotifier::status(const char* text) {
  char line[320];
  std::snprintf(line, sizeof line, "STATUS=%s", text);
  send(line);
}

}  // namespace daemon
}  // namespace moccd
