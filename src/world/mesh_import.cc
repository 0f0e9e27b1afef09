#include "src/world/mesh_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <spdlog/spdlog.h>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& reason) {
  throw MeshImportError(file + ": " + reason);
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

struct Collector {
  const aiScene* scene = nullptr;
  const MeshImportConfig* config = nullptr;
  Eigen::Matrix3d R_IF_scaled;  // R_IF * diag(scale)
  std::vector<TriangleMesh> meshes;  // one per node with triangles (or one in total)
  std::vector<std::string> names;
  std::size_t triangles_read = 0;
  std::size_t points = 0, lines = 0;

  void Visit(const aiNode* node, const Eigen::Matrix4d& T_parent, int depth) {
    if (depth > 1000) Fail(config->file, "node hierarchy deeper than 1000");
    const Eigen::Matrix4d T = T_parent * ToEigen(node->mTransformation);
    if (!T.allFinite()) Fail(config->file, "non-finite node transform in node '" +
                                               std::string(node->mName.C_Str()) + "'");
    const bool flip = T.topLeftCorner<3, 3>().determinant() < 0;  // mirroring node transform
    TriangleMesh* target = nullptr;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] >= scene->mNumMeshes) Fail(config->file, "node mesh index out of range");
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
      std::size_t triangles = 0;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const unsigned n = mesh->mFaces[f].mNumIndices;
        if (n == 1) ++points;
        else if (n == 2) ++lines;
        else if (n == 3) ++triangles;
      }
      if (triangles == 0) continue;
      if (target == nullptr) {
        if (config->split_nodes || meshes.empty()) {
          meshes.emplace_back();
          const std::string node_name = node->mName.C_Str();
          names.push_back(node_name.empty() ? std::to_string(meshes.size() - 1) : node_name);
        }
        target = &meshes.back();
      }
      const int base = static_cast<int>(target->vertices_I.size());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D& p = mesh->mVertices[v];
        const Eigen::Vector4d p_file = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
        target->vertices_I.push_back(config->pose_IO * (R_IF_scaled * p_file.head<3>()));
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]),
                          base + static_cast<int>(face.mIndices[1]),
                          base + static_cast<int>(face.mIndices[2]));
        if (flip) std::swap(t[1], t[2]);
        target->triangles.push_back(t);
      }
      triangles_read += triangles;
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) Visit(node->mChildren[c], T, depth + 1);
  }
};

// assimp 5.2.5's PLY reader does not return on a malformed header (found by fuzzing: a header
// cut short, a mangled `element` line, `end_header` glued to other text). A PLY file's header
// is therefore checked line by line here first, against the grammar of the PLY format:
//   ply / format (ascii|binary_little_endian|binary_big_endian) 1.0 / comment ... / obj_info ...
//   element <name> <count> / property <type> <name> / property list <type> <type> <name>
//   end_header
// assimp picks its PLY reader by the extension, or for an unknown one by the "ply" signature,
// so both trigger the check.
void CheckPlyHeader(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(1 << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::string extension = std::filesystem::path(file).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".ply" && head.compare(0, 3, "ply") != 0) return;

  static const std::vector<std::string> kTypes = {
      "char",  "uchar",  "short", "ushort", "int",    "uint",   "float",   "double",
      "int8",  "uint8",  "int16", "uint16", "int32",  "uint32", "float32", "float64"};
  auto is_type = [](const std::string& t) {
    return std::find(kTypes.begin(), kTypes.end(), t) != kTypes.end();
  };
  auto is_count = [](const std::string& t) {
    return !t.empty() && t.size() <= 12 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  std::size_t pos = 0;
  int line_number = 0;
  bool has_element = false;
  while (true) {
    const std::size_t end = head.find('\n', pos);
    if (end == std::string::npos) {
      Fail(file, "PLY header without an end_header line in its first MiB");
    }
    std::string line = head.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream tokens(line);
    std::vector<std::string> t;
    for (std::string word; tokens >> word;) t.push_back(word);
    std::string excerpt;  // printable, control characters as \xNN
    for (char c : line.substr(0, 60)) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7f) {
        excerpt += c;
      } else {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "\\x%02x", u);
        excerpt += hex;
      }
    }
    const std::string where = "PLY header line " + std::to_string(line_number) + " '" + excerpt + "'";
    for (char c : line) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t') Fail(file, where + ": a control character");
    }
    bool ok = false;
    if (line_number == 1) {
      ok = t.size() == 1 && t[0] == "ply";
    } else if (t.empty()) {
      ok = false;
    } else if (t[0] == "format") {
      ok = line_number == 2 && t.size() == 3 &&
           (t[1] == "ascii" || t[1] == "binary_little_endian" || t[1] == "binary_big_endian");
    } else if (t[0] == "comment" || t[0] == "obj_info") {
      ok = true;
    } else if (t[0] == "element") {
      ok = t.size() == 3 && is_count(t[2]);
      has_element = true;
    } else if (t[0] == "property") {
      ok = has_element && ((t.size() == 3 && is_type(t[1])) ||
                           (t.size() == 5 && t[1] == "list" && is_type(t[2]) && is_type(t[3])));
    } else if (t[0] == "end_header") {
      if (t.size() != 1 || line_number < 3) Fail(file, where + ": malformed");
      return;
    }
    if (!ok) Fail(file, where + ": malformed (refused before assimp, which may not return on it)");
  }
}

}  // namespace

