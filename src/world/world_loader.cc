#include "src/world/world_loader.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <system_error>
#include <utility>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "control/parameter_checks.h"
#include "src/world/frames.h"
#include "src/world/generators.h"
#include "src/world/mesh_import.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxWorldFileBytes = 16u << 20;

const char* const kTypes[] = {"mesh",   "box",          "cylinder", "sphere",
                              "ground", "forest", "random_boxes", "corridor", "room"};

std::string JoinKnown(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

// How a node reads in a message: a scalar as written, anything else by its kind.
std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) {
    std::string text;  // printable, at most 60 characters
    for (char c : node.Scalar()) {
      if (text.size() >= 60) { text += "..."; break; }
      const unsigned char u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7f) text += c;
      else { char hex[8]; std::snprintf(hex, sizeof(hex), "\\x%02x", u); text += hex; }
    }
    return node.Tag() == "!" ? "\"" + text + "\"" : text;
  }
  if (node.IsSequence()) return "a sequence";
  return "a mapping";
}

struct Context {
  std::string file;
  YAML::Node root;

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& field,
                         const std::string& message) const {
    const bool has_position = mark.line >= 0 && mark.pos >= 0;
    throw WorldLoadError(file, has_position ? mark.line + 1 : 0,
                         has_position ? mark.column + 1 : 0, field, message);
  }
  // "<field> = <value>: <reason>" at the node.
  [[noreturn]] void FailValue(const YAML::Node& node, const std::string& field,
                              const std::string& reason) const {
    Fail(node.Mark(), field, field + " = " + Describe(node) + ": " + reason);
  }

  // The node a field path such as "objects[3].openings[1].at" names, or the deepest existing
  // node on the way: where a Validate() message points.
  // (Node::reset, not operator=: yaml-cpp's assignment writes through to the referenced node.)
  YAML::Mark MarkOf(const std::string& path, const YAML::Mark& fallback) const {
    YAML::Node node;
    node.reset(root);
    YAML::Mark mark = fallback;
    std::size_t i = 0;
    while (i < path.size()) {
      if (path[i] == '.') { ++i; continue; }
      if (path[i] == '[') {
        const std::size_t close = path.find(']', i);
        if (close == std::string::npos) break;
        const long index = std::strtol(path.c_str() + i + 1, nullptr, 10);
        if (!node.IsSequence() || index < 0 || static_cast<std::size_t>(index) >= node.size()) break;
        node.reset(node[static_cast<std::size_t>(index)]);
        mark = node.Mark();
        i = close + 1;
        continue;
      }
      std::size_t end = path.find_first_of(".[", i);
      if (end == std::string::npos) end = path.size();
      const std::string key = path.substr(i, end - i);
      if (!node.IsMap()) break;
      bool found = false;
      for (const auto& entry : node) {
        if (entry.first.IsScalar() && entry.first.Scalar() == key) {
          node.reset(entry.second);
          mark = node.Mark();
          found = true;
          break;
        }
      }
      if (!found) break;
      i = end;
    }
    return mark;
  }

  // Runs `body`; a std::invalid_argument from a Validate() or a builder (its message starts with
  // the field path) becomes a WorldLoadError at that field.
  template <typename F>
  auto Checked(const YAML::Node& at, F&& body) const -> decltype(body()) {
    try {
      return body();
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const std::size_t end = message.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_[].");
      const std::string field = message.substr(0, end);
      Fail(MarkOf(field, at.Mark()), field, message);
    }
  }
};

