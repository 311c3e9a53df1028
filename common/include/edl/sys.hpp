// Small facts about this process and host, shared by the nodes, the
// orchestrator and the CLI.
#pragma once

#include <filesystem>
#include <string>

namespace edl {

// This host's name ("unknown" if it cannot be read).
std::string HostName();
// Folder of the running executable (/proc/self/exe), or the working directory.
std::filesystem::path ExecutableDir();

}  // namespace edl
