// The 3D page of a result, `sherd segment --html`: NAME.html, one
// self-contained file that opens offline in a browser.
//
// The page carries the viewer (three.js and web/src, bundled by esbuild at
// build time and embedded into sherd), the JSON report (less the lines'
// vertex lists) and the mesh: vertices in Morton order with positions
// quantised to 16 bits per axis, triangles and line vertices as
// zigzag deltas, the face of each vertex and its judged roughness on a
// log scale in 8 bits, every array stored byte-planar and the whole
// deflated (zlib) and base64-encoded; the page inflates it with the
// browser's DecompressionStream. Orbit, zoom, pan; colour by face, by type
// or as a roughness heat map; edge lines by kind; a click on a face shows
// its descriptors.
#pragma once

#include "sherd/report/write_result.h"

#include <filesystem>
#include <string>

namespace sherd {

/// Whether this build has the viewer (CMake's SHERD_VIEWER: web/node_modules
/// was there when sherd was built).
[[nodiscard]] bool html_viewer_available();

/// \throw Error saying how to get the viewer when the build has none.
void require_html_viewer();

/// The page as text. \throw Error when the build has no viewer.
[[nodiscard]] std::string result_page(const Mesh& mesh, const SegmentResult& result, const ResultContext& context);

/// Writes OUTDIR/NAME.html atomically. Returns its path.
std::filesystem::path write_html(const std::filesystem::path& outdir, const Mesh& mesh, const SegmentResult& result,
                                 const ResultContext& context);

}  // namespace sherd
