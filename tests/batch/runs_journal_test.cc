#include "src/batch/runs_journal.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

std::string Line(long index, const std::string& outcome = "ok") {
  return "{\"index\":" + std::to_string(index) + ",\"outcome\":\"" + outcome + "\"}";
}

// A line without "law" is a run of the paper's law (journals written before laws existed).
RunKey Key(long index, const std::string& law = kLawOfLinesWithoutLaw) { return {index, law}; }

// what() of the runtime_error `f` throws, or "(no error)".
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunsJournal, AppendedLinesReloadByIndex) {
  const testing::ScratchDir scratch("journal_round_trip");
  const std::string path = scratch.Path("runs.jsonl");
  {
    RunsJournal journal(path, /*resume=*/false);
    EXPECT_EQ(journal.path(), path);
    EXPECT_TRUE(journal.loaded().lines.empty());
    journal.Append(Line(2));
    journal.Append(Line(0, "collision"));
    journal.Append("{\"outcome\":\"ok\",\"index\":1,\"nested\":{\"index\":99}}");
  }
  EXPECT_EQ(ReadFile(path), Line(2) + "\n" + Line(0, "collision") + "\n" +
                                "{\"outcome\":\"ok\",\"index\":1,\"nested\":{\"index\":99}}\n");
  const JournalLoad load = ReadJournal(path);
  EXPECT_FALSE(load.torn_tail);
  EXPECT_EQ(load.duplicates, 0);
  ASSERT_EQ(load.lines.size(), 3u);
  EXPECT_EQ(load.lines.at(Key(0)), Line(0, "collision"));
  EXPECT_EQ(load.lines.at(Key(1)), "{\"outcome\":\"ok\",\"index\":1,\"nested\":{\"index\":99}}");
  EXPECT_EQ(load.lines.at(Key(2)), Line(2));

  // Resuming sees the same and appends after them.
  {
    RunsJournal journal(path, /*resume=*/true);
    EXPECT_FALSE(journal.loaded().torn_tail);
    EXPECT_EQ(journal.loaded().lines, load.lines);
    journal.Append(Line(3));
  }
  EXPECT_EQ(ReadJournal(path).lines.size(), 4u);
}

TEST(RunsJournal, ResumeCutsATornLastLineAndKeepsTheGoodOnes) {
  const testing::ScratchDir scratch("journal_torn");
  const std::string path = scratch.Path("runs.jsonl");
  const std::string good = Line(0) + "\n" + Line(1) + "\n";
  WriteFile(path, good + "{\"index\":2,\"outc");  // killed mid-write

  // ReadJournal reports the torn tail and leaves the file alone.
  const JournalLoad read = ReadJournal(path);
  EXPECT_TRUE(read.torn_tail);
  EXPECT_EQ(read.lines.size(), 2u);
  EXPECT_EQ(ReadFile(path), good + "{\"index\":2,\"outc");

  {
    RunsJournal journal(path, /*resume=*/true);
    EXPECT_TRUE(journal.loaded().torn_tail);
    ASSERT_EQ(journal.loaded().lines.size(), 2u);
    EXPECT_EQ(journal.loaded().lines.at(Key(0)), Line(0));
    EXPECT_EQ(journal.loaded().lines.at(Key(1)), Line(1));
    EXPECT_EQ(ReadFile(path), good);  // cut back to the end of the last good line
    journal.Append(Line(2, "redone"));
  }
  EXPECT_EQ(ReadFile(path), good + Line(2, "redone") + "\n");
  const JournalLoad after = ReadJournal(path);
  EXPECT_FALSE(after.torn_tail);
  EXPECT_EQ(after.lines.at(Key(2)), Line(2, "redone"));
}

TEST(RunsJournal, ALastLineWithoutNewlineIsTornEvenIfItParses) {
  const testing::ScratchDir scratch("journal_no_newline");
  const std::string path = scratch.Path("runs.jsonl");
  WriteFile(path, Line(0) + "\n" + Line(1));
  {
    RunsJournal journal(path, /*resume=*/true);
    EXPECT_TRUE(journal.loaded().torn_tail);
    EXPECT_EQ(journal.loaded().lines.count(Key(1)), 0u);
  }
  EXPECT_EQ(ReadFile(path), Line(0) + "\n");
}

