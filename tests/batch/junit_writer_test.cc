#include "src/batch/junit_writer.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

// --- A tiny XML 1.0 reader, enough to prove the report is well-formed --------------------------
// Accepts: an optional <?xml ...?> declaration, one root element, nested elements with
// double-quoted attributes, character data, the five predefined entities and &#N; / &#xH;
// character references. Rejects: unbalanced or mismatched tags, '<' or a stray '&' in text or
// attribute values, unknown entities, duplicate attributes, bytes that are not UTF-8, characters
// outside XML's Char production (C0 controls but tab/newline/CR, U+FFFE, U+FFFF), anything after
// the root. Attribute values are normalised as XML requires (a literal tab/newline/CR is a space).

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<Element> children;
  std::string text;  // all character data directly inside, references resolved
};

void AppendUtf8(unsigned long cp, std::string* out) {
  if (cp < 0x80) {
    *out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    *out += static_cast<char>(0xC0 | (cp >> 6));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += static_cast<char>(0xE0 | (cp >> 12));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    *out += static_cast<char>(0xF0 | (cp >> 18));
    *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

bool IsXmlChar(unsigned long cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) ||
         (cp >= 0xE000 && cp <= 0xFFFD) || (cp >= 0x10000 && cp <= 0x10FFFF);
}

class XmlReader {
 public:
  explicit XmlReader(const std::string& xml) : s_(xml) {}

  // Parses the document; on failure returns false with error() saying where and why.
  bool Read(Element* root) {
    try {
      CheckCharacters();
      if (s_.compare(0, 5, "<?xml") == 0) {
        const std::size_t end = s_.find("?>");
        if (end == std::string::npos) Fail("unterminated XML declaration");
        i_ = end + 2;
      }
      SkipSpace();
      ParseElement(root);
      SkipSpace();
      if (i_ != s_.size()) Fail("content after the root element");
      return true;
    } catch (const std::runtime_error& e) {
      error_ = e.what();
      return false;
    }
  }
  const std::string& error() const { return error_; }

 private:
  [[noreturn]] void Fail(const std::string& why) {
    throw std::runtime_error("offset " + std::to_string(i_) + ": " + why);
  }
  bool AtEnd() const { return i_ >= s_.size(); }
  char Peek() const { return AtEnd() ? '\0' : s_[i_]; }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++i_;
  }
  void SkipSpace() {
    while (!AtEnd() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }

  // Every byte sequence is valid UTF-8 and every character is an XML Char.
  void CheckCharacters() {
    for (std::size_t j = 0; j < s_.size();) {
      const auto b = static_cast<unsigned char>(s_[j]);
      std::size_t length = b < 0x80 ? 1 : (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3
                                        : (b & 0xF8) == 0xF0 ? 4 : 0;
      unsigned long cp = length == 1 ? b : length == 2 ? (b & 0x1F) : length == 3 ? (b & 0x0F) : (b & 0x07);
      if (length == 0 || j + length > s_.size()) {
        i_ = j;
        Fail("invalid UTF-8 lead byte");
      }
      for (std::size_t k = 1; k < length; ++k) {
        const auto c = static_cast<unsigned char>(s_[j + k]);
        if ((c & 0xC0) != 0x80) {
          i_ = j;
          Fail("invalid UTF-8 continuation");
        }
        cp = (cp << 6) | (c & 0x3F);
      }
      const unsigned long minimum[] = {0, 0, 0x80, 0x800, 0x10000};
      if (cp < minimum[length] || !IsXmlChar(cp)) {
        i_ = j;
        Fail("character U+" + std::to_string(cp) + " is not allowed in XML (or overlong UTF-8)");
      }
      j += length;
    }
  }

  std::string ParseName() {
    const std::size_t begin = i_;
    if (!(std::isalpha(static_cast<unsigned char>(Peek())) || Peek() == '_')) Fail("expected a name");
    while (std::isalnum(static_cast<unsigned char>(Peek())) || Peek() == '_' || Peek() == '-' ||
           Peek() == '.' || Peek() == ':') {
      ++i_;
    }
    return s_.substr(begin, i_ - begin);
  }

  // At '&': appends the referenced character.
  void ParseReference(std::string* out) {
    const std::size_t end = s_.find(';', i_);
    if (end == std::string::npos || end - i_ > 10) Fail("'&' that does not start a reference");
    const std::string ref = s_.substr(i_ + 1, end - i_ - 1);
    static const std::map<std::string, char> kEntities = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    if (const auto it = kEntities.find(ref); it != kEntities.end()) {
      *out += it->second;
    } else if (ref.size() >= 2 && ref[0] == '#') {
      const bool hex = ref[1] == 'x';
      const std::string digits = ref.substr(hex ? 2 : 1);
      if (digits.empty() ||
          digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") != std::string::npos) {
        Fail("bad character reference &" + ref + ";");
      }
      const unsigned long cp = std::stoul(digits, nullptr, hex ? 16 : 10);
      if (!IsXmlChar(cp)) Fail("character reference to a non-Char &" + ref + ";");
      AppendUtf8(cp, out);
    } else {
      Fail("unknown entity &" + ref + ";");
    }
    i_ = end + 1;
  }

  void ParseElement(Element* element) {
    Expect('<');
    element->name = ParseName();
    for (;;) {
      const std::size_t before = i_;
      SkipSpace();
      if (Peek() == '/' || Peek() == '>') break;
      if (i_ == before) Fail("expected whitespace before an attribute");
      const std::string name = ParseName();
      Expect('=');
      Expect('"');
      std::string value;
      while (Peek() != '"') {
        if (AtEnd()) Fail("unterminated attribute value");
        const char c = Peek();
        if (c == '<') Fail("'<' in an attribute value");
        if (c == '&') {
          ParseReference(&value);
        } else {
          value += (c == '\t' || c == '\n' || c == '\r') ? ' ' : c;
          ++i_;
        }
      }
      ++i_;
      if (!element->attributes.emplace(name, value).second) Fail("duplicate attribute " + name);
    }
    if (Peek() == '/') {
      ++i_;
      Expect('>');
      return;
    }
    Expect('>');
    for (;;) {
      if (AtEnd()) Fail("unclosed element <" + element->name + ">");
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        const std::string name = ParseName();
        if (name != element->name) Fail("</" + name + "> closes <" + element->name + ">");
        SkipSpace();
        Expect('>');
        return;
      }
      if (Peek() == '<') {
        element->children.emplace_back();
        ParseElement(&element->children.back());
      } else if (Peek() == '&') {
        ParseReference(&element->text);
      } else {
        if (s_.compare(i_, 3, "]]>") == 0) Fail("']]>' in character data");
        element->text += Peek();
        ++i_;
      }
    }
  }

  const std::string s_;
  std::size_t i_ = 0;
  std::string error_;
};

// --- Helpers ------------------------------------------------------------------------------------

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

bool Exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

Element WriteAndRead(const std::string& name, const std::string& suite,
                     const std::vector<JUnitCase>& cases, std::string* xml = nullptr) {
  const testing::ScratchDir scratch("junit_write");
  const std::string path = scratch.Path(name);
  WriteJUnit(path, suite, cases);
  const std::string text = ReadFile(path);
  if (xml != nullptr) *xml = text;
  EXPECT_FALSE(Exists(path + ".tmp"));
  Element root;
  XmlReader reader(text);
  EXPECT_TRUE(reader.Read(&root)) << reader.error() << "\n" << text;
  return root;
}

// --- The reader itself rejects what it should ---------------------------------------------------

TEST(XmlReaderInThisTest, RejectsMalformedDocuments) {
  for (const char* bad :
       {"<a>", "<a></b>", "<a><b></a></b>", "<a x=\"1\" x=\"2\"/>", "<a x=\"<\"/>", "<a x=\"&\"/>",
        "<a>&nbsp;</a>", "<a>x < y</a>", "<a/><b/>", "<a>\x01</a>", "<a>\xff</a>", "<a>&#1;</a>",
        "<a x=\"1\"y=\"2\"/>", "<a>]]></a>"}) {
    Element root;
    XmlReader reader(bad);
    EXPECT_FALSE(reader.Read(&root)) << bad;
  }
  Element root;
  XmlReader reader("<?xml version=\"1.0\"?>\n<a x=\"&lt;&#10;\">t&amp;<b/>\n</a>\n");
  ASSERT_TRUE(reader.Read(&root)) << reader.error();
  EXPECT_EQ(root.attributes.at("x"), "<\n");
  EXPECT_EQ(root.text, "t&\n");
  EXPECT_EQ(root.children.size(), 1u);
}

// --- WriteJUnit ---------------------------------------------------------------------------------

TEST(WriteJUnit, WritesOneSuiteWithCountsTimesAndOneTestcasePerRun) {
  std::vector<JUnitCase> cases(3);
  cases[0].name = "run 0";
  cases[0].classname = "forest";
  cases[0].time_s = 1.25;
  cases[1].name = "run 1";
  cases[1].classname = "forest";
  cases[1].time_s = 3.2;
  cases[1].failure = "collision with trees/12 at t = 3.2 s";
  cases[1].failure_detail = "hoverguard run forest.yaml --seed 42 --sample 1";
  cases[2].name = "run 2";
  cases[2].classname = "forest";
  cases[2].time_s = 0.25;
  cases[2].system_out = "goal reached";

  std::string xml;
  const Element root = WriteAndRead("structure.xml", "forest batch", cases, &xml);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u) << xml;

  EXPECT_EQ(root.name, "testsuites");
  EXPECT_EQ(root.attributes.at("name"), "forest batch");
  EXPECT_EQ(root.attributes.at("tests"), "3");
  EXPECT_EQ(root.attributes.at("failures"), "1");
  EXPECT_EQ(root.attributes.at("errors"), "0");
  EXPECT_EQ(root.attributes.at("time"), "4.700");
  ASSERT_EQ(root.children.size(), 1u);

  const Element& suite = root.children[0];
  EXPECT_EQ(suite.name, "testsuite");
  EXPECT_EQ(suite.attributes.at("name"), "forest batch");
  EXPECT_EQ(suite.attributes.at("tests"), "3");
  EXPECT_EQ(suite.attributes.at("failures"), "1");
  EXPECT_EQ(suite.attributes.at("errors"), "0");
  EXPECT_EQ(suite.attributes.at("skipped"), "0");
  EXPECT_EQ(suite.attributes.at("time"), "4.700");
  ASSERT_EQ(suite.children.size(), 3u);

  const char* times[] = {"1.250", "3.200", "0.250"};
  for (int i = 0; i < 3; ++i) {
    const Element& c = suite.children[i];
    EXPECT_EQ(c.name, "testcase");
    EXPECT_EQ(c.attributes.at("name"), "run " + std::to_string(i));
    EXPECT_EQ(c.attributes.at("classname"), "forest");
    EXPECT_EQ(c.attributes.at("time"), times[i]);
  }
  EXPECT_TRUE(suite.children[0].children.empty());  // passed: <testcase .../>
  ASSERT_EQ(suite.children[1].children.size(), 1u);
  const Element& failure = suite.children[1].children[0];
  EXPECT_EQ(failure.name, "failure");
  EXPECT_EQ(failure.attributes.at("message"), "collision with trees/12 at t = 3.2 s");
  EXPECT_EQ(failure.attributes.at("type"), "failure");
  EXPECT_EQ(failure.text, "hoverguard run forest.yaml --seed 42 --sample 1");
  ASSERT_EQ(suite.children[2].children.size(), 1u);
  EXPECT_EQ(suite.children[2].children[0].name, "system-out");
  EXPECT_EQ(suite.children[2].children[0].text, "goal reached");
}

