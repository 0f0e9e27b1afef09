#include "src/batch/junit_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace hoverguard {
namespace {

constexpr char kReplacementCharacter[] = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

// Length of the valid UTF-8 sequence starting at text[i] and its code point, or 0 when the bytes
// there are not valid UTF-8 (bad lead byte, missing continuation, overlong, surrogate, > U+10FFFF).
std::size_t DecodeUtf8(const std::string& text, std::size_t i, char32_t* code_point) {
  const auto byte = [&](std::size_t j) { return static_cast<unsigned char>(text[j]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  char32_t cp = 0, minimum = 0;
  if (lead < 0x80) {
    *code_point = lead;
    return 1;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2, cp = lead & 0x1F, minimum = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, cp = lead & 0x0F, minimum = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, cp = lead & 0x07, minimum = 0x10000;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t j = 1; j < length; ++j) {
    if ((byte(i + j) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + j) & 0x3F);
  }
  if (cp < minimum || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  *code_point = cp;
  return length;
}

std::string FormatSeconds(double seconds) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed << std::setprecision(3) << seconds;
  return out.str();
}

std::string Attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + XmlEscape(value, true) + "\"";
}

[[noreturn]] void ThrowWriteError(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error("cannot write JUnit report " + path + ": " + what + ": " +
                           std::strerror(error));
}

}  // namespace

std::string XmlEscape(const std::string& text, bool attribute) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  std::size_t i = 0;
  while (i < text.size()) {
    char32_t cp = 0;
    const std::size_t length = DecodeUtf8(text, i, &cp);
    if (length == 0) {
      out += kReplacementCharacter;
      ++i;
      continue;
    }
    switch (cp) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += attribute ? "&#9;" : "\t"; break;
      case '\n': out += attribute ? "&#10;" : "\n"; break;
      case '\r': out += "&#13;"; break;
      default:
        // XML 1.0 Char production: no C0 controls but the three above, no U+FFFE, U+FFFF.
        if (cp >= 0x20 && cp != 0xFFFE && cp != 0xFFFF) out.append(text, i, length);
        break;
    }
    i += length;
  }
  return out;
}

void WriteJUnit(const std::string& path, const std::string& suite_name,
                const std::vector<JUnitCase>& cases) {
  long failures = 0;
  double total_s = 0.0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double t = cases[i].time_s;
    if (!std::isfinite(t) || t < 0) {
      std::ostringstream message;
      message << "WriteJUnit: cases[" << i << "] (\"" << cases[i].name << "\").time_s = " << t
              << ": must be finite and >= 0";
      throw std::invalid_argument(message.str());
    }
    total_s += t;
    if (!cases[i].failure.empty()) ++failures;
  }

  const std::string counts = Attribute("tests", std::to_string(cases.size())) +
                             Attribute("failures", std::to_string(failures)) +
                             Attribute("errors", "0");
  const std::string total = Attribute("time", FormatSeconds(total_s));
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites" + Attribute("name", suite_name) + counts + total + ">\n";
  xml += "  <testsuite" + Attribute("name", suite_name) + counts + Attribute("skipped", "0") +
         total + ">\n";
  for (const JUnitCase& c : cases) {
    xml += "    <testcase" + Attribute("name", c.name) + Attribute("classname", c.classname) +
           Attribute("time", FormatSeconds(c.time_s));
    if (c.failure.empty() && c.system_out.empty()) {
      xml += "/>\n";
      continue;
    }
    xml += ">\n";
    if (!c.failure.empty()) {
      xml += "      <failure" + Attribute("message", c.failure) + Attribute("type", "failure") +
             ">" + XmlEscape(c.failure_detail, false) + "</failure>\n";
    }
    if (!c.system_out.empty()) {
      xml += "      <system-out>" + XmlEscape(c.system_out, false) + "</system-out>\n";
    }
    xml += "    </testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";

  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) ThrowWriteError(path, "cannot create " + tmp, errno);
  const bool written = std::fwrite(xml.data(), 1, xml.size(), file) == xml.size() &&
                       std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const int write_errno = errno;
  if (std::fclose(file) != 0 || !written) {
    const int error = written ? errno : write_errno;
    std::remove(tmp.c_str());
    ThrowWriteError(path, "cannot write " + tmp, error);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(tmp.c_str());
    ThrowWriteError(path, "cannot rename " + tmp + " to it", error);
  }
}

}  // namespace hoverguard
