#include "daemon/service_loop.hpp"

#include <poll.h>
#include <string.h>
#include <sys/signalfd.h>
#include <unistd.h>

namespace moccd {
namespace daemon {

void run_service(Pipeline& pipeline, SystemdNotifier& notifier, int signal_fd, int status_interval_ms,
                 std::FILE* log) {
  const std::uint64_t status_ns = static_cast<std::uint64_t>(status_interval_ms) * 1000000ull;
  const std::uint64_t watchdog_ns = notifier.watchdog_interval_ns();
  const std::uint64_t tick_ns = watchdog_ns > 0 && watchdog_ns < status_ns ? watchdog_ns : status_ns;
  const int tick_ms = tick_ns >= 2000000ull ? static_cast<int>(tick_ns / 1000000ull) : 1;
  std::uint64_t next_status = monotonic_ns() + status_ns;
  std::uint64_t next_watchdog = monotonic_ns() + watchdog_ns;
  char line[512];
  bool stopping = false;
  while (!pipeline.finished()) {
    pollfd fds[2] = {{pipeline.finished_signal().fd(), POLLIN, 0}, {signal_fd, POLLIN, 0}};
    poll(fds, signal_fd >= 0 ? 2 : 1, tick_ms);
    if (signal_fd >= 0 && (fds[1].revents & POLLIN)) {
      signalfd_siginfo info;
      if (read(signal_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info) && !stopping) {
        std::fprintf(log, "moccd-trackd: %s: stopping\n", strsignal(static_cast<int>(info.ssi_signo)));
        notifier.stopping();
        pipeline.request_stop();
        stopping = true;
      }
    }
    const std::uint64_t now = monotonic_ns();
    if (watchdog_ns > 0 && now >= next_watchdog) {
      // Only a pipeline whose threads still turn earns a keep-alive: a hung thread lets systemd's
      // watchdog fire and restart the service.
      if (pipeline.alive()) notifier.watchdog();
      next_watchdog = now + watchdog_ns;
    }
    if (now >= next_status) {
      pipeline.format_status(line, sizeof line);
      std::fprintf(log, "moccd-trackd: %s\n", line);
      notifier.status(line);
      next_status = now + status_ns;
    }
  }
  if (!stopping) notifier.stopping();
  pipeline.join();
}

}  // namespace daemon
}  // namespace moccd
