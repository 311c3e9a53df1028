// The in-process delivery of hosted nodes (dds::LocalBus): a writer on the
// bus hands each sample to the topic's local inbox, which keeps samples by
// step and drops another run's; a writer with neither DDS nor a bus
// (a public topic the run does not publish) does nothing.
#include <gtest/gtest.h>

#include "edl/dds.hpp"
#include "edl_idl/run.h"
#include "edl_idl/runPubSubTypes.h"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace edl::dds {
namespace {

using PatchWriter = Writer<msg::TerrainPatch, msg::TerrainPatchPubSubType>;
using PatchInbox = StepInbox<msg::TerrainPatch, msg::TerrainPatchPubSubType>;

msg::TerrainPatch Patch(const std::string& run, std::uint64_t step, std::uint32_t index) {
  msg::TerrainPatch p;
  p.run_id(run);
  p.step(step);
  p.index(index);
  return p;
}

TEST(LocalBus, WriterHandsSamplesToTheInboxByStep) {
  LocalBus bus;
  PatchInbox inbox(bus, "edl/terrain/patch", "run-a");
  PatchWriter w(nullptr, "edl/terrain/patch", qos::kPatchWriter, &bus);
  EXPECT_FALSE(w.on_dds());
  w.Write(Patch("run-a", 3, 0));
  w.Write(Patch("run-a", 3, 1));
  w.Write(Patch("run-b", 3, 2));  // another run: dropped by the inbox
  w.Write(Patch("run-a", 4, 0));
  EXPECT_EQ(inbox.CountAt(3), 0U);  // nothing before the drain
  EXPECT_EQ(inbox.Drain(), 4U);
  EXPECT_EQ(inbox.CountAt(3), 2U);
  EXPECT_EQ(inbox.CountAt(4), 1U);
  EXPECT_EQ(inbox.foreign_samples(), 1U);
  const auto at3 = inbox.TakeAt(3);
  ASSERT_EQ(at3.size(), 2U);
  EXPECT_EQ(at3[0].index(), 0U);  // in the order written
  EXPECT_EQ(at3[1].index(), 1U);
  EXPECT_EQ(inbox.Drain(), 0U);  // each sample once
}

TEST(LocalBus, NoSubscriberAndDisabledWritersDoNothing) {
  LocalBus bus;
  PatchWriter to_nobody(nullptr, "edl/terrain/patch", qos::kPatchWriter, &bus);
  to_nobody.Write(Patch("run-a", 0, 0));
  EXPECT_EQ(bus.Find<msg::TerrainPatch>("edl/terrain/patch"), nullptr);
  PatchWriter disabled(nullptr, "edl/terrain/patch", qos::kPatchWriter, nullptr);
  disabled.Write(Patch("run-a", 0, 0));
  EXPECT_EQ(disabled.Matched(), 0);
}

TEST(LocalBusOffNominal, OneTopicTwoTypesThrows) {
  LocalBus bus;
  bus.Subscribe<msg::TerrainPatch>("edl/x");
  EXPECT_THROW(bus.Subscribe<msg::Tick>("edl/x"), DdsError);
  EXPECT_EQ(bus.Find<msg::Tick>("edl/x"), nullptr);
}

}  // namespace
}  // namespace edl::dds
