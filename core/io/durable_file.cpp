#include "io/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace crater {

namespace {

void flush_to_disk(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string() + " to flush it");
  const int status = ::fsync(fd);
  ::close(fd);
  if (status != 0) throw std::runtime_error("cannot flush " + path.string() + " to disk");
}

}  // namespace

void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to) {
  flush_to_disk(from, O_RDONLY);
  std::filesystem::rename(from, to);
  const auto directory = to.has_parent_path() ? to.parent_path() : std::filesystem::path(".");
  flush_to_disk(directory, O_RDONLY | O_DIRECTORY);
}

}  // namespace crater
