#include "src/world/mesh_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>

#include <assimp/BaseImporter.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <assimp/postprocess.h>
#include <assimp/importerdesc.h>
#include <assimp/scene.h>
#include <spdlog/spdlog.h>

#include "control/parameter_checks.h"
#include "src/world/file_status.h"
#include "src/world/isolated_run.h"
#include "src/world/mesh_header_check.h"
#include "src/world/world_limits.h"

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
  Eigen::AlignedBox3d file_bounds;  // vertices of the triangle meshes, file units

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
        file_bounds.extend(p_file.head<3>());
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

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool IsMeshExtension(const std::string& extension) {
  return std::find(kMeshExtensions.begin(), kMeshExtensions.end(), extension) != kMeshExtensions.end();
}

// Refuses a file whose extension is not one of kMeshExtensions, naming them.
void CheckMeshExtension(const std::string& file) {
  std::string extension = Lower(std::filesystem::path(file).extension().string());
  if (!extension.empty()) extension.erase(0, 1);  // the dot
  if (IsMeshExtension(extension)) return;
  std::string formats;
  for (const char* known : kMeshExtensions) formats += (formats.empty() ? "" : ", ") + std::string(known);
  Fail(file, (extension.empty() ? std::string("no file extension") : "extension '." + extension + "'") +
                 " is not a mesh format hoverguard reads (" + formats +
                 "; assimp's readers of the others crash on malformed files): convert it, e.g. with "
                 "`assimp export " + std::filesystem::path(file).filename().string() + " out.obj`");
}

// Unregisters (and deletes) every reader of `importer` that reads none of kMeshExtensions, so
// assimp's fallback to guessing a format by its signature cannot reach them.
void KeepOnlyMeshReaders(Assimp::Importer& importer) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const aiImporterDesc* info = importer.GetImporterInfo(i);
    std::istringstream extensions(info != nullptr && info->mFileExtensions != nullptr ? info->mFileExtensions : "");
    bool reads_mesh_format = false;
    for (std::string extension; extensions >> extension;) reads_mesh_format |= IsMeshExtension(Lower(extension));
    if (!reads_mesh_format) others.push_back(importer.GetImporter(i));
  }
  for (Assimp::BaseImporter* reader : others) {
    if (importer.UnregisterLoader(reader) == aiReturn_SUCCESS) delete reader;  // not deleted by assimp
  }
}

// assimp's warnings and errors, caught per thread: a Logger installed once as assimp's
// DefaultLogger (assimp's own DefaultLogger suppresses repeated lines and shares its buffers
// between threads, so it cannot count them).
thread_local std::vector<std::string>* t_assimp_messages = nullptr;

class CapturingLogger : public Assimp::Logger {
 public:
  CapturingLogger() : Assimp::Logger(Assimp::Logger::NORMAL) {}
  bool attachStream(Assimp::LogStream*, unsigned int) override { return false; }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 protected:
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnWarn(const char* message) override { Capture(message); }
  void OnError(const char* message) override { Capture(message); }

 private:
  static void Capture(const char* message) {
    if (t_assimp_messages != nullptr) t_assimp_messages->emplace_back(message);
  }
};

// Collects assimp's messages on this thread while it lives.
class AssimpMessages {
 public:
  AssimpMessages() {
    static std::once_flag once;
    std::call_once(once, [] { Assimp::DefaultLogger::set(new CapturingLogger); });
    t_assimp_messages = &messages_;
  }
  ~AssimpMessages() { t_assimp_messages = nullptr; }
  AssimpMessages(const AssimpMessages&) = delete;
  AssimpMessages& operator=(const AssimpMessages&) = delete;

  // "<message>" or "<message> (x<n>)", distinct messages in order of first appearance.
  std::vector<std::string> Summary() const {
    std::vector<std::pair<std::string, std::size_t>> counted;
    for (std::string m : messages_) {
      while (!m.empty() && (m.back() == '\n' || m.back() == '\r' || m.back() == ' ')) m.pop_back();
      auto it = std::find_if(counted.begin(), counted.end(), [&](const auto& e) { return e.first == m; });
      if (it == counted.end()) {
        counted.emplace_back(m, 1);
      } else {
        ++it->second;
      }
    }
    std::vector<std::string> out;
    for (const auto& [m, n] : counted) out.push_back(n == 1 ? m : m + " (x" + std::to_string(n) + ")");
    return out;
  }

 private:
  std::vector<std::string> messages_;
};

