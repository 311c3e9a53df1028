#include "edl/dds.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "edl_idl/runPubSubTypes.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

Payload PayloadOf(const std::vector<unsigned char>& bytes) {
  Payload p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

}  // namespace

// Issue 19: the first input fuzz/messages_fuzz.cpp crashed on: a TerrainPatch
// whose CDR encapsulation starts with a non-zero byte. The generated type
// throws (out of DataReader::take, ending the node); ours refuses the sample.
TEST(CheckedTypeOffNominal, MalformedSampleIsRefusedNotThrown) {
  const std::vector<unsigned char> bytes{0x0e, 0x00, 0x01, 0x00, 0x00, 0x09, 0x00, 0x00, 0x00, 'r', 'u', 'n', '-', 'f'};
  edl::msg::TerrainPatch patch;
  Payload generated_in = PayloadOf(bytes);
  edl::msg::TerrainPatchPubSubType generated;
  EXPECT_THROW(generated.deserialize(&generated_in, &patch), eprosima::fastcdr::exception::Exception);
  Payload in = PayloadOf(bytes);
  edl::dds::CheckedType<edl::msg::TerrainPatchPubSubType> checked;
  EXPECT_FALSE(checked.deserialize(&in, &patch));
}

TEST(CheckedTypeNominal, WellFormedSampleRoundTrips) {
  edl::dds::CheckedType<edl::msg::StepAckPubSubType> type;
  edl::msg::StepAck ack;
  ack.run_id("run-1");
  ack.step(42);
  ack.reports().resize(2);
  ack.reports()[1].detail("text");
  Payload out(type.getSerializedSizeProvider(&ack)());
  ASSERT_TRUE(type.serialize(&ack, &out));
  edl::msg::StepAck back;
  ASSERT_TRUE(type.deserialize(&out, &back));
  EXPECT_EQ(back.run_id(), "run-1");
  EXPECT_EQ(back.step(), 42u);
  ASSERT_EQ(back.reports().size(), 2u);
  EXPECT_EQ(back.reports()[1].detail(), "text");
}
