// edl-environment: the environment service process.
#include "environment_node.hpp"

int main(int argc, char** argv) {
  return edl::RunServiceMain(argc, argv, edl::Service::kEnvironment, [](edl::NodeOptions o) {
    return std::make_unique<edl::env::EnvironmentNode>(std::move(o));
  });
}
