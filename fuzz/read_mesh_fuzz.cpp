// libFuzzer entry for the mesh readers (meshoptimizer fuzzes every decoder).
// Built once per format with SHERD_FUZZ_NAME set to a file name of that
// format's extension, which is the hint read_mesh_from_memory falls back on
// when the content does not tell. A sherd::Error is the expected answer to
// bad bytes; any other exception, a crash, a sanitizer report, a hang or a
// huge allocation is a finding. A mesh that loads must also keep the
// promises of stage 0, checked here so that the fuzzer finds logic errors too.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sherd/errors.h"
#include "sherd/io/read_mesh.h"

namespace {

/// Every triangle indexes existing vertices with three distinct corners,
/// every coordinate and the origin are finite, the kept double positions and
/// every extra property have one value per vertex.
bool keeps_stage0_promises(const sherd::LoadedMesh& loaded) {
  const std::size_t n = loaded.mesh.positions.size();
  if (loaded.mesh.triangles.empty()) return false;
  for (const sherd::Triangle& t : loaded.mesh.triangles)
    if (t[0] >= n || t[1] >= n || t[2] >= n || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  for (const sherd::Vec3& p : loaded.mesh.positions)
    if (!p.allFinite()) return false;
  if (!loaded.mesh.origin.allFinite()) return false;
  if (!loaded.input_positions.empty() && loaded.input_positions.size() != n) return false;
  for (const auto& [name, values] : loaded.vertex_properties)
    if (values.size() != n) return false;
  return loaded.cleaning.unreferenced_vertices <= n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto loaded = sherd::read_mesh_from_memory(
        std::string_view(reinterpret_cast<const char*>(data), size), SHERD_FUZZ_NAME);
    if (!keeps_stage0_promises(loaded)) __builtin_trap();
  } catch (const sherd::Error&) {
    // Bad input, reported as it should be.
  }
  return 0;
}
