#include "src/report/replay_page.h"

#include <algorithm>
#include <stdexcept>

#include "src/output/atomic_file.h"
#include "src/report/report_assets.h"

namespace hoverguard {

std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string FillTemplate(const std::string& page,
                         const std::vector<std::pair<std::string, std::string>>& fills) {
  std::vector<std::pair<std::size_t, std::size_t>> at;  // (position in page, fill index)
  for (std::size_t k = 0; k < fills.size(); ++k) {
    const std::size_t pos = page.find(fills[k].first);
    if (pos == std::string::npos) {
      throw std::logic_error("page template lacks the placeholder " + fills[k].first);
    }
    at.emplace_back(pos, k);
  }
  std::sort(at.begin(), at.end());
  std::string out;
  std::size_t from = 0;
  for (const auto& [pos, k] : at) {
    out.append(page, from, pos - from);
    out += fills[k].second;
    from = pos + fills[k].first.size();
  }
  out.append(page, from, std::string::npos);
  return out;
}

std::string ReplayPageHtml(const std::string& document_json) {
  using namespace report_assets;
  return FillTemplate(kReplayHtml, {{"/*HG:CSS*/", kReplayCss},
                                    {"/*HG:THREE*/", ScriptSafe(kThreeJs)},
                                    {"/*HG:ORBIT*/", ScriptSafe(kOrbitControlsJs)},
                                    {"/*HG:DATA*/", ScriptSafe(document_json)},
                                    {"/*HG:JS*/", ScriptSafe(kReplayJs)}});
}

void WriteReplay(const std::string& dir, const std::string& document_json) {
  WriteFileAtomically(dir + "/replay.json", document_json);
  WriteFileAtomically(dir + "/replay.html", ReplayPageHtml(document_json));
}

}  // namespace hoverguard
