// The seqlock below orders its payload with std::atomic_thread_fence, which
// ThreadSanitizer does not model (GCC warns, -Wtsan, an error with our
// -Werror). The warning is off in TSan builds only; what TSan then checks: the
// release store / acquire load of each slot's sequence order a completed write
// before its read; a read that overlaps a write (which the sequence check
// discards) would be reported as a race. The segment is normally shared
// between processes, which TSan does not see at all (docs/validation.md,
// "Sanitizers").
#if defined(__SANITIZE_THREAD__)
#pragma GCC diagnostic ignored "-Wtsan"
#endif
#include "edl/terrain/patch_buffer.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <cstring>
#include <new>
#include <stdexcept>

namespace edl::terrain {

namespace {
constexpr std::uint64_t kMagic = 0x45444C5041544348ULL;  // "EDLPATCH"
constexpr std::uint32_t kVersion = 1;

struct alignas(64) SegmentHeader {
  std::uint64_t magic;
  std::uint32_t version;
  std::uint32_t slot_count;
  std::uint32_t slot_floats;
  std::uint32_t reserved;
  std::atomic<std::uint64_t> stats_seq;
  ServerStats stats;
};

struct alignas(64) SlotHeader {
  std::atomic<std::uint64_t> seq;
  std::int32_t role;
  std::uint32_t instrument;
  std::int32_t level;
  std::int32_t rows;
  std::int32_t cols;
  std::int32_t reserved;
  std::int64_t row0;
  std::int64_t col0;
  std::uint64_t uploaded_step;
  double step;
};

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "seqlock needs lock-free 64-bit atomics");

std::size_t SlotBytes(std::uint32_t slot_floats) {
  const std::size_t raw = sizeof(SlotHeader) + sizeof(float) * slot_floats;
  return (raw + 63) / 64 * 64;
}
std::size_t SegmentBytes(std::uint32_t slots, std::uint32_t slot_floats) {
  return sizeof(SegmentHeader) + static_cast<std::size_t>(slots) * SlotBytes(slot_floats);
}
SlotHeader* SlotAt(void* base, std::uint32_t slot_floats, std::uint32_t i) {
  return reinterpret_cast<SlotHeader*>(static_cast<char*>(base) + sizeof(SegmentHeader) +
                                       static_cast<std::size_t>(i) * SlotBytes(slot_floats));
}
const SlotHeader* SlotAt(const void* base, std::uint32_t slot_floats, std::uint32_t i) {
  return reinterpret_cast<const SlotHeader*>(static_cast<const char*>(base) + sizeof(SegmentHeader) +
                                             static_cast<std::size_t>(i) * SlotBytes(slot_floats));
}
std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }
}  // namespace

std::string PatchSegmentName(const std::string& run_id) {
  std::string n = "/edl-terrain-";
  for (char c : run_id) n += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return n;
}

PatchBufferWriter::PatchBufferWriter(std::string name, std::uint32_t slot_count, std::uint32_t slot_floats)
    : name_(std::move(name)), slot_count_(slot_count), slot_floats_(slot_floats) {
  if (name_.size() < 2 || name_[0] != '/' || name_.find('/', 1) != std::string::npos)
    throw std::invalid_argument("PatchBufferWriter: segment name must be '/name', got '" + name_ + "'");
  if (slot_count_ == 0 || slot_count_ > 4096) throw std::invalid_argument("PatchBufferWriter: slot_count must be in [1, 4096]");
  if (slot_floats_ == 0 || slot_floats_ > (1U << 26)) throw std::invalid_argument("PatchBufferWriter: slot_floats must be in [1, 2^26]");
  size_ = SegmentBytes(slot_count_, slot_floats_);
  ::shm_unlink(name_.c_str());  // a stale segment of a crashed run of this id
  const int fd = ::shm_open(name_.c_str(), O_CREAT | O_EXCL | O_RDWR, 0600);
  if (fd < 0) throw std::runtime_error(Errno("shm_open " + name_));
  // The lock says "a live writer owns this segment" (SweepStaleSegments).
  ::flock(fd, LOCK_SH);
  if (::ftruncate(fd, static_cast<off_t>(size_)) != 0) {
    const std::string e = Errno("ftruncate " + name_);
    ::close(fd);
    ::shm_unlink(name_.c_str());
    throw std::runtime_error(e);
  }
  base_ = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  lock_fd_ = fd;
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    ::close(fd);
    lock_fd_ = -1;
    ::shm_unlink(name_.c_str());
    throw std::runtime_error(Errno("mmap " + name_));
  }
  // The fresh mapping is zero-filled; construct the atomics in place.
  auto* h = new (base_) SegmentHeader{};
  h->slot_count = slot_count_;
  h->slot_floats = slot_floats_;
  h->version = kVersion;
  for (std::uint32_t i = 0; i < slot_count_; ++i) new (SlotAt(base_, slot_floats_, i)) SlotHeader{};
  std::atomic_thread_fence(std::memory_order_release);
  reinterpret_cast<std::atomic<std::uint64_t>*>(&h->magic)->store(kMagic, std::memory_order_release);
}

