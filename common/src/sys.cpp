#include "edl/sys.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

namespace edl {

std::string HostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

}  // namespace edl

namespace edl {

RealtimeResult ApplyRealtime(int priority) {
  RealtimeResult r;
  sched_param sp{};
  sp.sched_priority = priority;
  // Every thread of the process: sched_setscheduler on a thread id sets that
  // thread's policy (Linux).
  int failed = 0, done = 0, err = 0;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::atoi(t.path().filename().c_str()));
    if (tid <= 0) continue;
    if (::sched_setscheduler(tid, SCHED_FIFO, &sp) == 0) {
      ++done;
    } else if (errno != ESRCH) {  // a thread that just ended is no failure
      ++failed;
      err = errno;
    }
  }
  r.fifo = done > 0 && failed == 0;
  if (r.fifo) {
    r.detail = "SCHED_FIFO " + std::to_string(priority) + " (" + std::to_string(done) + " threads)";
  } else {
    r.detail = std::string("SCHED_FIFO not permitted (") + std::strerror(err != 0 ? err : EPERM) + ")";
  }
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  r.detail += ", memory not locked (sanitizer build)";
#else
  // MCL_ONFAULT: pages are locked as they are touched, not all at once. Plain
  // MCL_CURRENT faulted in every reserved page (each thread's 8 MB stack, the
  // DDS pools): 200-300 MB per process, seconds under load, and DDS
  // participants of the process fell silent long enough to be declared lost.
  if (::mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0) {
    r.locked = true;
    r.detail += ", memory locked";
  } else {
    r.detail += std::string(", memory not locked (") + std::strerror(errno) + ")";
  }
#endif
  return r;
}

void DropRealtime() {
  sched_param sp{};
  sp.sched_priority = 0;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::atoi(t.path().filename().c_str()));
    if (tid > 0) ::sched_setscheduler(tid, SCHED_OTHER, &sp);
  }
}

}  // namespace edl
