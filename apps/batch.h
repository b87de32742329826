// The batch of `sherd segment`, planned before any work: which mesh files
// the inputs name (files as given, folders walked with their subfolders),
// where each one's result set goes (mirroring the folders walked), and which
// inputs cannot run (a missing path, a dangling link, a folder without
// meshes, results that would overwrite another input's), so that one bad
// path stops nothing but itself and no result overwrites another.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sherd::cli {

/// One input of the batch.
struct BatchItem {
  std::filesystem::path input;    ///< the mesh file as given or found, or the path that is not one
  std::filesystem::path results;  ///< base of its result set, OUTDIR/SUB/NAME (see result_paths)
  std::string problem;            ///< when not empty, why it does not run (said after `input`)
};

/// The batch of `inputs` with results under `outdir`, in the order given,
/// each folder's files sorted by path. A file given goes to OUTDIR/NAME; a
/// folder's file SUB/NAME.ext, to OUTDIR/SUB/NAME. Folders are walked
/// through links, leaving out hidden entries (".*", macOS "._*" forks
/// included) and files named like results (*.segmented.ply, *.edges.obj).
/// Inputs whose NAME would clash in one output folder keep their extension
/// in it (frag.obj and frag.ply: NAME frag.obj and frag.ply); those that
/// still clash are refused, each naming the others; one file named twice
/// runs once.
[[nodiscard]] std::vector<BatchItem> plan_batch(const std::vector<std::string>& inputs,
                                                const std::filesystem::path& outdir);

}  // namespace sherd::cli
