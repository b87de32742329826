// The exceptions sherd throws at its public boundary (pmp's small hierarchy).
// Every message already names the file and the problem in one line, so the
// CLI prints what() as it is.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace sherd {

/// Base of every sherd error.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The file's content is not a mesh sherd can use (bad format, lying header,
/// out-of-range index, NaN coordinate, no triangles).
struct InvalidInput : Error {
  InvalidInput(const std::filesystem::path& file, const std::string& problem)
      : Error(file.string() + ": " + problem) {}
};

/// The file system refused: missing, unreadable or unwritable file.
struct IoError : Error {
  IoError(const std::filesystem::path& file, const std::string& problem)
      : Error(file.string() + ": " + problem) {}
};

/// Parameters out of their valid range.
struct InvalidParams : Error {
  using Error::Error;
};

}  // namespace sherd
