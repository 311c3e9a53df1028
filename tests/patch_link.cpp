// Terrain patches as large DDS samples between two hosts: the sender
// generates `count` 257 x 257 patches of the synthetic cratered terrain
// (CompositeTerrain, seed 7, level 12, 264 KB each) and publishes each as one
// TerrainPatch with the shipped QoS profile edl_patch_writer; the receiver
// (edl_patch_reader) regenerates every patch itself and checks what it got
// bit for bit. Run each side on its host (tests/terrain_patch_netns.sh puts
// them in two network namespaces joined by a veth pair, EDL_DDS_INTERFACE
// naming each side's address). Prints the volume and the rate; exit 0 only
// if every patch arrived intact.
//   edl_test_patch_link send|recv DOMAIN COUNT [TIMEOUT_S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <thread>

#include "edl/dds.hpp"
#include "edl/terrain/patch_message.hpp"
#include "edl/terrain/synthetic_terrain.hpp"
#include "edl/topics.hpp"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

edl::terrain::PatchKey KeyOf(std::uint32_t i) {
  // Level 12 (25 cm on Mars), 257 x 257 samples, patches side by side.
  return {12, std::int64_t{1} << 22, (std::int64_t{1} << 23) + std::int64_t{256} * i, 257, 257};
}

edl::terrain::CompositeTerrain Generator() {
  edl::terrain::CompositeConfig c;
  c.common.seed = 7;
  c.common.radius = 3389.5e3;
  return edl::terrain::CompositeTerrain(c);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || (std::string(argv[1]) != "send" && std::string(argv[1]) != "recv")) {
    std::fprintf(stderr, "usage: %s send|recv DOMAIN COUNT [TIMEOUT_S]\n", argv[0]);
    return 2;
  }
  const bool send = std::string(argv[1]) == "send";
  const int domain = std::atoi(argv[2]);
  const auto count = static_cast<std::uint32_t>(std::atoi(argv[3]));
  const double timeout = argc > 4 ? std::atof(argv[4]) : 60.0;
  try {
    const edl::terrain::CompositeTerrain gen = Generator();
    edl::dds::Participant p(domain, send ? "patch-link-send" : "patch-link-recv");
    const auto t0 = Clock::now();
    if (send) {
      edl::dds::Writer<edl::msg::TerrainPatch, edl::msg::TerrainPatchPubSubType> w(p, edl::topics::kTerrainPatch,
                                                                                   edl::qos::kPatchWriter);
      while (w.Matched() < 1) {
        if (Since(t0) > timeout) {
          std::fprintf(stderr, "send: no receiver matched within %.0f s\n", timeout);
          return 1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::fprintf(stderr, "send: matched after %.2f s\n", Since(t0));
      const auto t1 = Clock::now();
      double bytes = 0.0;
      for (std::uint32_t i = 0; i < count; ++i) {
        const edl::terrain::Patch patch = gen.Generate(KeyOf(i));
        edl::msg::TerrainPatch m = edl::terrain::PatchMessage(patch, edl::terrain::SlotRole::kTile, 0, i % 64, "patch-link",
                                                              i / 8, i % 8);
        w.Write(m);
        bytes += 4.0 * static_cast<double>(patch.height.size());
      }
      const auto rc = w.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(timeout), 0));
      const double dt = Since(t1);
      if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        std::fprintf(stderr, "send: not every patch acknowledged within %.0f s\n", timeout);
        return 1;
      }
      std::printf("send: %u patches, %.1f MB generated, published and acknowledged in %.3f s (%.1f MB/s)\n", count,
                  bytes / 1e6, dt, bytes / 1e6 / dt);
      return 0;
    }
    edl::dds::Reader<edl::msg::TerrainPatch, edl::msg::TerrainPatchPubSubType> r(p, edl::topics::kTerrainPatch,
                                                                               edl::qos::kPatchReader);
    edl::dds::Waiter waiter;
    std::set<std::uint32_t> got;
    std::uint32_t bad = 0;
    double bytes = 0.0;
    Clock::time_point first{};
    waiter.Add(r.condition(), [&] {
      return r.TakeAll([&](const edl::msg::TerrainPatch& sample) {
        if (got.empty()) first = Clock::now();
        edl::msg::TerrainPatch m = sample;
        const std::uint32_t i = static_cast<std::uint32_t>(m.step()) * 8U + m.index();
        const edl::terrain::Patch want = gen.Generate(KeyOf(i));
        const edl::terrain::Patch have = edl::terrain::PatchOfMessage(m);
        const bool same = have.key == want.key && have.step == want.step && have.height.size() == want.height.size() &&
                          std::memcmp(have.height.data(), want.height.data(), 4 * want.height.size()) == 0;
        if (!same) {
          ++bad;
          std::fprintf(stderr, "recv: patch %u differs from the generator's\n", i);
        }
        if (!got.insert(i).second) {
          ++bad;
          std::fprintf(stderr, "recv: patch %u received twice\n", i);
        }
        bytes += 4.0 * static_cast<double>(have.height.size());
      });
    });
    std::fprintf(stderr, "recv: listening on domain %d\n", domain);
    const bool all = waiter.WaitUntil([&] { return got.size() >= count; },
                                      t0 + std::chrono::milliseconds(static_cast<long>(timeout * 1e3)));
    const double dt = got.empty() ? 0.0 : Since(first);
    std::printf("recv: %zu of %u patches (%.1f MB) in %.3f s after the first, %u bad%s\n", got.size(), count,
                bytes / 1e6, dt, bad, all ? "" : " (timed out)");
    return all && bad == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
}
