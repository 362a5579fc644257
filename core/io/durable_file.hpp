#pragma once
// Files that survive a crash of the machine whole or not at all: write to a
// temporary name, then durable_rename().
#include <filesystem>

namespace crater {

// Renames `from` to `to` once its bytes are on disk, then flushes the
// directory so the rename itself is durable. Throws std::runtime_error.
void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace crater
