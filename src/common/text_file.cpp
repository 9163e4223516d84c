#include "gesture_learning/common/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace gesture_learning::common {

std::string readTextFile(const std::string& path, std::size_t maxBytes) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw TextFileError(path + ": cannot open (missing or unreadable)");
  if (fs::is_directory(status)) throw TextFileError(path + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TextFileError(path + ": cannot open (missing or unreadable)");
  if (fs::is_regular_file(status)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > maxBytes)
      throw TextFileError(path + ": " + std::to_string(size) + " bytes, more than the " + std::to_string(maxBytes) +
                          " a reader accepts");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw TextFileError(path + ": read error");
  std::string text = ss.str();
  if (text.size() > maxBytes)  // a pipe or device: its size is only known once read
    throw TextFileError(path + ": more than the " + std::to_string(maxBytes) + " bytes a reader accepts");
  return text;
}

std::string nestingProblem(const std::string& text, int maxDepth) {
  int flow = 0;                 // open [ and { (they may span lines)
  std::vector<std::size_t> indents;  // open block levels, by indentation
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto tooDeep = [&](int depth) {
    return depth > maxDepth ? "collections nested deeper than " + std::to_string(maxDepth) + " levels (line " +
                                  std::to_string(line) + ")"
                            : std::string();
  };
  while (i < n) {
    // start of a line: its block depth (only outside flow collections, where indentation means nesting)
    std::size_t indent = 0;
    while (i + indent < n && text[i + indent] == ' ') ++indent;
    std::size_t j = i + indent;
    const bool blank = j >= n || text[j] == '\n' || text[j] == '\r' || text[j] == '#';
    if (flow == 0 && !blank) {
      while (!indents.empty() && indents.back() >= indent) indents.pop_back();
      indents.push_back(indent);
      int dashes = 0;  // "- - - x" opens one sequence per dash
      while (j + 1 < n && text[j] == '-' && (text[j + 1] == ' ' || text[j + 1] == '\t')) {
        ++dashes;
        j += 2;
        while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
      }
      const std::string p = tooDeep(static_cast<int>(indents.size()) + dashes);
      if (!p.empty()) return p;
    }
    // the rest of the line: flow brackets outside quoted scalars and comments
    char quote = 0;
    char prev = ' ';
    for (; j < n && text[j] != '\n'; ++j) {
      const char c = text[j];
      if (quote) {
        if (quote == '"' && c == '\\') ++j;  // an escaped character, whatever it is
        else if (c == quote) quote = 0;      // '' inside '...' closes and reopens: same count
      } else if (c == '#' && (prev == ' ' || prev == '\t')) {
        while (j < n && text[j] != '\n') ++j;
        break;
      } else if ((c == '"' || c == '\'') &&
                 (prev == ' ' || prev == '\t' || prev == '[' || prev == '{' || prev == ',' || prev == ':')) {
        quote = c;
      } else if (c == '[' || c == '{') {
        const std::string p = tooDeep(static_cast<int>(indents.size()) + ++flow);
        if (!p.empty()) return p;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
      prev = c;
    }
    i = j + 1;
    ++line;
  }
  return "";
}

}  // namespace gesture_learning::common
