#include "src/batch/runs_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/output/output_error.h"

namespace hoverguard {
namespace {

[[noreturn]] void ThrowSystemError(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(error));
}

// The key of a journal line, or false when the line is not a JSON object with an integer "index"
// that fits in a long and, when it has one, a string "law". *why says what is wrong.
bool ParseKey(const std::string& line, RunKey* key, std::string* why) {
  long* index = &key->index;
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) {
    *why = "not valid JSON";
    return false;
  }
  if (!json.is_object()) {
    *why = "not a JSON object";
    return false;
  }
  const auto it = json.find("index");
  if (it == json.end() || !it->is_number_integer()) {
    *why = "no integer \"index\"";
    return false;
  }
  if (it->is_number_unsigned()) {
    const auto value = it->get<std::uint64_t>();
    if (value > static_cast<std::uint64_t>(LONG_MAX)) {
      *why = "\"index\" out of range";
      return false;
    }
    *index = static_cast<long>(value);
  } else {
    const auto value = it->get<std::int64_t>();
    if (value < LONG_MIN || value > LONG_MAX) {
      *why = "\"index\" out of range";
      return false;
    }
    *index = static_cast<long>(value);
  }
  const auto law = json.find("law");
  if (law == json.end()) {
    key->law = kLawOfLinesWithoutLaw;
  } else if (!law->is_string() || law->get<std::string>().empty()) {
    *why = "\"law\" is not a law's name";
    return false;
  } else {
    key->law = law->get<std::string>();
  }
  const auto cell = json.find("cell");  // a sweep's line (RunKey::cell)
  if (cell == json.end()) {
    key->cell = -1;
  } else if (!cell->is_number_integer() || cell->get<std::int64_t>() < 0 ||
             cell->get<std::int64_t>() > LONG_MAX) {
    *why = "\"cell\" is not an integer >= 0";
    return false;
  } else {
    key->cell = static_cast<long>(cell->get<std::int64_t>());
  }
  return true;
}

// Reads the whole file behind fd (from offset 0).
std::string ReadAll(int fd, const std::string& path) {
  std::string content;
  char buffer[1 << 16];
  off_t offset = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowSystemError(path, "cannot read", errno);
    }
    if (n == 0) break;
    content.append(buffer, static_cast<std::size_t>(n));
    offset += n;
  }
  return content;
}

// Applies the journal rules to `content`; *good_end is the size of the prefix made of good lines
// (where a torn tail begins, or content.size()).
JournalLoad ParseJournal(const std::string& content, const std::string& path,
                         std::size_t* good_end) {
  JournalLoad load;
  std::size_t begin = 0;
  long line_number = 0;
  *good_end = 0;
  while (begin < content.size()) {
    ++line_number;
    const std::size_t newline = content.find('\n', begin);
    const bool complete = newline != std::string::npos;
    const std::size_t end = complete ? newline : content.size();
    const bool last = !complete || end + 1 == content.size();
    const std::string line = content.substr(begin, end - begin);
    RunKey key;
    std::string why = "incomplete line (no newline)";
    if (!complete || !ParseKey(line, &key, &why)) {
      if (last) {
        load.torn_tail = true;
        return load;
      }
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + why +
                               " (a bad line before the last one: the journal is corrupt)");
    }
    if (!load.lines.emplace(key, line).second) ++load.duplicates;
    begin = end + 1;
    *good_end = begin;
  }
  return load;
}

}  // namespace

RunsJournal::RunsJournal(const std::string& path, bool resume) : path_(path) {
  const int flags = O_CREAT | O_APPEND | O_CLOEXEC | (resume ? O_RDWR : O_WRONLY);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) ThrowSystemError(path, "cannot open the runs journal", errno);
  try {
    if (!resume) {
      struct stat info {};
      if (::fstat(fd_, &info) != 0) ThrowSystemError(path, "cannot stat", errno);
      if (info.st_size > 0) {
        throw std::runtime_error(path + ": the runs journal exists and is not empty (" +
                                 std::to_string(info.st_size) +
                                 " bytes); resume it or choose another output directory");
      }
      return;
    }
    const std::string content = ReadAll(fd_, path);
    std::size_t good_end = 0;
    loaded_ = ParseJournal(content, path, &good_end);
    end_ = static_cast<long long>(good_end);
    if (good_end < content.size()) {
      if (::ftruncate(fd_, static_cast<off_t>(good_end)) != 0) {
        ThrowSystemError(path, "cannot truncate the torn last line", errno);
      }
      if (::fsync(fd_) != 0) ThrowSystemError(path, "cannot fsync", errno);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

RunsJournal::~RunsJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RunsJournal::Append(const std::string& line) {
  if (line.find('\n') != std::string::npos) {
    throw std::invalid_argument("RunsJournal::Append(" + path_ +
                                "): the line contains a newline: " + line.substr(0, 200));
  }
  RunKey key;
  std::string why;
  if (!ParseKey(line, &key, &why)) {
    throw std::invalid_argument("RunsJournal::Append(" + path_ + "): " + why + ": " +
                                line.substr(0, 200));
  }
  const std::string record = line + '\n';

  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t written = 0;
  int error = 0;
  while (written < record.size()) {
    const ssize_t n = ::write(fd_, record.data() + written, record.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd_) != 0) error = errno;
  if (error != 0) {
    // Cut back a partial line, which would otherwise glue onto the next one and corrupt the file.
    if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0) { /* the next load reports it torn */ }
    throw OutputError(path_ + ": cannot append to the runs journal: " + std::strerror(error));
  }
  end_ += static_cast<long long>(record.size());
}

JournalLoad ReadJournal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowSystemError(path, "cannot open the runs journal", errno);
  std::string content;
  try {
    content = ReadAll(fd, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  std::size_t good_end = 0;
  return ParseJournal(content, path, &good_end);
}

}  // namespace hoverguard