void MeshImportConfig::Validate(const std::string& path) const {
  if (file.empty()) throw std::invalid_argument(path + ".path: must be given");
  static const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) RequirePositive(path + ".scale" + kAxis[i], scale[i]);
  if (!pose_IO.matrix().allFinite()) throw std::invalid_argument(path + ".pose: must be finite");
  RequireNonNegative(path + ".min_triangle_area", min_triangle_area);
}

MeshImportResult ImportMesh(const MeshImportConfig& config, const std::string& name) {
  config.Validate(name);
  const std::string& file = config.file;
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) Fail(file, "no such file");
  if (!std::filesystem::is_regular_file(status)) Fail(file, "not a regular file");
  if (!std::ifstream(file, std::ios::binary).good()) Fail(file, "cannot be read");
  if (std::filesystem::file_size(file, error) == 0) Fail(file, "empty file");
  CheckPlyHeader(file);

  Assimp::Importer importer;
  // First the raw import, validated (out-of-range indices and the like are refused here), then
  // a check for non-finite coordinates before aiProcess_JoinIdenticalVertices, which merges
  // NaN vertices with their neighbours and would hide them.
  const aiScene* scene = importer.ReadFile(file, aiProcess_ValidateDataStructure);
  if (scene == nullptr) Fail(file, std::string("assimp cannot read it: ") + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    // A face with no index makes aiProcess_Triangulate abort on an assertion (assimp 5.2.5, a
    // PLY face line cut short); ValidateDataStructure lets it through.
    if (mesh->mNumFaces > 0 && mesh->mFaces == nullptr) Fail(file, "mesh without its faces");
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices == 0 || mesh->mFaces[f].mIndices == nullptr) {
        Fail(file, "face " + std::to_string(f) + " of mesh " + std::to_string(m) +
                       " has no vertex indices");
      }
    }
    if (mesh->mNumVertices > 0 && mesh->mVertices == nullptr) Fail(file, "mesh without vertices");
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        Fail(file, "non-finite vertex coordinate (" + FormatValue(p.x) + ", " + FormatValue(p.y) +
                       ", " + FormatValue(p.z) + ") at vertex " + std::to_string(v) + " of mesh " +
                       std::to_string(m));
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType);
  if (scene == nullptr) Fail(file, std::string("assimp post-processing failed: ") + importer.GetErrorString());
  if (scene->mRootNode == nullptr) Fail(file, "no node hierarchy");

  Collector collector;
  collector.scene = scene;
  collector.config = &config;
  collector.R_IF_scaled = R_IF(config.frame) * config.scale.asDiagonal();
  collector.Visit(scene->mRootNode, Eigen::Matrix4d::Identity(), 0);

  MeshImportResult result;
  result.triangles_read = collector.triangles_read;
  result.ignored_points = collector.points;
  result.ignored_lines = collector.lines;
  if (collector.triangles_read == 0) {
    if (collector.points + collector.lines > 0) {
      Fail(file, "only points and lines (" + std::to_string(collector.points) + " points, " +
                     std::to_string(collector.lines) + " lines), no triangles");
    }
    Fail(file, "no faces");
  }
  for (std::size_t k = 0; k < collector.meshes.size(); ++k) {
    TriangleMesh& mesh = collector.meshes[k];
    // Non-finite after the transform (coordinates near the float limit times the scale).
    for (Eigen::Vector3d& v : mesh.vertices_I) {
      if (!v.allFinite()) Fail(file, "vertex coordinates overflow after scaling");
    }
    result.dropped_degenerate += mesh.DropDegenerateTriangles(config.min_triangle_area);
    if (mesh.triangles.empty()) continue;
    WorldObject object;
    object.name = config.split_nodes ? name + "/" + collector.names[k] : name;
    object.kind = ObjectKind::kMesh;
    object.mesh = std::move(mesh);
    result.objects.push_back(std::move(object));
  }
  if (result.dropped_degenerate > 0) {
    spdlog::warn("{}: dropped {} degenerate triangles of {} (area < {} m^2 or repeated vertex)",
                 file, result.dropped_degenerate, result.triangles_read,
                 FormatValue(config.min_triangle_area));
  }
  if (result.objects.empty()) {
    Fail(file, "all " + std::to_string(result.triangles_read) + " triangles are degenerate");
  }
  return result;
}

}  // namespace hoverguard