PatchBufferWriter::~PatchBufferWriter() {
  if (base_ != nullptr) ::munmap(base_, size_);
  ::shm_unlink(name_.c_str());
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::vector<std::string> SweepStaleSegments(std::chrono::seconds min_age) {
  std::vector<std::string> removed;
  DIR* d = ::opendir("/dev/shm");
  if (d == nullptr) return removed;
  const std::string prefix = "edl-terrain-";
  const auto now = std::time(nullptr);
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.rfind(prefix, 0) != 0) continue;
    const std::string seg = "/" + n;
    const int fd = ::shm_open(seg.c_str(), O_RDONLY | O_NOFOLLOW, 0);
    if (fd < 0) continue;
    struct stat st {};
    const bool mine = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid();
    const bool old = mine && now - st.st_ctime >= min_age.count();
    if (old && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      if (::shm_unlink(seg.c_str()) == 0) removed.push_back(seg);
    }
    ::close(fd);
  }
  ::closedir(d);
  std::sort(removed.begin(), removed.end());
  return removed;
}

void PatchBufferWriter::Write(std::uint32_t slot, const Patch& patch, SlotRole role, std::uint32_t instrument,
                              std::uint64_t uploaded_step) {
  if (slot >= slot_count_) throw std::invalid_argument("PatchBufferWriter::Write: slot out of range");
  const std::size_t n = static_cast<std::size_t>(patch.key.rows) * static_cast<std::size_t>(patch.key.cols);
  if (patch.key.rows <= 0 || patch.key.cols <= 0 || n != patch.height.size() || n > slot_floats_)
    throw std::invalid_argument("PatchBufferWriter::Write: patch of " + std::to_string(patch.key.rows) + " x " +
                                std::to_string(patch.key.cols) + " does not fit a slot of " +
                                std::to_string(slot_floats_) + " floats (or its heights mismatch)");
  SlotHeader* s = SlotAt(base_, slot_floats_, slot);
  const std::uint64_t seq = s->seq.load(std::memory_order_relaxed);
  s->seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s->role = static_cast<std::int32_t>(role);
  s->instrument = instrument;
  s->level = patch.key.level;
  s->rows = patch.key.rows;
  s->cols = patch.key.cols;
  s->row0 = patch.key.row0;
  s->col0 = patch.key.col0;
  s->uploaded_step = uploaded_step;
  s->step = patch.step;
  if (n > 0) std::memcpy(reinterpret_cast<char*>(s) + sizeof(SlotHeader), patch.height.data(), n * sizeof(float));
  s->seq.store(seq + 2, std::memory_order_release);
}

void PatchBufferWriter::Clear(std::uint32_t slot) {
  if (slot >= slot_count_) throw std::invalid_argument("PatchBufferWriter::Clear: slot out of range");
  SlotHeader* s = SlotAt(base_, slot_floats_, slot);
  const std::uint64_t seq = s->seq.load(std::memory_order_relaxed);
  s->seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s->role = static_cast<std::int32_t>(SlotRole::kEmpty);
  s->rows = 0;
  s->cols = 0;
  s->seq.store(seq + 2, std::memory_order_release);
}

