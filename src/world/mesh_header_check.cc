#include "src/world/mesh_header_check.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "src/world/mesh_import.h"

namespace hoverguard {
namespace {

constexpr std::uint64_t kMaxCount = 0xffffffffu;  // assimp counts are 32-bit

[[noreturn]] void Fail(const std::string& file, const std::string& reason) {
  throw MeshImportError(file + ": " + reason);
}

std::string LowerExtension(const std::string& file) {
  std::string extension = std::filesystem::path(file).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

std::string Head(const std::string& file, std::size_t bytes) {
  std::ifstream in(file, std::ios::binary);
  std::string head(bytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::uint32_t LittleEndian32(const std::string& head, std::size_t at) {
  const unsigned char* b = reinterpret_cast<const unsigned char*>(head.data()) + at;
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

std::string Printable(const std::string& text) {  // control characters as \xNN
  std::string out;
  for (char c : text.substr(0, 60)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", u);
      out += hex;
    }
  }
  return out;
}

std::string TooSmall(const std::string& what, std::uint64_t count, std::uint64_t least_each,
                     std::uint64_t have) {
  return "the header claims " + std::to_string(count) + " " + what + " of at least " +
         std::to_string(least_each) + " bytes each (" + std::to_string(count * least_each) +
         " bytes), but " + std::to_string(have) +
         " bytes follow: refused before assimp, which would allocate for the claimed count";
}

// ---- PLY ----
// The grammar: ply / format (ascii|binary_little_endian|binary_big_endian) 1.0 /
// comment ... / obj_info ... / element <name> <count> / property <type> <name> /
// property list <type> <type> <name> / end_header. assimp 5.2.5's PLY reader does not return
// on a header cut short, a mangled `element` line or `end_header` glued to other text (found by
// fuzzing).

int PlyTypeSize(const std::string& t) {
  static const std::vector<std::pair<std::string, int>> kTypes = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},    {"uint8", 1},   {"short", 2},  {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},     {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kTypes) {
    if (name == t) return size;
  }
  return 0;
}

void CheckPly(const std::string& file, const std::string& head, std::uintmax_t file_size) {
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t binary_bytes = 0;  // least size in a binary file
    std::uint64_t properties = 0;
  };
  std::vector<Element> elements;
  bool binary = false;
  auto is_count = [](const std::string& t) {
    return !t.empty() && t.size() <= 12 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  std::size_t pos = 0;
  int line_number = 0;
  while (true) {
    const std::size_t end = head.find('\n', pos);
    if (end == std::string::npos) Fail(file, "PLY header without an end_header line in its first MiB");
    std::string line = head.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream tokens(line);
    std::vector<std::string> t;
    for (std::string word; tokens >> word;) t.push_back(word);
    const std::string where =
        "PLY header line " + std::to_string(line_number) + " '" + Printable(line) + "'";
    for (char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') Fail(file, where + ": a control character");
    }
    bool ok = false;
    if (line_number == 1) {
      ok = t.size() == 1 && t[0] == "ply";
    } else if (t.empty()) {
      ok = false;
    } else if (t[0] == "format") {
      ok = line_number == 2 && t.size() == 3 &&
           (t[1] == "ascii" || t[1] == "binary_little_endian" || t[1] == "binary_big_endian");
      binary = ok && t[1] != "ascii";
    } else if (t[0] == "comment" || t[0] == "obj_info") {
      ok = true;
    } else if (t[0] == "element") {
      ok = t.size() == 3 && is_count(t[2]);
      if (ok) {
        elements.push_back({t[1], std::stoull(t[2]), 0, 0});
        if (elements.back().count > kMaxCount) {
          Fail(file, where + ": a count beyond assimp's 32-bit limit");
        }
      }
    } else if (t[0] == "property") {
      const bool scalar = t.size() == 3 && PlyTypeSize(t[1]) > 0;
      const bool list = t.size() == 5 && t[1] == "list" && PlyTypeSize(t[2]) > 0 && PlyTypeSize(t[3]) > 0;
      ok = !elements.empty() && (scalar || list);
      if (ok) {
        elements.back().binary_bytes += static_cast<std::uint64_t>(PlyTypeSize(scalar ? t[1] : t[2]));
        ++elements.back().properties;
      }
    } else if (t[0] == "end_header") {
      if (t.size() != 1 || line_number < 3) Fail(file, where + ": malformed");
      break;
    }
    if (!ok) Fail(file, where + ": malformed (refused before assimp, which may not return on it)");
  }
  // The counts against the bytes after the header.
  const std::uint64_t have = file_size > pos ? file_size - pos : 0;
  const std::uint64_t slack = binary ? 0 : 1;  // ASCII: the very last number needs no separator
  std::uint64_t used = 0;
  for (const Element& e : elements) {
    // ASCII: each property at least one digit and one separator.
    const std::uint64_t least = binary ? e.binary_bytes : 2 * e.properties;
    const std::uint64_t left = have > used ? have - used : 0;
    if (e.count * least > left + slack) {
      Fail(file, "PLY: " + TooSmall("'" + e.name + "' elements", e.count, least, left));
    }
    used += e.count * least;
  }
}

// ---- OFF: [ST][C][N][4][n]OFF [dimension] / vertices faces edges / vertex lines / face
// lines, '#' comments (as assimp 5.2.5 reads it; the keyword may be missing). ----

void CheckOff(const std::string& file, const std::string& text, std::uintmax_t file_size) {
  std::size_t pos = 0;
  auto skip = [&] {
    while (pos < text.size()) {
      if (text[pos] == '#') {
        while (pos < text.size() && text[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(text[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
  };
  auto token = [&] {
    skip();
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos])) && text[pos] != '#') ++pos;
    return text.substr(start, pos - start);
  };
  auto number = [&](const std::string& what) -> std::uint64_t {
    const std::string t = token();
    if (t.empty() || t.size() > 12 || t.find_first_not_of("0123456789") != std::string::npos) {
      Fail(file, "OFF header: the " + what + " '" + Printable(t) + "' is not a count");
    }
    const std::uint64_t value = std::stoull(t);
    if (value > kMaxCount) {
      Fail(file, "OFF header: " + what + " " + t + " beyond assimp's 32-bit limit");
    }
    return value;
  };
  skip();
  const std::size_t keyword_start = pos;
  std::string keyword = token();
  std::uint64_t numbers_per_vertex = 3;
  if (keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0) {
    std::string prefix = keyword.substr(0, keyword.size() - 3);
    auto take = [&](const std::string& p) {
      if (prefix.compare(0, p.size(), p) != 0) return false;
      prefix = prefix.substr(p.size());
      return true;
    };
    const bool st = take("ST"), c = take("C"), n = take("N"), four = take("4"), dim = take("n");
    if (!prefix.empty()) Fail(file, "OFF header: unknown keyword '" + Printable(keyword) + "'");
    if (dim) {
      numbers_per_vertex = number("dimension");
      if (numbers_per_vertex < 1 || numbers_per_vertex > 3) {
        Fail(file, "OFF header: dimension " + std::to_string(numbers_per_vertex) + ": must be 1 to 3");
      }
    }
    numbers_per_vertex += (four ? 1 : 0) + (n ? 3 : 0) + (c ? 1 : 0) + (st ? 2 : 0);
  } else {
    pos = keyword_start;  // no keyword: the counts come first
  }
  const std::uint64_t vertices = number("vertex count");
  const std::uint64_t faces = number("face count");
  const std::uint64_t have = file_size > pos ? file_size - pos : 0;
  // A vertex line holds numbers_per_vertex numbers, a face line at least its index count:
  // each number at least one digit and one separator.
  const std::uint64_t vertex_bytes = 2 * numbers_per_vertex;
  if (vertices * vertex_bytes > have + 1) {
    Fail(file, "OFF: " + TooSmall("vertices", vertices, vertex_bytes, have));
  }
  const std::uint64_t rest = have + 1 - vertices * vertex_bytes;  // + 1: the last separator
  if (faces * 2 > rest) Fail(file, "OFF: " + TooSmall("faces", faces, 2, rest > 0 ? rest - 1 : 0));
}

bool LooksLikeOff(const std::string& head) {
  std::size_t pos = 0;
  while (pos < head.size()) {  // skip whitespace and comments
    if (head[pos] == '#') {
      while (pos < head.size() && head[pos] != '\n') ++pos;
    } else if (std::isspace(static_cast<unsigned char>(head[pos]))) {
      ++pos;
    } else {
      break;
    }
  }
  const std::size_t end = head.find_first_of(" \t\r\n#", pos);
  const std::string keyword = head.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  return keyword.size() >= 3 && keyword.size() <= 10 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0;
}

// ---- binary STL: 80-byte header, uint32 little-endian triangle count, 50 bytes per triangle.
// An ASCII STL starts with "solid". ----

void CheckStl(const std::string& file, const std::string& head, std::uintmax_t file_size) {
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  const bool ascii_candidate = first != std::string::npos && head.compare(first, 5, "solid") == 0;
  if (file_size < 84) return;  // too short to be binary: assimp's message says it
  const std::uint64_t count = LittleEndian32(head, 80);
  const std::uint64_t needed = 84 + 50 * count;
  if (needed == file_size) return;
  // assimp 5.2.5 takes the file as binary when 84 + 50 n equals the size in 32-bit arithmetic:
  // a count that wraps around would then make it allocate for up to 4e9 triangles.
  const bool assimp_binary = (needed & 0xffffffffu) == (file_size & 0xffffffffu);
  if (ascii_candidate && !assimp_binary) return;  // an ASCII STL
  Fail(file, "binary STL: the header claims " + std::to_string(count) +
                 " triangles, which need 84 + 50 x " + std::to_string(count) + " = " +
                 std::to_string(needed) + " bytes, but the file has " + std::to_string(file_size) +
                 " (truncated, or not an STL file)");
}

// ---- binary glTF (GLB): "glTF", uint32 version, uint32 length (the whole file), then chunks of
// uint32 length, uint32 type and the data; the first chunk is the JSON. assimp 5.2.5's glTF 2
// reader allocates the JSON chunk by its claimed length before reading it (a 26-byte GLB
// claiming 3.5 GB, found by fuzzing), and takes the binary body's length from the header's. ----

void CheckGlb(const std::string& file, const std::string& head, std::uintmax_t file_size) {
  if (head.size() < 12) return;  // too short for its header: assimp's message says it
  const std::uint64_t length = LittleEndian32(head, 8);
  if (length > file_size) {
    Fail(file, "binary glTF: the header claims a length of " + std::to_string(length) +
                   " bytes, but the file has " + std::to_string(file_size) +
                   " (truncated, or not a GLB file)");
  }
  if (head.size() < 20) return;
  const std::uint64_t json_chunk = LittleEndian32(head, 12);
  if (20 + json_chunk > file_size) {
    Fail(file, "binary glTF: the JSON chunk claims " + std::to_string(json_chunk) +
                   " bytes, which need 20 + " + std::to_string(json_chunk) + " = " +
                   std::to_string(20 + json_chunk) + " bytes, but the file has " +
                   std::to_string(file_size) +
                   ": refused before assimp, which would allocate for the claimed length");
  }
}

// ---- Collada ----
// assimp 5.2.5's Collada reader parses the index lists <p>, <vcount> and <v> with strtoul10,
// which stops without advancing on any character but a digit: one stray byte (a letter, a
// non-ASCII byte) in a list made it allocate 2.4 GB for a 17 KB file (found by fuzzing). Their
// text must be what the schema allows: unsigned integers in <p> and <vcount>, integers in <v>
// (a skin's joint index -1 is its bind shape).
void CheckCollada(const std::string& file, std::uintmax_t file_size) {
  const std::string text = Head(file, static_cast<std::size_t>(file_size));
  for (const char* tag : {"<p", "<vcount", "<v"}) {
    const std::size_t length = std::strlen(tag);
    for (std::size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
      const char after = at + length < text.size() ? text[at + length] : '\0';
      if (after != '>' && !std::isspace(static_cast<unsigned char>(after))) continue;  // <polylist
      const std::size_t open_end = text.find('>', at);
      if (open_end == std::string::npos) return;  // cut short: assimp refuses it
      if (text[open_end - 1] == '/') continue;  // <p/>
      for (std::size_t k = open_end + 1; k < text.size() && text[k] != '<'; ++k) {
        const unsigned char c = static_cast<unsigned char>(text[k]);
        if (std::isdigit(c) || std::isspace(c) || (c == '-' && std::strcmp(tag, "<v") == 0)) continue;
        Fail(file, "Collada: the index list " + std::string(tag) + "> at byte " + std::to_string(at) +
                       " holds '" + Printable(std::string(1, text[k])) + "' at byte " +
                       std::to_string(k) + ", not an index: refused before assimp 5.2.5, which " +
                       "allocates gigabytes on such a list");
      }
    }
  }
}

}  // namespace

void CheckMeshHeader(const std::string& file, std::uintmax_t file_size) {
  const std::string head = Head(file, 1 << 20);
  const std::string extension = LowerExtension(file);
  // assimp picks a reader by the extension, or for an unknown one by the signature.
  if (extension == ".ply" || head.compare(0, 3, "ply") == 0) {
    CheckPly(file, head, file_size);
  } else if (extension == ".off" || LooksLikeOff(head.substr(0, 4096))) {
    CheckOff(file, head, file_size);
  } else if (extension == ".stl") {
    CheckStl(file, head, file_size);
  } else if (extension == ".dae") {
    CheckCollada(file, file_size);
  }
  // By its signature whatever the extension: assimp guesses the reader by signature when the
  // extension's readers decline a file.
  if (head.compare(0, 4, "glTF") == 0) CheckGlb(file, head, file_size);
}

}  // namespace hoverguard
