// Real-time priority for every thread of a participant, taken once it has joined its run (node.hpp).
#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "tandem/dds/node.hpp"

namespace tandem::dds {

namespace {

struct Scheduled {
  int done{0};
  int failed{0};
  int first_error{0};
};

/// Every thread that exists now (Fast DDS's, the signal thread, this one) under `policy`; threads created later
/// inherit it from their creator.
Scheduled schedule_every_thread(int policy, int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  Scheduled r;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::strtol(e.path().filename().c_str(), nullptr, 10));
    if (tid <= 0) continue;
    if (sched_setscheduler(tid, policy, &sp) == 0) {
      ++r.done;
    } else if (errno != ESRCH) {  // a thread that ended meanwhile is no failure
      if (r.failed++ == 0) r.first_error = errno;
    }
  }
  if (ec || r.done == 0) {
    // No /proc: at least this thread, and what it creates.
    if (const int e = pthread_setschedparam(pthread_self(), policy, &sp); e != 0) r.first_error = e, r.failed = 1;
    else r.done = 1, r.failed = 0;
  }
  return r;
}

}  // namespace

void raise_process_priority(int priority, spdlog::logger& log) {
  if (priority <= 0) return;
  const auto [done, failed, first_error] = schedule_every_thread(SCHED_FIFO, priority);
  if (failed > 0) {
    log.warn("cannot use SCHED_FIFO priority {} ({}); running with normal scheduling", priority,
             std::strerror(first_error));
  } else {
    log.info("threads at SCHED_FIFO priority {} ({} threads)", priority, done);
  }
}

void normal_process_priority(spdlog::logger& log) {
  const Scheduled r = schedule_every_thread(SCHED_OTHER, 0);
  if (r.failed > 0) log.warn("cannot put {} thread(s) back to normal scheduling ({})", r.failed, std::strerror(r.first_error));
}

}  // namespace tandem::dds
