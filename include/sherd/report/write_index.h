// The batch index: OUTDIR/index.html lists every fragment of a run with its
// thumbnail (NAME.thumb.png, from write_pictures.h), face and fracture counts and warnings —
// failed inputs first, then fragments with warnings, then the rest — each
// linking to its page (NAME.html, else the sheet NAME.png).
#pragma once

#include "sherd/report/write_result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace sherd {

struct IndexEntry {
  std::string name;                   ///< input file name
  std::string error;                  ///< non-empty: the input failed, with this message
  std::string link;                   ///< file in OUTDIR the entry links to (empty: none)
  std::string thumbnail;              ///< file in OUTDIR (empty: none)
  std::size_t vertices = 0, faces = 0, fracture_faces = 0, lines = 0;
  double fracture_area_share = 0;
  std::vector<std::string> warnings;
};

/// The entry of an input that failed with `error`.
[[nodiscard]] IndexEntry failed_entry(const std::filesystem::path& input, std::string error);

/// Writes OUTDIR/index.html atomically. Returns its path.
std::filesystem::path write_index(const std::filesystem::path& outdir, std::vector<IndexEntry> entries);

}  // namespace sherd
