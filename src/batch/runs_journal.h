#pragma once
// runs.jsonl: the append-only journal of a batch. One JSON object per line, each with an integer
// "index" (the run's sample index) and a string "law" (the avoidance law it flew: a batch with
// `batch.laws` flies every index once per law), written and fsynced as each run finishes, so a
// killed batch loses no finished run and `hoverguard batch --resume` redoes only the missing ones.
// A line is keyed by (index, law), and by its "cell" too when it has one (a sweep's line). Lines without "law" were written before laws existed, when
// every run flew the paper's law: they read as law "hua" (kLawOfLinesWithoutLaw), so older
// journals resume and merge as they are.
//
// Reading rules (RunsJournal with resume = true, and ReadJournal):
//   - every complete line (ending in '\n') that parses as a JSON object with an integer "index"
//     (and a string "law" or none) is kept, keyed by (index, law); a key seen again counts as a
//     duplicate (the first is kept);
//   - the last line is torn when it has no '\n' or is not such an object: the process was killed
//     while writing it (an empty last line, "...}\n\n", counts as torn too);
//   - any other bad line means the file is corrupt, not torn: std::runtime_error "path:line: ...".
// nlohmann-json stays in the .cc.

#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace hoverguard {

// The law of a journal line that has no "law" field (see above).
inline constexpr const char* kLawOfLinesWithoutLaw = "hua";

// What identifies a run of a batch: its index and the law it flew; in a sweep
// (src/batch/sweep_runner.h) also its grid cell, the line's integer "cell" >= 0 (a batch's
// lines have none: cell -1, so their order and keys are as before cells existed).
struct RunKey {
  long index = 0;
  std::string law;
  long cell = -1;
  bool operator<(const RunKey& o) const {
    return std::tie(cell, index, law) < std::tie(o.cell, o.index, o.law);
  }
  bool operator==(const RunKey& o) const {
    return index == o.index && law == o.law && cell == o.cell;
  }
};

struct JournalLoad {
  std::map<RunKey, std::string> lines;  // (index, law) -> its line (without the newline), for every complete, valid line
  bool torn_tail = false;             // the last line was incomplete (no '\n') or not valid JSON: it was cut off
  long duplicates = 0;                // keys found more than once (the first is kept)
};

class RunsJournal {
 public:
  // Opens `path` for appending (creating it, mode 0644). With resume = false the file must not
  // exist or be empty (else throws std::runtime_error naming it). With resume = true an existing
  // file is read first under the rules above, and a torn last line is truncated away (the file is
  // cut back to the end of the last good line) so that run is redone. Throws std::runtime_error
  // naming the path when it cannot be opened, read or truncated, and "path:line: ..." for a
  // corrupt line.
  RunsJournal(const std::string& path, bool resume);
  ~RunsJournal();
  RunsJournal(const RunsJournal&) = delete;
  RunsJournal& operator=(const RunsJournal&) = delete;

  // What was in the file when it was opened (empty with resume = false). Not updated by Append.
  const JournalLoad& loaded() const { return loaded_; }

  // Appends `line` + '\n' in one write, then fsyncs, so the line survives the process being
  // killed (or the machine losing power) once Append returns. Thread-safe. Throws
  // std::invalid_argument when `line` contains '\n' or is not a JSON object with an integer
  // "index" and a string "law" (it could not be read back), and OutputError (src/output/output_error.h) naming the path when the write or
  // fsync fails; the file is then cut back to its previous end, so it holds no partial line.
  void Append(const std::string& line);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  JournalLoad loaded_;
  std::mutex mutex_;
  int fd_ = -1;
  long long end_ = 0;  // [bytes] size of the file after the last complete line; guarded by mutex_
};

// Reads a journal without modifying it (for `hoverguard merge`): the rules above, but a torn tail
// is only reported (torn_tail = true), not truncated. Throws std::runtime_error naming the path
// when it does not exist or cannot be read, and "path:line: ..." for a corrupt line.
JournalLoad ReadJournal(const std::string& path);

}  // namespace hoverguard