// The placed vertices against world_limits.h, before degenerate triangles are dropped (a scale
// of 1e-18 must read as such, not as "all triangles degenerate"). The whole file's extent is
// checked, not each node's.
void CheckPlacement(const MeshImportConfig& config, const Collector& collector) {
  using Cause = MeshPlacementError::Cause;
  const Eigen::AlignedBox3d& raw = collector.file_bounds;
  const double raw_reach = std::max(raw.min().cwiseAbs().maxCoeff(), raw.max().cwiseAbs().maxCoeff());
  const bool unit_scale = (config.scale.array() == 1.0).all();
  const std::string scaled = "; file coordinates up to " + FormatValue(raw_reach) + ", scale [" +
                             FormatValue(config.scale.x()) + ", " + FormatValue(config.scale.y()) +
                             ", " + FormatValue(config.scale.z()) + "]";
  Eigen::AlignedBox3d placed;
  for (const TriangleMesh& mesh : collector.meshes) {
    const LimitCheck check = CheckVertexLimits(mesh.vertices_I);
    if (!check.ok()) {
      Cause cause = Cause::kPose;
      if (!(raw_reach * config.scale.maxCoeff() <= kMaxCoordinate)) {
        cause = unit_scale || raw_reach > kMaxCoordinate ? Cause::kFileCoordinates : Cause::kScale;
      }
      throw MeshPlacementError(config.file + ": the mesh " + check.reason + scaled, cause);
    }
    placed.extend(mesh.Bounds());
  }
  const LimitCheck check = CheckExtentLimits(placed);
  if (!check.ok()) {
    throw MeshPlacementError(config.file + ": the mesh " + check.reason + scaled,
                             unit_scale ? Cause::kFileCoordinates : Cause::kScale);
  }
}

// assimp's reading of `file` with the readers of kMeshExtensions: the validated raw import, the
// checks that must come before post-processing, then post-processing. Throws MeshImportError.
const aiScene* ReadScene(Assimp::Importer& importer, const std::string& file,
                         const AssimpMessages& messages) {
  KeepOnlyMeshReaders(importer);
  // First the raw import, validated (out-of-range indices and the like are refused here), then
  // a check for non-finite coordinates before aiProcess_JoinIdenticalVertices, which merges
  // NaN vertices with their neighbours and would hide them.
  const aiScene* scene = importer.ReadFile(file, aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    std::string also;
    const std::string error = importer.GetErrorString();
    for (const std::string& m : messages.Summary()) {
      if (m != error) also += (also.empty() ? "" : "; ") + m;
    }
    Fail(file, "assimp cannot read it: " + error + (also.empty() ? "" : " (assimp's log: " + also + ")"));
  }
  // An index out of range is clamped by some readers (OFF): the faces would not be the file's.
  for (const std::string& m : messages.Summary()) {
    if (Lower(m).find("out of range") != std::string::npos) {
      Fail(file, "vertex index out of range (assimp: '" + m +
                     "'; assimp 5.2.5 clamps such indices, so the faces would not be the file's)");
    }
  }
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
  return scene;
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
  const std::string unreadable = UnreadableFileReason(file);
  if (!unreadable.empty()) Fail(file, unreadable);
  std::error_code error;
  const std::uintmax_t file_size = std::filesystem::file_size(file, error);
  if (error) Fail(file, "cannot be read: " + error.message());
  if (file_size == 0) Fail(file, "empty file");
  CheckMeshExtension(file);
  CheckMeshHeader(file, file_size);

  // assimp 5.2.5 crashes, loops or allocates without bound on some malformed files (found by
  // fuzzing, tests/fuzz/README.md): it reads the file first in a child process, and only a file
  // it reads there without dying is read here.
  // Its memory: 256 MiB and 64 bytes per byte of the file (a 38 MB OBJ of 977 202 triangles:
  // all of `hoverguard world` peaks at 925 MB, 24x; a 6.7 KB GLB claiming a 2 GB buffer made
  // assimp allocate 2.2 GB, found by fuzzing).
  IsolationLimits limits;
  limits.memory_bytes = std::min<std::uint64_t>((std::uint64_t{256} << 20) + 64 * file_size, limits.memory_bytes);
  // (Made here, before the fork: its one-time installation of assimp's logger must not be under
  // way in another thread when the child is made, or the child would wait for it forever.)
  AssimpMessages messages;
  std::string isolated;
  try {
    isolated = RunIsolated(
        [&file] {
          AssimpMessages child_messages;
          Assimp::Importer child_importer;
          ReadScene(child_importer, file, child_messages);
        },
        limits);
  } catch (const std::runtime_error& e) {  // fork or waitpid failed: the machine, not the file
    Fail(file, std::string("cannot read it in a child process: ") + e.what());
  }
  if (!isolated.empty()) Fail(file, "assimp " + isolated + " reading it: refused (a malformed file)");
  Assimp::Importer importer;
  const aiScene* scene = ReadScene(importer, file, messages);

  Collector collector;
  collector.scene = scene;
  collector.config = &config;
  collector.R_IF_scaled = R_IF(config.frame) * config.scale.asDiagonal();
  collector.Visit(scene->mRootNode, Eigen::Matrix4d::Identity(), 0);

  MeshImportResult result;
  result.file_bounds = collector.file_bounds;
  result.warnings = messages.Summary();
  for (const std::string& warning : result.warnings) {
    spdlog::warn("{}: assimp: {}", file, warning);
  }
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
  CheckPlacement(config, collector);
  for (std::size_t k = 0; k < collector.meshes.size(); ++k) {
    TriangleMesh& mesh = collector.meshes[k];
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
