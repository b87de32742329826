// Calls into every installed layer: io (read_mesh_from_memory), core
// (segment), report (params_to_json) and eval (evaluate), so that a layer
// missing from the export, or a dependency one of them lacks, fails to link.
#include <sherd/eval/eval.h>
#include <sherd/io/read_mesh.h>
#include <sherd/pipeline.h>
#include <sherd/report/params_json.h>

#include <cstdio>
#include <vector>

int main() {
  const char* tetrahedron = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const sherd::LoadedMesh in = sherd::read_mesh_from_memory(tetrahedron, "tetrahedron.off");
  const sherd::SegmentResult r = sherd::segment(in.mesh);
  const bool has_beta = sherd::params_to_json(sherd::SegmentParams{}).contains("beta");
  const std::vector<std::uint8_t> fracture(in.mesh.vertex_count(), 0);
  const sherd::EvalScores s = sherd::evaluate(in.mesh, r.labels.face_of_vertex, fracture,
                                              r.labels.face_of_vertex, fracture, r.edge);
  std::printf("install_consumer: read %zu vertices, %d faces, adjusted Rand index %g%s\n", in.mesh.vertex_count(),
              r.labels.count, s.adjusted_rand_index, has_beta ? "" : " (params_to_json lacks beta)");
  return has_beta ? 0 : 1;
}