void PatchBufferWriter::WriteStats(const ServerStats& stats) {
  auto* h = static_cast<SegmentHeader*>(base_);
  const std::uint64_t seq = h->stats_seq.load(std::memory_order_relaxed);
  h->stats_seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(static_cast<void*>(&h->stats), &stats, sizeof(ServerStats));
  h->stats_seq.store(seq + 2, std::memory_order_release);
}

PatchBufferReader::PatchBufferReader(const std::string& name) {
  const int fd = ::shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) throw std::runtime_error(Errno("terrain patch segment " + name));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < sizeof(SegmentHeader)) {
    ::close(fd);
    throw std::runtime_error("terrain patch segment " + name + ": too small");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  void* p = ::mmap(nullptr, size_, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) throw std::runtime_error(Errno("mmap " + name));
  base_ = p;
  const auto* h = static_cast<const SegmentHeader*>(base_);
  const std::uint64_t magic = reinterpret_cast<const std::atomic<std::uint64_t>*>(&h->magic)->load(std::memory_order_acquire);
  if (magic != kMagic || h->version != kVersion || SegmentBytes(h->slot_count, h->slot_floats) != size_) {
    ::munmap(const_cast<void*>(base_), size_);
    base_ = nullptr;
    throw std::runtime_error("terrain patch segment " + name + ": not a version-1 patch segment");
  }
  slot_count_ = h->slot_count;
  slot_floats_ = h->slot_floats;
}

PatchBufferReader::~PatchBufferReader() {
  if (base_ != nullptr) ::munmap(const_cast<void*>(base_), size_);
}

std::uint64_t PatchBufferReader::Sequence(std::uint32_t slot) const {
  if (slot >= slot_count_) throw std::invalid_argument("PatchBufferReader::Sequence: slot out of range");
  return SlotAt(base_, slot_floats_, slot)->seq.load(std::memory_order_acquire);
}

bool PatchBufferReader::TryRead(std::uint32_t slot, SlotCopy& out) const {
  if (slot >= slot_count_) throw std::invalid_argument("PatchBufferReader::TryRead: slot out of range");
  const SlotHeader* s = SlotAt(base_, slot_floats_, slot);
  const std::uint64_t s1 = s->seq.load(std::memory_order_acquire);
  if (s1 & 1U) return false;
  SlotHeader h;
  std::memcpy(static_cast<void*>(&h), s, sizeof(SlotHeader));
  const std::int64_t n = static_cast<std::int64_t>(h.rows) * h.cols;
  if (h.rows < 0 || h.cols < 0 || n > static_cast<std::int64_t>(slot_floats_)) {
    std::atomic_thread_fence(std::memory_order_acquire);
    return false;  // torn header (the sequence check would fail too)
  }
  out.patch.height.resize(static_cast<std::size_t>(n));
  // An empty slot has no heights and its vector no storage: memcpy of a null
  // pointer is undefined even for zero bytes (UBSan, tools/sanitize.sh asan).
  if (n > 0) {
    std::memcpy(out.patch.height.data(), reinterpret_cast<const char*>(s) + sizeof(SlotHeader),
                static_cast<std::size_t>(n) * sizeof(float));
  }
  std::atomic_thread_fence(std::memory_order_acquire);
  if (s->seq.load(std::memory_order_relaxed) != s1) return false;
  out.patch.key = PatchKey{h.level, h.row0, h.col0, h.rows, h.cols};
  out.patch.step = h.step;
  out.role = static_cast<SlotRole>(h.role);
  out.instrument = h.instrument;
  out.uploaded_step = h.uploaded_step;
  out.sequence = s1;
  return true;
}

ServerStats PatchBufferReader::ReadStats() const {
  const auto* h = static_cast<const SegmentHeader*>(base_);
  ServerStats st;
  for (int attempt = 0; attempt < 1000000; ++attempt) {
    const std::uint64_t s1 = h->stats_seq.load(std::memory_order_acquire);
    if (s1 & 1U) continue;
    std::memcpy(&st, static_cast<const void*>(&h->stats), sizeof(ServerStats));
    std::atomic_thread_fence(std::memory_order_acquire);
    if (h->stats_seq.load(std::memory_order_relaxed) == s1) return st;
  }
  return st;
}

}  // namespace edl::terrain