TEST(RunsJournal, ACompleteButInvalidLastLineIsTorn) {
  const testing::ScratchDir scratch("journal_bad_last");
  const std::string path = scratch.Path("runs.jsonl");
  WriteFile(path, Line(0) + "\n{\"index\":1,\"x\":\x01}\n");
  {
    RunsJournal journal(path, /*resume=*/true);
    EXPECT_TRUE(journal.loaded().torn_tail);
    EXPECT_EQ(journal.loaded().lines.size(), 1u);
  }
  EXPECT_EQ(ReadFile(path), Line(0) + "\n");
}

TEST(RunsJournal, ABadLineBeforeTheLastIsCorruptionNamingPathAndLine) {
  const testing::ScratchDir scratch("journal_corrupt");
  const std::string path = scratch.Path("runs.jsonl");
  const std::string content = Line(0) + "\n" + "{\"index\":1,\"outc\n" + Line(2) + "\n";
  WriteFile(path, content);
  const std::string resume_error = ErrorOf([&] { RunsJournal journal(path, true); });
  EXPECT_NE(resume_error.find(path + ":2:"), std::string::npos) << resume_error;
  const std::string read_error = ErrorOf([&] { ReadJournal(path); });
  EXPECT_NE(read_error.find(path + ":2:"), std::string::npos) << read_error;
  EXPECT_EQ(ReadFile(path), content);  // nothing truncated

  // Lines that are JSON but not journal entries are bad too.
  for (const char* bad : {"[1,2]", "{\"index\":\"3\"}", "{\"index\":1.5}", "{\"run\":3}", ""}) {
    WriteFile(path, Line(0) + "\n" + bad + "\n" + Line(2) + "\n");
    const std::string error = ErrorOf([&] { ReadJournal(path); });
    EXPECT_NE(error.find(path + ":2:"), std::string::npos) << bad << ": " << error;
  }
}

TEST(RunsJournal, DuplicateIndicesKeepTheFirstAndAreCounted) {
  const testing::ScratchDir scratch("journal_duplicates");
  const std::string path = scratch.Path("runs.jsonl");
  WriteFile(path, Line(0, "first") + "\n" + Line(1) + "\n" + Line(0, "second") + "\n" +
                      Line(0, "third") + "\n");
  const JournalLoad load = ReadJournal(path);
  EXPECT_EQ(load.duplicates, 2);
  EXPECT_EQ(load.lines.size(), 2u);
  EXPECT_EQ(load.lines.at(Key(0)), Line(0, "first"));
}

// A paired batch writes one line per (index, law): the same index under two laws is two runs, not
// a duplicate; a line without "law" (an older journal) is the paper's law's; a "law" that is not
// a name is a bad line.
TEST(RunsJournal, LinesAreKeyedByIndexAndLaw) {
  const testing::ScratchDir scratch("journal_laws");
  const std::string path = scratch.Path("runs.jsonl");
  const std::string a = "{\"index\":3,\"law\":\"px4_cp\"}", b = "{\"index\":3,\"law\":\"cbf\"}";
  const std::string legacy = Line(3), hua = "{\"index\":3,\"law\":\"hua\",\"x\":2}";
  {
    RunsJournal journal(path, /*resume=*/false);
    journal.Append(a);
    journal.Append(b);
    journal.Append(legacy);
    journal.Append(hua);  // the same run as the legacy line: a duplicate
    EXPECT_THROW(journal.Append("{\"index\":4,\"law\":7}"), std::invalid_argument);
    EXPECT_THROW(journal.Append("{\"index\":4,\"law\":\"\"}"), std::invalid_argument);
  }
  const JournalLoad load = ReadJournal(path);
  ASSERT_EQ(load.lines.size(), 3u);
  EXPECT_EQ(load.duplicates, 1);
  EXPECT_EQ(load.lines.at(Key(3, "px4_cp")), a);
  EXPECT_EQ(load.lines.at(Key(3, "cbf")), b);
  EXPECT_EQ(load.lines.at(Key(3, "hua")), legacy);
  WriteFile(path, a + "\n{\"index\":4,\"law\":null}\n" + b + "\n");
  const std::string error = ErrorOf([&] { ReadJournal(path); });
  EXPECT_NE(error.find(path + ":2: \"law\" is not a law's name"), std::string::npos) << error;
}