// Checks a mapping's keys: no duplicates, and (at Finish) none that was not asked for.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string field)
      : ctx_(ctx), node_(node), field_(std::move(field)) {
    if (!node.IsMap()) ctx_.FailValue(node, field_.empty() ? "(top level)" : field_, "expected a mapping");
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        ctx_.Fail(entry.first.Mark(), field_, Prefix() + "<key>: keys must be plain names");
      }
      const std::string key = entry.first.Scalar();
      if (values_.count(key)) {
        ctx_.Fail(entry.first.Mark(), Field(key), Field(key) + ": duplicate key");
      }
      values_.emplace(key, entry.second);
      keys_.emplace_back(key, entry.first.Mark());
    }
  }

  std::string Field(const std::string& key) const { return Prefix() + key; }
  const YAML::Node& node() const { return node_; }
  const Context& ctx() const { return ctx_; }

  // The value of `key`, or nullopt when absent; either way `key` becomes known.
  std::optional<YAML::Node> Take(const std::string& key) {
    known_.push_back(key);
    const auto it = values_.find(key);
    if (it == values_.end()) return std::nullopt;
    return it->second;
  }

  void Finish() const {
    for (const auto& [key, mark] : keys_) {
      if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        ctx_.Fail(mark, Field(key),
                  Field(key) + ": unknown key (known here: " + JoinKnown(known_) + ")");
      }
    }
  }

 private:
  std::string Prefix() const { return field_.empty() ? "" : field_ + "."; }

  const Context& ctx_;
  YAML::Node node_;
  std::string field_;
  std::map<std::string, YAML::Node> values_;
  std::vector<std::pair<std::string, YAML::Mark>> keys_;
  std::vector<std::string> known_;
};

// ---- scalar readers: each refuses a wrong type, and reports the node's position ----

// A scalar written as a string: quoted ("3", tag "!") or tagged !!str.
bool IsStringScalar(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

double ToNumber(const Context& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar() || IsStringScalar(node)) ctx.FailValue(node, field, "expected a number");
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    ctx.FailValue(node, field, "expected a number");
  }
  if (!std::isfinite(value)) ctx.FailValue(node, field, "must be a finite number");
  return value;
}

enum class Sign { kAny, kPositive, kNonNegative };

double CheckSign(const Context& ctx, const YAML::Node& node, const std::string& field, double value,
                 Sign sign) {
  if (sign == Sign::kPositive && !(value > 0)) ctx.FailValue(node, field, "must be > 0");
  if (sign == Sign::kNonNegative && !(value >= 0)) ctx.FailValue(node, field, "must be >= 0");
  return value;
}

double Number(MapReader& r, const std::string& key, double fallback, Sign sign = Sign::kAny) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  return CheckSign(r.ctx(), *node, r.Field(key), ToNumber(r.ctx(), *node, r.Field(key)), sign);
}

long long Integer(MapReader& r, const std::string& key, long long fallback, long long lo,
                  long long hi) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  const std::string field = r.Field(key);
  if (!node->IsScalar() || IsStringScalar(*node)) r.ctx().FailValue(*node, field, "expected an integer");
  // Decimal digits only (yaml-cpp would read "010" as octal 8 and "0x10" as 16).
  const std::string& text = node->Scalar();
  const std::size_t digits = text.size() > 0 && text[0] == '-' ? 1 : 0;
  if (text.size() == digits || text.size() > 18 ||
      text.find_first_not_of("0123456789", digits) != std::string::npos) {
    r.ctx().FailValue(*node, field, "expected an integer");
  }
  const long long value = std::strtoll(text.c_str(), nullptr, 10);
  if (value < lo || value > hi) {
    r.ctx().FailValue(*node, field,
                      "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

std::uint64_t Seed(const Context& ctx, const YAML::Node& node, const std::string& field) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  if (!node.IsScalar() || IsStringScalar(node) || text.empty() ||
      text.find_first_not_of("0123456789") != std::string::npos || text.size() > 20) {
    ctx.FailValue(node, field, "expected an integer in [0, 2^64 - 1]");
  }
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) ctx.FailValue(node, field, "expected an integer in [0, 2^64 - 1]");
  return value;
}

