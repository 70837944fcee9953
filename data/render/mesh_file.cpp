// Mesh loading with assimp.
#include "data/render/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <filesystem>

#include "core/error.h"

namespace voxgrasp {
namespace {

void collect_node(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, double scale,
                  TriangleMesh& out) {
  aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points / lines left after SortByPType
      out.triangles.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                                 base + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect_node(scene, node->mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, double scale) {
  VG_CHECK(std::isfinite(scale) && scale > 0, "load_mesh: scale " << scale << " must be > 0 (" << path << ")");
  std::error_code ec;
  VG_CHECK(std::filesystem::is_regular_file(path, ec),
           "load_mesh: mesh file '" << path << "' does not exist or is not a regular file");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  // assimp's area check drops triangles below 1e-6 square units, i.e. most triangles of a scan
  // in metres (YCB: median 4e-7 m^2). Degenerates by area are removed below, after scaling.
  importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_FindDegenerates | aiProcess_SortByPType);
  VG_CHECK(scene != nullptr && scene->mRootNode != nullptr,
           "load_mesh: cannot read mesh '" << path << "': " << importer.GetErrorString());
  TriangleMesh mesh;
  mesh.name = path;
  collect_node(scene, scene->mRootNode, aiMatrix4x4(), scale, mesh);
  for (const auto& v : mesh.vertices)
    VG_CHECK(v.allFinite(), "load_mesh: mesh '" << path << "' has a non-finite vertex");
  // Texture seams split vertices with the same position: join them so topology is meaningful.
  weld_vertices(mesh, 0.0);
  remove_degenerate_triangles(mesh);
  VG_CHECK(!mesh.triangles.empty(), "load_mesh: mesh '" << path << "' has no triangles");
  return mesh;
}

}  // namespace voxgrasp
