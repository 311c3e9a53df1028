#include "edl/domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace edl {

namespace {
std::string LockDir() {
  const char* env = std::getenv("EDL_LOCK_DIR");
  std::string dir = (env != nullptr && *env != '\0') ? env : "/tmp/edl-domains";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  ::chmod(dir.c_str(), 01777);
  return dir;
}
}  // namespace

std::optional<DomainLease> DomainLease::TryAcquire(int id) {
  const std::string path = LockDir() + "/domain-" + std::to_string(id) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error("cannot open domain lock file " + path);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  return DomainLease(id, fd);
}

DomainLease DomainLease::AcquireFree(int first, int last) {
  for (int id = first; id <= last; ++id) {
    if (auto lease = TryAcquire(id)) return std::move(*lease);
  }
  throw std::runtime_error("no free DDS domain id in " + std::to_string(first) + ".." + std::to_string(last) +
                           " (every one is held by another run on this host)");
}

DomainLease DomainLease::AcquireExactly(int id) {
  if (auto lease = TryAcquire(id)) return std::move(*lease);
  throw std::runtime_error("DDS domain " + std::to_string(id) + " is in use by another run on this host");
}

DomainLease::DomainLease(DomainLease&& other) noexcept : id_(other.id_), fd_(other.fd_) { other.fd_ = -1; }

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace edl
