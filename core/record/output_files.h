#pragma once
// Files of an output folder that are complete or absent, whatever stops the program.

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/errors.h"

namespace parallax::record {

// Writes `path` through `write` (given the path to write) under a temporary name, then renames
// it: a file of the output folder is complete or absent, whatever stops the program.
template <class Write>
void writeAtomically(const std::filesystem::path& path, Write&& write) {
  const std::filesystem::path part = path.string() + ".part";
  try {
    write(part);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(part, ignored);  // no half-written file left beside the others
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) throw FileError(path.string() + ": cannot write file: " + ec.message());
}

// A stream's file, checked after its last byte reached the disk.
template <class Fill>
void writeText(const std::filesystem::path& path, Fill&& fill) {
  writeAtomically(path, [&](const std::filesystem::path& part) {
    std::ofstream f(part);
    if (!f) throw FileError(part.string() + ": cannot write file");
    fill(f);
    f.close();
    if (!f) throw FileError(path.string() + ": write failed (disk full?)");
  });
}

}  // namespace parallax::record
