// The pictures of one result, as `sherd segment --render --html` writes
// them: NAME.png (render_png.h), NAME.html (write_html.h) and, for the
// batch index (write_index.h), NAME.thumb.png, from one preparation of the
// mesh for drawing.
#pragma once

#include "sherd/report/render_png.h"
#include "sherd/report/write_index.h"

namespace sherd {

struct PictureOptions {
  bool png = false;        ///< NAME.png
  RenderOptions render;    ///< of NAME.png
  bool html = false;       ///< NAME.html
  bool thumbnail = false;  ///< NAME.thumb.png, 256 pixels square
};

/// Writes the pictures asked for as `base`.png, .html and .thumb.png (base
/// as for write_result), each atomically, and returns the fragment's entry
/// in OUTDIR/index.html (linking to NAME.html when written, else NAME.png,
/// else NAME.json, relative to `outdir`). \throw Error, IoError.
IndexEntry write_pictures(const std::filesystem::path& base, const std::filesystem::path& outdir, const Mesh& mesh,
                          const SegmentResult& result, const ResultContext& context, const PictureOptions& options);

}  // namespace sherd
