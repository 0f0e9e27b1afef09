#pragma once
// JUnit XML for `hoverguard batch`: one <testcase> per Monte Carlo run, so CI systems (Jenkins,
// GitLab, GitHub test reporters) list the failed runs with their message and replay command.
// The layout is the common subset those readers accept:
//   <?xml version="1.0" encoding="UTF-8"?>
//   <testsuites name=S tests=N failures=F errors="0" time=T>
//     <testsuite name=S tests=N failures=F errors="0" skipped="0" time=T>
//       <testcase name=.. classname=.. time=..>
//         <failure message=.. type="failure">failure_detail</failure>   (failed cases only)
//         <system-out>system_out</system-out>                           (when not empty)
//       </testcase>
//     </testsuite>
//   </testsuites>
// Times are seconds with 3 decimals ("3.200"), independent of the C locale.

#include <string>
#include <vector>

namespace hoverguard {

struct JUnitCase {
  std::string name;            // e.g. "run 17"
  std::string classname;       // e.g. the mission name
  double time_s = 0.0;         // [s], finite and >= 0
  std::string failure;         // empty: passed; else the failure message ("collision with trees/12 at t = 3.2 s")
  std::string failure_detail;  // body text of <failure> (e.g. the replay command)
  std::string system_out;      // optional; omitted when empty
};

// Escapes `text` for XML 1.0 character data and attribute values: & < > " ' become entity
// references; tab, newline and carriage return become &#9; &#10; &#13; when `attribute` is true
// (a parser would normalise them to spaces) and &#13; only otherwise (kept as is: \t \n);
// other control characters and U+FFFE/U+FFFF, which XML 1.0 forbids even as references, are
// removed; bytes that are not valid UTF-8 become U+FFFD. The result is valid UTF-8.
std::string XmlEscape(const std::string& text, bool attribute);

// Writes the report to `path + ".tmp"` and renames it to `path`, so a reader never sees a partial
// file. Throws std::invalid_argument when a case's time_s is negative or not finite, and
// std::runtime_error naming `path` when the file cannot be written or renamed.
void WriteJUnit(const std::string& path, const std::string& suite_name,
                const std::vector<JUnitCase>& cases);

}  // namespace hoverguard