bool Bool(MapReader& r, const std::string& key, bool fallback) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  if (!node->IsScalar() || IsStringScalar(*node)) {
    r.ctx().FailValue(*node, r.Field(key), "expected true or false");
  }
  bool value = false;
  try {
    value = node->as<bool>();
  } catch (const YAML::Exception&) {
    r.ctx().FailValue(*node, r.Field(key), "expected true or false");
  }
  return value;
}

std::string String(const Context& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) ctx.FailValue(node, field, "expected a string");
  return node.Scalar();
}

std::string String(MapReader& r, const std::string& key, const std::string& fallback) {
  const auto node = r.Take(key);
  return node ? String(r.ctx(), *node, r.Field(key)) : fallback;
}

// One of `choices`.
std::string Choice(MapReader& r, const std::string& key, const std::string& fallback,
                   const std::vector<std::string>& choices) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  const std::string value = String(r.ctx(), *node, r.Field(key));
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    r.ctx().FailValue(*node, r.Field(key), "must be one of " + JoinKnown(choices));
  }
  return value;
}

// A sequence of exactly N numbers.
template <int N>
Eigen::Matrix<double, N, 1> ToVector(const Context& ctx, const YAML::Node& node,
                                     const std::string& field, Sign sign) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
    ctx.FailValue(node, field, "expected a sequence of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    const std::string element = field + "[" + std::to_string(i) + "]";
    const YAML::Node item = node[static_cast<std::size_t>(i)];
    v[i] = CheckSign(ctx, item, element, ToNumber(ctx, item, element), sign);
  }
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(MapReader& r, const std::string& key,
                                   const Eigen::Matrix<double, N, 1>& fallback,
                                   Sign sign = Sign::kAny) {
  const auto node = r.Take(key);
  return node ? ToVector<N>(r.ctx(), *node, r.Field(key), sign) : fallback;
}

// A number (used for every component) or a sequence of N numbers.
template <int N>
Eigen::Matrix<double, N, 1> NumberOrVector(MapReader& r, const std::string& key,
                                           const Eigen::Matrix<double, N, 1>& fallback, Sign sign) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  if (node->IsSequence()) return ToVector<N>(r.ctx(), *node, r.Field(key), sign);
  const double value = CheckSign(r.ctx(), *node, r.Field(key), ToNumber(r.ctx(), *node, r.Field(key)), sign);
  return Eigen::Matrix<double, N, 1>::Constant(value);
}

std::vector<YAML::Node> Sequence(MapReader& r, const std::string& key) {
  const auto node = r.Take(key);
  if (!node) return {};
  if (!node->IsSequence()) r.ctx().FailValue(*node, r.Field(key), "expected a sequence");
  std::vector<YAML::Node> items;
  for (std::size_t i = 0; i < node->size(); ++i) items.push_back((*node)[i]);
  return items;
}

