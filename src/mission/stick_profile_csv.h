#pragma once
// A pilot's stick profile from a CSV file (the `profile` pilot of control/pilot.h; a mission's
// `pilot.profile`, worlds/README.md). The format, strictly:
//   - the first line that is neither blank nor a comment is the header, exactly `t,vx,vy,vz`
//     (spaces around the names allowed);
//   - then one sample per line: t [s] >= 0, strictly increasing from line to line, and the stick
//     (vx, vy, vz) [m/s] in the pilot's frame (NED for frame: world), four decimal numbers
//     ("2", "-0.5", "1e-3"; no nan, inf, hex or empty cells), spaces around them allowed;
//   - blank lines and lines starting with `#` are skipped anywhere; a CRLF line end is accepted;
//   - at least one sample.
// The pilot interpolates linearly between samples and holds the first before t_0 and the last
// after the last t.

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoverguard {

// what(): "<file>:<line>: <message>" ("<file>: <message>" when no line applies), the message
// naming the column and the value, e.g. "profile.csv:7: t = 1.5: must be > the previous t = 2".
class StickProfileCsvError : public std::runtime_error {
 public:
  StickProfileCsvError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 for the whole file
  const std::string& message() const { return message_; }  // without the file and line

 private:
  std::string file_, message_;
  int line_ = 0;
};

// Reads the file at `path` into *t and *v (replaced, same length >= 1). Throws
// StickProfileCsvError on a missing, unreadable or too large (> 16 MiB) file and on any
// departure from the format above.
void LoadStickProfileCsv(const std::string& path, std::vector<double>* t,
                         std::vector<Eigen::Vector3d>* v);

// The same from the file's text; `source` names it in messages.
void ParseStickProfileCsv(const std::string& text, const std::string& source, std::vector<double>* t,
                          std::vector<Eigen::Vector3d>* v);

}  // namespace hoverguard
