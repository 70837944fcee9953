// Fuzzes mesh files through assimp (load_mesh, data/render/mesh_file.h). assimp chooses its
// importer by the file's suffix, so the input's first byte picks one of .obj, .stl, .ply, .off and
// the rest is the file. voxgrasp::Error is the expected rejection; anything else escaping, a crash
// or a sanitizer report is a finding. An accepted mesh must hold triangles over its vertices.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "data/render/mesh_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kSuffixes[] = {".obj", ".stl", ".ply", ".off"};
  const std::string path = voxgrasp::fuzz::write_temp_file(data + 1, size - 1, kSuffixes[data[0] % 4]);
  voxgrasp::TriangleMesh mesh;
  try {
    mesh = voxgrasp::load_mesh(path);
  } catch (const voxgrasp::Error&) {
    return 0;
  }
  if (mesh.triangles.empty()) std::abort();  // accepted without triangles
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      if (t[i] < 0 || t[i] >= static_cast<int>(mesh.vertices.size())) std::abort();  // index out of range
  return 0;
}
