// Patch buffers in POSIX shared memory: the same-host transport of terrain
// patches from the terrain server (one writer) to the instruments (readers).
//
// The segment holds `slot_count` slots of `slot_floats` heights each. Each
// slot is guarded by a sequence lock (Lamport / Linux seqlock): the writer
// makes the counter odd, writes the key and the heights, then makes it even
// again (release); a reader copies the slot and keeps the copy only if the
// counter was even and unchanged across the copy (acquire), so a reader never
// keeps a torn patch: it sees either the old or the new complete patch. A
// reader adopts a new copy only when it refreshes, at a step boundary, so the
// instrument's view never changes inside a step (a "buffer switch"). Server
// statistics sit in the header under their own sequence lock.
//
// Determinism in lockstep: the terrain node writes the patches of step k
// before it acknowledges k, and the instruments refresh after receiving that
// acknowledgement and before the terrain can start k+1, so the set of patches
// a query sees depends on the step only, never on wall-clock timing.
//
// Segment name: "/edl-terrain-<run id>" (PatchSegmentName). The writer
// creates (replacing a stale one) and unlinks it on destruction, and holds a
// shared flock on the segment for its life: a segment nobody holds a lock on
// belongs to a run whose writer was killed (SIGKILL cannot be cleaned up
// after), and SweepStaleSegments removes it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edl/terrain/patch.hpp"

namespace edl::terrain {

enum class SlotRole : std::int32_t { kEmpty = 0, kTile = 1, kBackup = 2 };

// What the server reports about itself (written each step it changes).
struct ServerStats {
  std::uint64_t patches_generated{0};
  std::uint64_t backups_generated{0};
  std::uint64_t pixels_generated{0};
  std::uint64_t late_patches{0};      // uploaded after their earliest predicted need
  double worst_lateness{0.0};         // [s] simulated time, max over patches
  double mean_generation_ns_per_px{0.0};  // running average (wall time)
  double mean_transport_ns_per_px{0.0};   // running average (wall time)
  std::uint64_t dropped_needs{0};     // needs not scheduled: no slot free
  std::uint64_t latency_steps{0};     // upload latency in force [steps]
};

// A slot's content as a reader copied it.
struct SlotCopy {
  Patch patch;
  SlotRole role{SlotRole::kEmpty};
  std::uint32_t instrument{0};     // index of the instrument a backup is for
  std::uint64_t uploaded_step{0};  // step whose acknowledgement announced it
  std::uint64_t sequence{0};       // the slot's (even) sequence number
};

std::string PatchSegmentName(const std::string& run_id);

// Removes the patch segments of ended runs: "/edl-terrain-*" segments of this
// user, older than min_age (a writer locks its segment right after creating
// it), on which no process holds a lock. Returns the names removed.
std::vector<std::string> SweepStaleSegments(std::chrono::seconds min_age);

// Where a terrain server's uploads go: the shared-memory buffers below (one
// host), or a transport the terrain node supplies (DDS samples, across
// hosts). Write() puts `patch` into slot `slot` as of step `uploaded_step`;
// WriteStats() reports the server's statistics when they change.
class PatchSink {
 public:
  virtual ~PatchSink() = default;
  virtual void Write(std::uint32_t slot, const Patch& patch, SlotRole role, std::uint32_t instrument,
                     std::uint64_t uploaded_step) = 0;
  virtual void WriteStats(const ServerStats& stats) = 0;
};

class PatchBufferWriter : public PatchSink {
 public:
  // Creates the segment. Throws std::invalid_argument for a bad name or size,
  // std::runtime_error if shm_open/ftruncate/mmap fail (with errno text).
  PatchBufferWriter(std::string name, std::uint32_t slot_count, std::uint32_t slot_floats);
  ~PatchBufferWriter() override;
  PatchBufferWriter(const PatchBufferWriter&) = delete;
  PatchBufferWriter& operator=(const PatchBufferWriter&) = delete;

  // Writes patch into slot under the slot's sequence lock. Throws
  // std::invalid_argument if slot >= slot_count or the patch does not fit.
  void Write(std::uint32_t slot, const Patch& patch, SlotRole role, std::uint32_t instrument,
             std::uint64_t uploaded_step) override;
  void Clear(std::uint32_t slot);
  void WriteStats(const ServerStats& stats) override;

  std::uint32_t slot_count() const { return slot_count_; }
  std::uint32_t slot_floats() const { return slot_floats_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::uint32_t slot_count_;
  std::uint32_t slot_floats_;
  std::size_t size_{0};
  int lock_fd_{-1};  // the segment, flock(LOCK_SH) held for the writer's life
  void* base_{nullptr};
};

class PatchBufferReader {
 public:
  // Opens an existing segment read-only. Throws std::runtime_error if it does
  // not exist or is not a patch segment (bad magic, version or size).
  explicit PatchBufferReader(const std::string& name);
  ~PatchBufferReader();
  PatchBufferReader(const PatchBufferReader&) = delete;
  PatchBufferReader& operator=(const PatchBufferReader&) = delete;

  std::uint32_t slot_count() const { return slot_count_; }
  // The slot's current sequence number (odd while being written).
  std::uint64_t Sequence(std::uint32_t slot) const;
  // Copies the slot. Returns false (out untouched in meaning) if the writer
  // was inside the slot during the copy: the caller retries or keeps its old
  // copy.
  bool TryRead(std::uint32_t slot, SlotCopy& out) const;
  // The server's statistics (retries until a consistent copy).
  ServerStats ReadStats() const;

 private:
  std::uint32_t slot_count_{0};
  std::uint32_t slot_floats_{0};
  std::size_t size_{0};
  const void* base_{nullptr};
};

}  // namespace edl::terrain
