// The daemon's main thread once the pipeline runs: stop signals, the status line, systemd's
// watchdog keep-alives and status text. Returns when the pipeline has sent its last datagram.
#pragma once

#include <cstdio>

#include "daemon/pipeline.hpp"
#include "daemon/systemd_notifier.hpp"

namespace moccd {
namespace daemon {

// signal_fd: a signalfd for SIGTERM and SIGINT, or -1. Status lines go to `log` (stderr: the journal
// under systemd) every status_interval_ms. Joins the pipeline before it returns.
void run_service(Pipeline& pipeline, SystemdNotifier& notifier, int signal_fd, int status_interval_ms,
                 std::FILE* log);

}  // namespace daemon
}  // namespace moccd
