// edl-statemachine: the statemachine service process.
#include "statemachine_node.hpp"

int main(int argc, char** argv) {
  return edl::RunServiceMain(argc, argv, edl::Service::kStatemachine, [](edl::NodeOptions o) {
    return std::make_unique<edl::sm::StatemachineNode>(std::move(o));
  });
}
