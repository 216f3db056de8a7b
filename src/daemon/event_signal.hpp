// A wake-up between threads on an eventfd: notify() from any thread, wait() sleeps until notified
// or the timeout passes. Created at init; no heap afterwards.
#pragma once

namespace moccd {
namespace daemon {

class EventSignal {
 public:
  EventSignal();
  ~EventSignal();
  EventSignal(const EventSignal&) = delete;
  EventSignal& operator=(const EventSignal&) = delete;

  bool valid() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void notify();
  // True when notified (the notification is consumed), false on timeout.
  bool wait(int timeout_ms);

 private:
  int fd_ = -1;
};

}  // namespace daemon
}  // namespace moccd
