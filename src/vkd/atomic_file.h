// atomic_file.h: output files appear whole or not at all.
#pragma once
#include <string>

namespace vkd {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so an
/// interrupted run never leaves a truncated file. Throws std::runtime_error on I/O failure.
void write_file_atomic(const std::string& path, const std::string& content);

/// Installs SIGINT/SIGTERM handlers that remove any temporary file being written, print a
/// message and exit with 130/143.
void install_interrupt_handlers();

/// Registers/unregisters a temporary path for removal on interruption (used by writers that
/// write through libraries, e.g. VTK).
void register_temp(const std::string& path);
void unregister_temp(const std::string& path);

}  // namespace vkd