Eigen::Isometry3d ReadPose(MapReader& r) {
  const Eigen::Vector3d position = Vector<3>(r, "position", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy_deg = Vector<3>(r, "rpy", Eigen::Vector3d::Zero());
  return PoseFromPositionRpyDegrees(position, rpy_deg);
}

Area ReadArea(MapReader& parent, const std::string& key) {
  Area area;
  const auto node = parent.Take(key);
  if (!node) return area;
  MapReader r(parent.ctx(), *node, parent.Field(key));
  area.min = Vector<2>(r, "min", area.min);
  area.max = Vector<2>(r, "max", area.max);
  r.Finish();
  return area;
}

KeepOut ReadKeepOut(MapReader& parent, const std::string& key) {
  KeepOut keep_out;
  const auto node = parent.Take(key);
  if (!node) return keep_out;
  MapReader r(parent.ctx(), *node, parent.Field(key));
  keep_out.center = Vector<2>(r, "center", keep_out.center);
  keep_out.radius = Number(r, "radius", keep_out.radius, Sign::kNonNegative);
  r.Finish();
  return keep_out;
}

void ReadOpening(MapReader& r, WallOpening& opening) {
  opening.at = Number(r, "at", opening.at);
  opening.width = Number(r, "width", opening.width, Sign::kPositive);
  opening.bottom = Number(r, "bottom", opening.bottom, Sign::kNonNegative);
  opening.height = Number(r, "height", opening.height, Sign::kPositive);
}

// Counts the documents in `text` that hold anything, stopping at 3. yaml-cpp 0.7's LoadAll never
// returns on some malformed input (a leading ','): its parser keeps reporting empty documents
// without consuming anything. Each HandleNextDocument call terminates (YAML::Load makes the
// same call), so a bounded loop of them does too.
int CountDocuments(const std::string& text, YAML::Mark* second_start) {
  struct Counter : YAML::EventHandler {
    int events = 0;
    YAML::Mark start;
    void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override { ++events; }
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override { ++events; }
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {
      ++events;
    }
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override { ++events; }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override { ++events; }
    void OnMapEnd() override {}
  };
  std::istringstream in(text);
  int documents = 0;
  try {
    YAML::Parser parser(in);
    for (int i = 0; i < 3; ++i) {
      Counter counter;
      if (!parser.HandleNextDocument(counter)) break;
      if (counter.events == 0) continue;
      if (++documents == 2) *second_start = counter.start;
    }
  } catch (const YAML::Exception&) {
    // A later document is malformed: it is still a second document.
    if (documents >= 1) ++documents;
  }
  return documents;
}

// ---- one item of `objects` ----

struct Loader {
  Context ctx;
  std::string base_dir;
  std::uint64_t world_seed = 0;
  WorldModel* world = nullptr;
  WorldLoadReport* report = nullptr;

  std::uint64_t GeneratorSeed(MapReader& r, std::size_t index) {
    const auto node = r.Take("seed");
    return node ? Seed(ctx, *node, r.Field("seed")) : DeriveSeed(world_seed, index);
  }

  void Add(std::vector<WorldObject> objects, WorldLoadReport::Entry& entry) {
    entry.objects = objects.size();
    for (WorldObject& object : objects) {
      entry.triangles += object.mesh.triangles.size();
      object.id = static_cast<int>(world->objects.size());
      world->objects.push_back(std::move(object));
    }
  }

  void ReadObject(const YAML::Node& node, std::size_t index) {
    const std::string field = "objects[" + std::to_string(index) + "]";
    MapReader r(ctx, node, field);
    const auto type_node = r.Take("type");
    const std::vector<std::string> types(std::begin(kTypes), std::end(kTypes));
    if (!type_node) {
      ctx.Fail(node.Mark(), field + ".type", field + ".type: missing (one of " + JoinKnown(types) + ")");
    }
    const std::string type = String(ctx, *type_node, field + ".type");
    if (std::find(types.begin(), types.end(), type) == types.end()) {
      ctx.FailValue(*type_node, field + ".type", "unknown type (one of " + JoinKnown(types) + ")");
    }
    const std::string name = String(r, "name", type + "_" + std::to_string(index));

    WorldLoadReport::Entry entry;
    entry.field = field;
    entry.type = type;
    entry.name = name;
    std::vector<WorldObject> objects;

    if (type == "mesh") {
      const auto path_node = r.Take("path");
      if (!path_node) ctx.Fail(node.Mark(), field + ".path", field + ".path: missing (the mesh file)");
      const std::string path = String(ctx, *path_node, field + ".path");
      if (path.empty()) ctx.FailValue(*path_node, field + ".path", "must not be empty");
      MeshImportConfig config;
      const fs::path file(path);
      config.file = (file.is_absolute() ? file : fs::path(base_dir) / file).lexically_normal().string();
      config.scale = NumberOrVector<3>(r, "scale", config.scale, Sign::kPositive);
      config.frame = *ParseMeshFrame(Choice(r, "frame", "ned", {"ned", "enu", "flu", "y_up"}));
      config.pose_IO = ReadPose(r);
      config.split_nodes = Choice(r, "split", "file", {"file", "node"}) == "node";
      config.min_triangle_area =
          Number(r, "min_triangle_area", config.min_triangle_area, Sign::kNonNegative);
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      MeshImportResult result;
      try {
        result = ImportMesh(config, name);
      } catch (const MeshImportError& e) {
        std::string reason = e.what();  // "<resolved file>: <why>"
        if (reason.rfind(path + ": ", 0) == 0) reason = reason.substr(path.size() + 2);
        ctx.Fail(path_node->Mark(), field + ".path", field + ".path = " + path + ": " + reason);
      }
      entry.mesh_file = config.file;
      entry.dropped_degenerate = result.dropped_degenerate;
      report->dropped_degenerate_triangles += result.dropped_degenerate;
      objects = std::move(result.objects);
    } else if (type == "box") {
      const Eigen::Vector3d size = Vector<3>(r, "size", Eigen::Vector3d::Ones(), Sign::kPositive);
      const Eigen::Isometry3d pose = ReadPose(r);
      r.Finish();
      objects.push_back(ctx.Checked(node, [&] { return MakeBox(name, pose, size); }));
    } else if (type == "cylinder") {
      const double radius = Number(r, "radius", 0.5, Sign::kPositive);
      const double length = Number(r, "length", 1.0, Sign::kPositive);
      const int segments = static_cast<int>(Integer(r, "segments", 32, 3, 1024));
      const Eigen::Isometry3d pose = ReadPose(r);
      r.Finish();
      objects.push_back(
          ctx.Checked(node, [&] { return MakeCylinder(name, pose, radius, length, segments); }));
    } else if (type == "sphere") {
      const double radius = Number(r, "radius", 0.5, Sign::kPositive);
      const int subdivisions = static_cast<int>(Integer(r, "subdivisions", 3, 0, 7));
      const Eigen::Vector3d center = Vector<3>(r, "position", Eigen::Vector3d::Zero());
      r.Finish();
      objects.push_back(
          ctx.Checked(node, [&] { return MakeSphere(name, center, radius, subdivisions); }));
    } else if (type == "ground") {
      const double z = Number(r, "z", 0.0);
      const double side = Number(r, "size", 200.0, Sign::kPositive);
      const Eigen::Vector2d center = Vector<2>(r, "center", Eigen::Vector2d::Zero());
      r.Finish();
      WorldObject ground = ctx.Checked(node, [&] { return MakeGroundPlane(name, z, side); });
      for (Eigen::Vector3d& v : ground.mesh.vertices_I) v.head<2>() += center;
      ground.pose_IO.translation().head<2>() += center;
      objects.push_back(std::move(ground));
    } else if (type == "forest") {
      const std::uint64_t seed = GeneratorSeed(r, index);
      PoissonForestConfig config;
      config.density = Number(r, "density", config.density, Sign::kNonNegative);
      const Eigen::Vector2d radius = NumberOrVector<2>(
          r, "radius", Eigen::Vector2d(config.radius_min, config.radius_max), Sign::kPositive);
      config.radius_min = radius[0];
      config.radius_max = radius[1];
      config.height = Number(r, "height", config.height, Sign::kPositive);
      config.area = ReadArea(r, "area");
      config.keep_out = ReadKeepOut(r, "keep_out");
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.segments = static_cast<int>(Integer(r, "segments", config.segments, 3, 256));
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      std::mt19937_64 rng(seed);
      objects = GeneratePoissonForest(config, name, rng);
      entry.seed = seed;
    } else if (type == "random_boxes") {
      const std::uint64_t seed = GeneratorSeed(r, index);
      RandomBoxesConfig config;
      config.count = static_cast<int>(Integer(r, "count", config.count, 0, 100000));
      config.size_min = Vector<3>(r, "size_min", config.size_min, Sign::kPositive);
      config.size_max = Vector<3>(r, "size_max", config.size_max, Sign::kPositive);
      config.yaw_deg = NumberOrVector<2>(r, "yaw", config.yaw_deg, Sign::kAny);
      config.area = ReadArea(r, "area");
      config.keep_out = ReadKeepOut(r, "keep_out");
      config.ground_z = Number(r, "ground_z", config.ground_z);
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      std::mt19937_64 rng(seed);
      // Only a keep-out that leaves no room throws here; its message names the field.
      objects = ctx.Checked(node, [&] {
        try {
          return GenerateRandomBoxes(config, name, rng);
        } catch (const std::invalid_argument& e) {  // "<name>.keep_out.radius = ...": re-path it
          const std::string message = e.what();
          throw std::invalid_argument(field + message.substr(name.size()));
        }
      });
      entry.seed = seed;
    } else if (type == "corridor") {
      CorridorConfig config;
      config.start = Vector<2>(r, "start", config.start);
      config.heading_deg = Number(r, "heading", config.heading_deg);
      const auto legs = r.Take("legs");
      if (legs) {
        config.legs.clear();
        if (!legs->IsSequence() || legs->size() == 0) {
          ctx.FailValue(*legs, r.Field("legs"), "expected a sequence of leg lengths [m]");
        }
        for (std::size_t k = 0; k < legs->size(); ++k) {
          const std::string element = r.Field("legs") + "[" + std::to_string(k) + "]";
          config.legs.push_back(
              CheckSign(ctx, (*legs)[k], element, ToNumber(ctx, (*legs)[k], element), Sign::kPositive));
        }
      }
      const auto turns = r.Take("turns");
      config.turns.assign(config.legs.size() - 1, Turn::kRight);
      if (turns) {
        config.turns.clear();
        if (!turns->IsSequence()) ctx.FailValue(*turns, r.Field("turns"), "expected a sequence of left/right");
        for (std::size_t k = 0; k < turns->size(); ++k) {
          const std::string element = r.Field("turns") + "[" + std::to_string(k) + "]";
          const std::string turn = String(ctx, (*turns)[k], element);
          if (turn != "left" && turn != "right") ctx.FailValue((*turns)[k], element, "must be left or right");
          config.turns.push_back(turn == "left" ? Turn::kLeft : Turn::kRight);
        }
      }
      config.width = Number(r, "width", config.width, Sign::kPositive);
      config.height = Number(r, "height", config.height, Sign::kPositive);
      config.wall_thickness = Number(r, "wall_thickness", config.wall_thickness, Sign::kPositive);
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.floor = Bool(r, "floor", config.floor);
      config.ceiling = Bool(r, "ceiling", config.ceiling);
      const std::vector<YAML::Node> openings = Sequence(r, "openings");
      for (std::size_t i = 0; i < openings.size(); ++i) {
        MapReader o(ctx, openings[i], r.Field("openings") + "[" + std::to_string(i) + "]");
        CorridorOpening opening;
        opening.leg = static_cast<int>(Integer(o, "leg", 0, 0, 99));
        opening.side = Choice(o, "side", "left", {"left", "right"}) == "left" ? Side::kLeft : Side::kRight;
        ReadOpening(o, opening);
        o.Finish();
        config.openings.push_back(opening);
      }
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      objects = GenerateCorridor(config, name);
    } else if (type == "room") {
      RoomConfig config;
      config.center = Vector<2>(r, "center", config.center);
      config.yaw_deg = Number(r, "yaw", config.yaw_deg);
      config.size = Vector<3>(r, "size", config.size, Sign::kPositive);
      config.wall_thickness = Number(r, "wall_thickness", config.wall_thickness, Sign::kPositive);
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.floor = Bool(r, "floor", config.floor);
      config.ceiling = Bool(r, "ceiling", config.ceiling);
      const std::vector<YAML::Node> openings = Sequence(r, "openings");
      for (std::size_t i = 0; i < openings.size(); ++i) {
        MapReader o(ctx, openings[i], r.Field("openings") + "[" + std::to_string(i) + "]");
        RoomOpening opening;
        const std::string wall = Choice(o, "wall", "north", {"north", "south", "east", "west"});
        opening.wall = wall == "north"   ? RoomWall::kNorth
                       : wall == "south" ? RoomWall::kSouth
                       : wall == "east"  ? RoomWall::kEast
                                         : RoomWall::kWest;
        ReadOpening(o, opening);
        o.Finish();
        config.openings.push_back(opening);
      }
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      objects = GenerateRoom(config, name);
    }
    Add(std::move(objects), entry);
    report->entries.push_back(std::move(entry));
  }
};

}  // namespace

