#include "edl/sys.hpp"

#include <cerrno>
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
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  r.fifo = e == 0;
  r.detail = r.fifo ? "SCHED_FIFO " + std::to_string(priority)
                    : std::string("SCHED_FIFO not permitted (") + std::strerror(e) + ")";
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  r.detail += ", memory not locked (sanitizer build)";
#else
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
    r.detail += ", memory locked";
  } else {
    r.detail += std::string(", memory not locked (") + std::strerror(errno) + ")";
  }
#endif
  return r;
}

}  // namespace edl