TEST(WriteJUnit, EscapesNastyNamesSoTheyReadBackUnchanged) {
  const std::string nasty = "a<b>&c;\"q\" 'a' &amp; ]]> <![CDATA[x]]> </testcase> \t tab \n nl \r cr "
                            "\xC3\xBC\xC3\xB1\xC3\xAF \xE2\x9C\x93 \xF0\x9F\x9A\x81";  // ü ñ ï ✓ 🚁
  JUnitCase c;
  c.name = nasty;
  c.classname = nasty;
  c.failure = nasty;
  c.failure_detail = nasty;
  c.system_out = nasty;
  const Element root = WriteAndRead("nasty.xml", nasty, {c});
  EXPECT_EQ(root.attributes.at("name"), nasty);
  ASSERT_EQ(root.children.size(), 1u);
  const Element& suite = root.children[0];
  EXPECT_EQ(suite.attributes.at("name"), nasty);
  ASSERT_EQ(suite.children.size(), 1u);
  const Element& testcase = suite.children[0];
  EXPECT_EQ(testcase.attributes.at("name"), nasty);
  EXPECT_EQ(testcase.attributes.at("classname"), nasty);
  ASSERT_EQ(testcase.children.size(), 2u);
  EXPECT_EQ(testcase.children[0].attributes.at("message"), nasty);
  EXPECT_EQ(testcase.children[0].text, nasty);
  EXPECT_EQ(testcase.children[1].text, nasty);
}

