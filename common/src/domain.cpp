#include "edl/domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace edl {

namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

// The lock folder is shared by every user's runs on the host, like /tmp: a
// directory with mode 01777. It is made without following links: an
// EDL_LOCK_DIR (or a /tmp/edl-domains planted by someone else) that is a
// symbolic link is refused, a directory we own gets its mode set through a
// descriptor opened with O_NOFOLLOW, and a directory owned by another user is
// used only if it is already sticky and world-writable (then nobody can remove
// or replace our lock files), never changed.
int OpenLockDir() {
  const char* env = std::getenv("EDL_LOCK_DIR");
  const std::string dir = (env != nullptr && *env != '\0') ? env : "/tmp/edl-domains";
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw std::runtime_error(Errno("cannot create the domain lock folder " + dir));
  }
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ELOOP || errno == ENOTDIR) {
      throw std::runtime_error("the domain lock folder " + dir +
                               " is a symbolic link or not a directory; refusing to use it (set EDL_LOCK_DIR to a "
                               "directory of your own)");
    }
    throw std::runtime_error(Errno("cannot open the domain lock folder " + dir));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string e = Errno("cannot stat the domain lock folder " + dir);
    ::close(fd);
    throw std::runtime_error(e);
  }
  const mode_t shared = S_ISVTX | S_IRWXU | S_IRWXG | S_IRWXO;
  if (st.st_uid == ::geteuid()) {
    if ((st.st_mode & 07777) != shared && ::fchmod(fd, shared) != 0) {
      const std::string e = Errno("cannot set mode 01777 on the domain lock folder " + dir);
      ::close(fd);
      throw std::runtime_error(e);
    }
  } else if ((st.st_mode & shared) != shared) {
    ::close(fd);
    throw std::runtime_error("the domain lock folder " + dir + " belongs to uid " + std::to_string(st.st_uid) +
                             " and is not a sticky world-writable folder (mode 01777); refusing to use it (set "
                             "EDL_LOCK_DIR to a directory of your own)");
  }
  return fd;
}

std::optional<DomainLease> DomainLease::TryAcquire(int id) {
  const int dir = OpenLockDir();
  const std::string name = "domain-" + std::to_string(id) + ".lock";
  // O_NOFOLLOW: a lock file planted as a link cannot make us create or open
  // a file elsewhere.
  const int fd = ::openat(dir, name.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  const int open_errno = errno;
  ::close(dir);
  if (fd < 0) {
    errno = open_errno;
    throw std::runtime_error(Errno("cannot open domain lock file " + name));
  }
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
  throw std::runtime_error("DDS domain " + std::to_string(id) +
                           " is in use by another run on this host (or by processes of a run whose edl ended)");
}

DomainLease::DomainLease(DomainLease&& other) noexcept : id_(other.id_), fd_(other.fd_) { other.fd_ = -1; }

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace edl
