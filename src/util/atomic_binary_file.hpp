#pragma once
// Binary state files (checkpoints, gas states) written so that a crash never leaves a half
// file under the final name: to `<path>.tmp`, flushed and fsynced, then renamed over `path`
// (atomic on POSIX file systems). Read back with the closing checksum checked.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "src/util/binary_io.hpp"

namespace pollen {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

/// Runs body(writer) into path's temporary file, then publishes it as `path`.
template <class Body>
void write_binary_atomically(const std::filesystem::path& path, const Body& body) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw std::runtime_error("cannot write " + tmp.string());
  BinaryWriter out(f.get());
  body(out);
  out.finish();
  if (std::fflush(f.get()) != 0 || fsync(fileno(f.get())) != 0)
    throw std::runtime_error("cannot flush " + tmp.string());
  f.reset();
  std::filesystem::rename(tmp, path);
}

/// Opens `path` for reading; `missing` is the message if it does not exist.
inline std::unique_ptr<std::FILE, FileCloser> open_binary(const std::filesystem::path& path,
                                                          const std::string& missing) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error(missing + ": " + path.string());
  return f;
}

}  // namespace pollen