TEST(WriteJUnit, RemovesControlCharactersAndRepairsInvalidUtf8) {
  JUnitCase c;
  const char with_nul[] = "nul\0 bell\x07 esc\x1b del\x7f";
  c.name = std::string(with_nul, sizeof with_nul - 1) + " fffe\xEF\xBF\xBE ffff\xEF\xBF\xBF";
  c.classname = "bad \xff byte, overlong \xC0\xAF, surrogate \xED\xA0\x80, cut \xE2\x9C";
  c.failure = "x\x01y";
  c.failure_detail = "line 1\x0b\x0cline 2";
  std::string xml;
  const Element root = WriteAndRead("control.xml", "s\x1f", {c}, &xml);
  for (unsigned char byte : xml) {
    EXPECT_TRUE(byte >= 0x20 || byte == '\n' || byte == '\t') << static_cast<int>(byte);
  }
  EXPECT_EQ(root.attributes.at("name"), "s");
  const Element& testcase = root.children.at(0).children.at(0);
  EXPECT_EQ(testcase.attributes.at("name"), "nul bell esc del\x7f fffe ffff");
  const std::string r = "\xEF\xBF\xBD";  // U+FFFD for each byte that does not start a valid sequence
  EXPECT_EQ(testcase.attributes.at("classname"),
            "bad " + r + " byte, overlong " + r + r + ", surrogate " + r + r + r + ", cut " + r + r);
  EXPECT_EQ(testcase.children.at(0).attributes.at("message"), "xy");
  EXPECT_EQ(testcase.children.at(0).text, "line 1line 2");
}

