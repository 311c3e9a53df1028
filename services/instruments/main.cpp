// edl-instruments: the instruments service process.
#include "instruments_node.hpp"

int main(int argc, char** argv) {
  return edl::RunServiceMain(argc, argv, edl::Service::kInstruments, [](edl::NodeOptions o) {
    return std::make_unique<edl::instruments::InstrumentsNode>(std::move(o));
  });
}
