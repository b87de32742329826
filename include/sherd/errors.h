// The exceptions sherd throws at its public boundary (pmp's small hierarchy):
// no std or third-party exception leaves the library for a problem of the
// input, the parameters or the file system (only std::bad_alloc, when
// memory runs out). Every message is one line naming the file and the
// problem, so the CLI prints what() as it is; input that came from no file
// (a mesh in memory) has the problem alone, and the CLI adds its file.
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
  /// A mesh in memory that sherd cannot use (more vertices than it analyses).
  explicit InvalidInput(const std::string& problem) : Error(problem) {}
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