TEST(RunsJournal, WithoutResumeANonEmptyFileIsRefused) {
  const testing::ScratchDir scratch("journal_exists");
  const std::string path = scratch.Path("runs.jsonl");
  WriteFile(path, Line(0) + "\n");
  const std::string error = ErrorOf([&] { RunsJournal journal(path, /*resume=*/false); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(ReadFile(path), Line(0) + "\n");  // untouched

  WriteFile(path, "");  // an empty file is fine
  { RunsJournal journal(path, /*resume=*/false); journal.Append(Line(5)); }
  EXPECT_EQ(ReadFile(path), Line(5) + "\n");
}

TEST(RunsJournal, ResumeWithoutAFileStartsEmpty) {
  const testing::ScratchDir scratch("journal_resume_new");
  const std::string path = scratch.Path("runs.jsonl");
  {
    RunsJournal journal(path, /*resume=*/true);
    EXPECT_TRUE(journal.loaded().lines.empty());
    EXPECT_FALSE(journal.loaded().torn_tail);
    journal.Append(Line(0));
  }
  EXPECT_EQ(ReadFile(path), Line(0) + "\n");
}

TEST(RunsJournal, ConcurrentAppendsFromFourThreadsGiveIntactLines) {
  const testing::ScratchDir scratch("journal_threads");
  const std::string path = scratch.Path("runs.jsonl");
  const std::string payload(3000, 'x');  // long lines, so an unlocked interleaving would show
  {
    RunsJournal journal(path, /*resume=*/false);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&journal, &payload, t] {
        for (int i = 0; i < 100; ++i) journal.Append(Line(t * 100 + i, payload));
      });
    }
    for (std::thread& thread : threads) thread.join();
  }
  const JournalLoad load = ReadJournal(path);
  EXPECT_FALSE(load.torn_tail);
  EXPECT_EQ(load.duplicates, 0);
  ASSERT_EQ(load.lines.size(), 400u);
  std::size_t bytes = 0;
  for (long index = 0; index < 400; ++index) {
    EXPECT_EQ(load.lines.at(Key(index)), Line(index, payload));
    bytes += Line(index, payload).size() + 1;
  }
  EXPECT_EQ(ReadFile(path).size(), bytes);  // nothing but the 400 lines
}

TEST(RunsJournal, AppendRefusesALineWithANewlineOrThatCouldNotBeReadBack) {
  const testing::ScratchDir scratch("journal_refuse");
  const std::string path = scratch.Path("runs.jsonl");
  {
    RunsJournal journal(path, /*resume=*/false);
    EXPECT_THROW(journal.Append(Line(0) + "\n"), std::invalid_argument);
    EXPECT_THROW(journal.Append("{\"index\":0,\n\"x\":1}"), std::invalid_argument);
    EXPECT_THROW(journal.Append("{\"run\":0}"), std::invalid_argument);
    EXPECT_THROW(journal.Append("not json"), std::invalid_argument);
    EXPECT_THROW(journal.Append(""), std::invalid_argument);
  }
  EXPECT_EQ(ReadFile(path), "");
}

TEST(RunsJournal, ReadingAMissingJournalThrowsNamingIt) {
  const testing::ScratchDir scratch("journal_missing");
  const std::string path = scratch.Path("runs.jsonl");
  const std::string error = ErrorOf([&] { ReadJournal(path); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  const std::string open_error =
      ErrorOf([&] { RunsJournal journal("/nonexistent-hoverguard-dir/runs.jsonl", false); });
  EXPECT_NE(open_error.find("/nonexistent-hoverguard-dir/runs.jsonl"), std::string::npos) << open_error;
}

}  // namespace
}  // namespace hoverguard