TEST(WriteJUnit, AnEmptyBatchIsAValidEmptySuite) {
  const Element root = WriteAndRead("empty.xml", "nothing", {});
  EXPECT_EQ(root.attributes.at("tests"), "0");
  EXPECT_EQ(root.attributes.at("failures"), "0");
  EXPECT_EQ(root.attributes.at("time"), "0.000");
  ASSERT_EQ(root.children.size(), 1u);
  EXPECT_EQ(root.children[0].name, "testsuite");
  EXPECT_TRUE(root.children[0].children.empty());
}

TEST(WriteJUnit, ReplacesAnExistingReport) {
  const testing::ScratchDir scratch("junit_replace");
  const std::string path = scratch.Path("replace.xml");
  { std::ofstream(path) << "old"; }
  JUnitCase c;
  c.name = "run 0";
  WriteJUnit(path, "new", {c});
  const std::string xml = ReadFile(path);
  EXPECT_NE(xml.find("<testsuites name=\"new\""), std::string::npos) << xml;
  EXPECT_FALSE(Exists(path + ".tmp"));
}

TEST(WriteJUnit, ThrowsNamingThePathWhenItCannotBeWritten) {
  const std::string path = "/nonexistent-hoverguard-dir/sub/report.xml";
  try {
    WriteJUnit(path, "s", {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // The path is a non-empty directory: the .tmp is written, the rename fails and the .tmp is removed.
  const testing::ScratchDir scratch("junit_unwritable");
  const std::string dir = scratch.Path("dir.xml");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  { std::ofstream(dir + "/keep") << "x"; }
  try {
    WriteJUnit(dir, "s", {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  EXPECT_FALSE(Exists(dir + ".tmp"));
}

TEST(WriteJUnit, RejectsNegativeOrNonFiniteTimes) {
  JUnitCase c;
  c.time_s = -1;
  const testing::ScratchDir scratch("junit_bad_time");
  const std::string path = scratch.Path("bad_time.xml");
  EXPECT_THROW(WriteJUnit(path, "s", {c}), std::invalid_argument);
  c.time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteJUnit(path, "s", {c}), std::invalid_argument);
  EXPECT_FALSE(Exists(path));
}

}  // namespace
}  // namespace hoverguard
