#pragma once
// DIR/replay.html: one self-contained page (no server, no network: three.js r111 and the page's
// own script and style, src/report/assets/, are inlined with the replay document,
// replay_document.h). It draws the run in 3D with a timeline and linked plots; after drawing it
// writes a self-test JSON into <pre id="hg-selftest"> (counts, pixel statistics, JS errors;
// seeking first to the time given as "#t=SECONDS" in the address), which tests/report/ reads
// through headless Chromium.

#include <string>
#include <utility>
#include <vector>

namespace hoverguard {

// The page for a replay document (its JSON text, inlined; "</" escaped).
std::string ReplayPageHtml(const std::string& document_json);

// Writes DIR/replay.json (the document) and DIR/replay.html. Throws std::runtime_error naming
// the file when it cannot be written.
void WriteReplay(const std::string& dir, const std::string& document_json);

// Fills a page template: each placeholder, in order of appearance, replaced by its text; the
// texts are not searched again. Throws std::logic_error naming a placeholder the template lacks.
std::string FillTemplate(const std::string& page,
                         const std::vector<std::pair<std::string, std::string>>& fills);

// Text safe inside an inline <script>: every "</" written "<\/" (the same string in JS and JSON).
std::string ScriptSafe(const std::string& text);

}  // namespace hoverguard
