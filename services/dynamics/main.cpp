// edl-dynamics: the dynamics service process.
#include "dynamics_node.hpp"

int main(int argc, char** argv) {
  return edl::RunServiceMain(argc, argv, edl::Service::kDynamics, [](edl::NodeOptions o) {
    return std::make_unique<edl::dyn::DynamicsNode>(std::move(o));
  });
}
