#include "src/world/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "src/world/file_status.h"

namespace hoverguard::strict_yaml {

namespace fs = std::filesystem;

ReadError::ReadError(const std::string& file, int line, int column, const std::string& field,
                     const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column)
                                          : std::string()) +
                         ": " + message),
      file_(file),
      field_(field),
      message_(message),
      line_(line),
      column_(column) {}

std::string JoinKnown(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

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

// ---- Context ----

void Context::Fail(const YAML::Mark& mark, const std::string& field,
                   const std::string& message) const {
  const bool has_position = mark.line >= 0 && mark.pos >= 0;
  throw ReadError(file, has_position ? mark.line + 1 : 0, has_position ? mark.column + 1 : 0,
                  field, message);
}

void Context::FailValue(const YAML::Node& node, const std::string& field,
                        const std::string& reason) const {
  Fail(node.Mark(), field, field + " = " + Describe(node) + ": " + reason);
}

// (Node::reset, not operator=: yaml-cpp's assignment writes through to the referenced node.)
YAML::Mark Context::MarkOf(const std::string& path, const YAML::Mark& fallback) const {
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

std::string Context::LeadingFieldPath(const std::string& message) {
  const std::size_t end = message.find_first_not_of(
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_[].");
  return message.substr(0, end);
}

// ---- MapReader ----

MapReader::MapReader(const Context& ctx, const YAML::Node& node, std::string field)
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

std::optional<YAML::Node> MapReader::Take(const std::string& key) {
  known_.push_back(key);
  const auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

void MapReader::Finish() const {
  for (const auto& [key, mark] : keys_) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      ctx_.Fail(mark, Field(key),
                Field(key) + ": unknown key (known here: " + JoinKnown(known_) + ")");
    }
  }
}

// ---- scalars ----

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

double CheckSign(const Context& ctx, const YAML::Node& node, const std::string& field, double value,
                 Sign sign) {
  if (sign == Sign::kPositive && !(value > 0)) ctx.FailValue(node, field, "must be > 0");
  if (sign == Sign::kNonNegative && !(value >= 0)) ctx.FailValue(node, field, "must be >= 0");
  return value;
}

double Number(MapReader& r, const std::string& key, double fallback, Sign sign) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  return CheckSign(r.ctx(), *node, r.Field(key), ToNumber(r.ctx(), *node, r.Field(key)), sign);
}

long long ToInteger(const Context& ctx, const YAML::Node& node, const std::string& field,
                    long long lo, long long hi) {
  if (!node.IsScalar() || IsStringScalar(node)) ctx.FailValue(node, field, "expected an integer");
  // Decimal digits only (yaml-cpp would read "010" as octal 8 and "0x10" as 16).
  const std::string& text = node.Scalar();
  const std::size_t digits = text.size() > 0 && text[0] == '-' ? 1 : 0;
  if (text.size() == digits || text.size() > 18 ||
      text.find_first_not_of("0123456789", digits) != std::string::npos) {
    ctx.FailValue(node, field, "expected an integer");
  }
  const long long value = std::strtoll(text.c_str(), nullptr, 10);
  if (value < lo || value > hi) {
    ctx.FailValue(node, field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

long long Integer(MapReader& r, const std::string& key, long long fallback, long long lo,
                  long long hi) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  return ToInteger(r.ctx(), *node, r.Field(key), lo, hi);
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

std::vector<YAML::Node> Sequence(MapReader& r, const std::string& key) {
  const auto node = r.Take(key);
  if (!node) return {};
  if (!node->IsSequence()) r.ctx().FailValue(*node, r.Field(key), "expected a sequence");
  std::vector<YAML::Node> items;
  for (std::size_t i = 0; i < node->size(); ++i) items.push_back((*node)[i]);
  return items;
}

std::vector<double> NumberList(MapReader& r, const std::string& key,
                               const std::vector<double>& fallback, Sign sign, bool allow_empty) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  const std::string field = r.Field(key);
  if (!node->IsSequence() || (!allow_empty && node->size() == 0)) {
    r.ctx().FailValue(*node, field, allow_empty ? "expected a sequence of numbers"
                                                : "expected a non-empty sequence of numbers");
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node->size(); ++i) {
    const std::string element = field + "[" + std::to_string(i) + "]";
    const YAML::Node item = (*node)[i];
    values.push_back(CheckSign(r.ctx(), item, element, ToNumber(r.ctx(), item, element), sign));
  }
  return values;
}

// ---- texts and files ----

// yaml-cpp 0.7's LoadAll never returns on some malformed input (a leading ','): its parser keeps
// reporting empty documents without consuming anything. Each HandleNextDocument call terminates
// (YAML::Load makes the same call), so a bounded loop of them does too.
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

YAML::Node ParseDocument(Context& ctx, const std::string& yaml, const std::string& empty_message) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    ctx.Fail(e.mark, "", "malformed YAML: " + e.msg);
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
    ctx.Fail(YAML::Mark::null_mark(), "",
             blank ? empty_message : "malformed YAML: no document could be read from it");
  }
  YAML::Mark second;
  if (CountDocuments(yaml, &second) > 1) {
    ctx.Fail(second, "", "holds more than one YAML document, expected one");
  }
  ctx.root.reset(document);
  return document;
}

std::string ReadFileText(const std::string& path, std::uintmax_t max_bytes, const std::string& kind) {
  const std::string unreadable = UnreadableFileReason(path);
  if (!unreadable.empty()) throw ReadError(path, 0, 0, "", unreadable);
  std::error_code error;
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw ReadError(path, 0, 0, "", "cannot be read: " + error.message());
  if (bytes > max_bytes) {
    throw ReadError(path, 0, 0, "", std::to_string(bytes) + " bytes, more than a " + kind +
                                        " file's limit of " + std::to_string(max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(path, 0, 0, "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ReadError(path, 0, 0, "", "read error");
  return text.str();
}

}  // namespace hoverguard::strict_yaml
