// Run isolation on one host: each concurrent run takes its own DDS domain id.
// A run holds an exclusive advisory lock (flock) on
// $EDL_LOCK_DIR/domain-<id>.lock (default /tmp/edl-domains) for its whole
// life; the kernel drops the lock when the process ends, however it ends, so
// a crashed run never leaks its domain. The lock belongs to the open file,
// and `edl run` passes the descriptor (fd()) to every process of the run: the
// domain stays held while any of them lives, also after `edl` itself is
// killed, so a next run cannot take a domain whose orphans still step.
#pragma once

#include <optional>
#include <string>

namespace edl {

// Opens the lock folder ($EDL_LOCK_DIR, default /tmp/edl-domains) safely:
// created 01777 if missing, never through a symbolic link, refused if another
// user owns it and it is not sticky and world-writable. Returns a directory
// descriptor (close-on-exec); throws std::runtime_error naming the folder.
int OpenLockDir();

class DomainLease {
 public:
  // Takes the first free id in [first, last]; throws std::runtime_error if none is free.
  static DomainLease AcquireFree(int first = 1, int last = 232);
  // Takes exactly `id`; throws if another run on this host holds it.
  static DomainLease AcquireExactly(int id);
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&&) = delete;
  DomainLease(const DomainLease&) = delete;
  ~DomainLease();
  int id() const { return id_; }
  // The locked descriptor (close-on-exec; a child that keeps it holds the lease).
  int fd() const { return fd_; }

 private:
  DomainLease(int id, int fd) : id_(id), fd_(fd) {}
  static std::optional<DomainLease> TryAcquire(int id);
  int id_;
  int fd_;
};

}  // namespace edl
