#pragma once
// Strict reading of YAML configuration files (worlds, missions), shared by world_loader.cc and
// src/mission/mission_loader.cc. Include it only from .cc files that link yaml-cpp themselves:
// yaml-cpp stays out of every public header of the project.
//
// Every reader refuses what is not exactly right and names the file, the line:column (1-based)
// and the field path with the offending value, by throwing a ReadError, which each loader turns
// into its own error type (WorldLoadError, MissionLoadError):
//   - a mapping's keys: no duplicates, no key that was not asked for (MapReader::Finish);
//   - numbers: no strings (quoted or !!str), no .nan / .inf, sign checks where asked;
//   - integers: decimal digits only ("010" is ten, "0x10" is refused);
//   - booleans: true/false (and yaml-cpp's other spellings), never a string;
//   - the text: malformed YAML, an empty text and several documents are refused without a crash
//     or a hang (ParseDocument; yaml-cpp 0.7's LoadAll never returns on some malformed input).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace hoverguard::strict_yaml {

// what(): "<file>:<line>:<column>: <message>", or "<file>: <message>" without a position.
class ReadError : public std::runtime_error {
 public:
  ReadError(const std::string& file, int line, int column, const std::string& field,
            const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based; 0 when the error has no position
  int column() const { return column_; }  // 1-based; 0 when the error has no position
  const std::string& field() const { return field_; }      // e.g. "objects[2].scale"; may be empty
  const std::string& message() const { return message_; }  // without the file and position

 private:
  std::string file_, field_, message_;
  int line_ = 0, column_ = 0;
};

// "a, b, c".
std::string JoinKnown(const std::vector<std::string>& names);

// How a node reads in a message: a scalar as written (printable, at most 60 characters; quoted
// when it was quoted), anything else by its kind ("null", "a sequence", "a mapping").
std::string Describe(const YAML::Node& node);

struct Context {
  std::string file;
  YAML::Node root;

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& field,
                         const std::string& message) const;
  // "<field> = <value>: <reason>" at the node.
  [[noreturn]] void FailValue(const YAML::Node& node, const std::string& field,
                              const std::string& reason) const;

  // The node a field path such as "objects[3].openings[1].at" names, or the deepest existing
  // node on the way: where a Validate() message points.
  YAML::Mark MarkOf(const std::string& path, const YAML::Mark& fallback) const;

  // Runs `body`; a std::invalid_argument from a Validate() or a builder (its message starts with
  // the field path) becomes a ReadError at that field.
  template <typename F>
  auto Checked(const YAML::Node& at, F&& body) const -> decltype(body()) {
    try {
      return body();
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const std::string field = LeadingFieldPath(message);
      Fail(MarkOf(field, at.Mark()), field, message);
    }
  }

  // The field path a Validate() message starts with: its leading run of [A-Za-z0-9_.[\]].
  static std::string LeadingFieldPath(const std::string& message);
};

// Checks a mapping's keys: no duplicates, and (at Finish) none that was not asked for.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string field);

  std::string Field(const std::string& key) const { return Prefix() + key; }
  const std::string& field() const { return field_; }
  const YAML::Node& node() const { return node_; }
  const Context& ctx() const { return ctx_; }
  bool Has(const std::string& key) const { return values_.count(key) != 0; }

  // The value of `key`, or nullopt when absent; either way `key` becomes known.
  std::optional<YAML::Node> Take(const std::string& key);

  // Fails on the first key that no Take() asked for.
  void Finish() const;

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
bool IsStringScalar(const YAML::Node& node);

// A finite number (not a string, not .nan or .inf).
double ToNumber(const Context& ctx, const YAML::Node& node, const std::string& field);

enum class Sign { kAny, kPositive, kNonNegative };

double CheckSign(const Context& ctx, const YAML::Node& node, const std::string& field, double value,
                 Sign sign);

double Number(MapReader& r, const std::string& key, double fallback, Sign sign = Sign::kAny);

// Decimal digits only, in [lo, hi].
long long ToInteger(const Context& ctx, const YAML::Node& node, const std::string& field,
                    long long lo, long long hi);
long long Integer(MapReader& r, const std::string& key, long long fallback, long long lo,
                  long long hi);

// An integer in [0, 2^64 - 1].
std::uint64_t Seed(const Context& ctx, const YAML::Node& node, const std::string& field);

bool Bool(MapReader& r, const std::string& key, bool fallback);

std::string String(const Context& ctx, const YAML::Node& node, const std::string& field);
std::string String(MapReader& r, const std::string& key, const std::string& fallback);

// One of `choices`.
std::string Choice(MapReader& r, const std::string& key, const std::string& fallback,
                   const std::vector<std::string>& choices);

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

// The items of a sequence (absent: none).
std::vector<YAML::Node> Sequence(MapReader& r, const std::string& key);

// A sequence of numbers of any length (absent: `fallback`), each checked for `sign`;
// `allow_empty` false refuses [].
std::vector<double> NumberList(MapReader& r, const std::string& key,
                               const std::vector<double>& fallback, Sign sign, bool allow_empty);

// ---- whole texts and files ----

// Counts the documents in `text` that hold anything, stopping at 3; *second_start is where the
// second begins.
int CountDocuments(const std::string& text, YAML::Mark* second_start);

// Parses `yaml` as exactly one document, sets ctx.root to it and returns it. Fails on malformed
// YAML, on a text holding nothing but comments (with `empty_message`) and on several documents.
YAML::Node ParseDocument(Context& ctx, const std::string& yaml, const std::string& empty_message);

// The whole of the file at `path`. Throws ReadError(path, 0, 0, "", reason) when it does not
// exist, is not a regular file, is larger than `max_bytes` ("more than a <kind> file's limit")
// or cannot be read.
std::string ReadFileText(const std::string& path, std::uintmax_t max_bytes, const std::string& kind);

}  // namespace hoverguard::strict_yaml
