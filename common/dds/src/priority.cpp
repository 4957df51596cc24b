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

void raise_process_priority(int priority, spdlog::logger& log) {
  if (priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = priority;
  // Every thread that exists now (Fast DDS's, the signal thread, this one); threads created later inherit it.
  int done = 0, failed = 0, first_error = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::strtol(e.path().filename().c_str(), nullptr, 10));
    if (tid <= 0) continue;
    if (sched_setscheduler(tid, SCHED_FIFO, &sp) == 0) {
      ++done;
    } else if (errno != ESRCH) {  // a thread that ended meanwhile is no failure
      if (failed++ == 0) first_error = errno;
    }
  }
  if (ec || done == 0) {
    // No /proc: at least this thread, and what it creates.
    if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); e != 0) first_error = e, failed = 1;
    else done = 1, failed = 0;
  }
  if (failed > 0) {
    log.warn("cannot use SCHED_FIFO priority {} ({}); running with normal scheduling", priority,
             std::strerror(first_error));
  } else {
    log.info("threads at SCHED_FIFO priority {} ({} threads)", priority, done);
  }
}

}  // namespace tandem::dds
