// libFuzzer target: incoming DDS samples, from raw CDR bytes. The first input
// byte picks one of the 16 topic types, the rest is the serialized payload
// (CDR encapsulation header first), handed to the type support our readers
// register (edl::dds::CheckedType over the fastddsgen PubSubType) exactly as
// Fast DDS does on receipt. A sample that
// deserializes then goes through what every receiver does before trusting
// it (the run id and step an inbox files it under, the service ids the
// orchestrator names in errors) and must serialize back to bytes that
// deserialize to the same bytes again.
//
// Oracle: deserialize returning false is the acceptable failure; an
// exception escaping deserialize (it would escape Fast DDS's take on the
// node's WaitSet thread and end the process: the generated code let
// BadParamException out, hence CheckedType), a crash, a sanitizer report or
// a round trip that changes the sample is a defect.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "edl/dds.hpp"
#include "edl/topics.hpp"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/commandPubSubTypes.h"
#include "edl_idl/environmentPubSubTypes.h"
#include "edl_idl/instrumentsPubSubTypes.h"
#include "edl_idl/runPubSubTypes.h"
#include "edl_idl/statemachinePubSubTypes.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

Payload PayloadOf(const std::uint8_t* data, std::size_t size) {
  Payload p(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(p.data, data, size);
  p.length = static_cast<std::uint32_t>(size);
  return p;
}

template <class T, class Type>
std::vector<std::uint8_t> Serialize(Type& type, T& sample) {
  Payload out(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &out)) std::abort();  // a sample we hold must serialize
  return {out.data, out.data + out.length};
}

// What a receiver does with a sample before it trusts it.
template <class T>
void Receive(const T& s) {
  static const std::string kRunId = "run-fuzz";
  volatile bool ours = s.run_id() == kRunId;
  (void)ours;
}
void Name(std::uint8_t service) {
  volatile std::size_t n = edl::ServiceName(static_cast<edl::Service>(service)).size();
  (void)n;
}
void Inspect(const edl::msg::StepAck& a) {
  Name(a.service());
  for (const auto& r : a.reports()) Name(r.service());
  for (const auto& e : a.events()) Name(e.source());
}
void Inspect(const edl::msg::ServiceReport& r) { Name(r.service()); }
void Inspect(const edl::msg::Event& e) { Name(e.source()); }
void Inspect(const edl::msg::ServiceStatus& s) { Name(s.service()); }
template <class T>
void Inspect(const T&) {}

template <class T, class PubSub>
void Check(const std::uint8_t* data, std::size_t size, bool has_run_id) {
  edl::dds::CheckedType<PubSub> type;
  T sample;
  Payload in = PayloadOf(data, size);
  if (!type.deserialize(&in, &sample)) return;
  if constexpr (requires { sample.run_id(); }) {
    if (has_run_id) Receive(sample);
  }
  Inspect(sample);
  const std::vector<std::uint8_t> once = Serialize(type, sample);
  T again;
  Payload p = PayloadOf(once.data(), once.size());
  if (!type.deserialize(&p, &again)) std::abort();
  if (Serialize(type, again) != once) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  namespace m = edl::msg;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 16) {
    case 0: Check<m::Tick, m::TickPubSubType>(p, n, true); break;
    case 1: Check<m::StepAck, m::StepAckPubSubType>(p, n, true); break;
    case 2: Check<m::ServiceReport, m::ServiceReportPubSubType>(p, n, false); break;
    case 3: Check<m::RunControl, m::RunControlPubSubType>(p, n, true); break;
    case 4: Check<m::ServiceStatus, m::ServiceStatusPubSubType>(p, n, true); break;
    case 5: Check<m::RunConfig, m::RunConfigPubSubType>(p, n, true); break;
    case 6: Check<m::BodyState, m::BodyStatePubSubType>(p, n, true); break;
    case 7: Check<m::BodyLoads, m::BodyLoadsPubSubType>(p, n, true); break;
    case 8: Check<m::Command, m::CommandPubSubType>(p, n, true); break;
    case 9: Check<m::Event, m::EventPubSubType>(p, n, true); break;
    case 10: Check<m::AtmosphereSample, m::AtmosphereSamplePubSubType>(p, n, true); break;
    case 11: Check<m::AltimeterMeasurement, m::AltimeterMeasurementPubSubType>(p, n, true); break;
    case 12: Check<m::MachineStatus, m::MachineStatusPubSubType>(p, n, true); break;
    case 13: Check<m::TerrainHeight, m::TerrainHeightPubSubType>(p, n, true); break;
    case 14: Check<m::TerrainPatch, m::TerrainPatchPubSubType>(p, n, true); break;
    default: Check<m::TerrainServerStatus, m::TerrainServerStatusPubSubType>(p, n, true); break;
  }
  return 0;
}