WorldLoadError::WorldLoadError(const std::string& file, int line, int column,
                               const std::string& field, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column)
                                          : std::string()) +
                         ": " + message),
      file_(file),
      field_(field),
      line_(line),
      column_(column) {}

WorldModel LoadWorldFromString(const std::string& yaml, const std::string& source,
                               const std::string& base_dir, WorldLoadReport* report) {
  const auto start = std::chrono::steady_clock::now();
  WorldLoadReport local_report;
  WorldLoadReport& out = report != nullptr ? *report : local_report;
  out = WorldLoadReport();

  Loader loader;
  loader.ctx.file = source;
  loader.base_dir = base_dir;
  YAML::Node document;
  try {
    document = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    loader.ctx.Fail(e.mark, "", "malformed YAML: " + e.msg);
  }
  if (document.IsNull()) {
    // yaml-cpp also returns null, silently, for some malformed text (a leading ',').
    const bool blank = [&] {
      std::istringstream lines(yaml);
      for (std::string line; std::getline(lines, line);) {
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first != std::string::npos && line[first] != '#') return false;
      }
      return true;
    }();
    loader.ctx.Fail(YAML::Mark::null_mark(), "",
                    blank ? "empty world file: expected a mapping with `objects` (write {} for "
                            "an empty world)"
                          : "malformed YAML: no document could be read from it");
  }
  YAML::Mark second;
  if (CountDocuments(yaml, &second) > 1) {
    loader.ctx.Fail(second, "", "holds more than one YAML document, expected one");
  }
  loader.ctx.root.reset(document);
  const YAML::Node& root = document;

  MapReader top(loader.ctx, root, "");
  WorldModel world;
  world.source = source;
  out.name = String(top, "name", fs::path(source).stem().string());
  const auto seed = top.Take("seed");
  loader.world_seed = seed ? Seed(loader.ctx, *seed, "seed") : 0;
  out.seed = loader.world_seed;
  const std::vector<YAML::Node> objects = Sequence(top, "objects");
  top.Finish();

  loader.world = &world;
  loader.report = &out;
  for (std::size_t i = 0; i < objects.size(); ++i) loader.ReadObject(objects[i], i);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return world;
}

WorldModel LoadWorld(const std::string& path, WorldLoadReport& report) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw WorldLoadError(path, 0, 0, "", "no such file");
  if (!fs::is_regular_file(status)) throw WorldLoadError(path, 0, 0, "", "not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw WorldLoadError(path, 0, 0, "", "cannot be read: " + error.message());
  if (bytes > kMaxWorldFileBytes) {
    throw WorldLoadError(path, 0, 0, "", std::to_string(bytes) + " bytes, more than a world file's limit of " +
                                             std::to_string(kMaxWorldFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldLoadError(path, 0, 0, "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw WorldLoadError(path, 0, 0, "", "read error");
  const fs::path base = fs::path(path).parent_path();
  return LoadWorldFromString(text.str(), path, base.empty() ? "." : base.string(), &report);
}

WorldModel LoadWorld(const std::string& path) {
  WorldLoadReport report;
  return LoadWorld(path, report);
}

}  // namespace hoverguard
