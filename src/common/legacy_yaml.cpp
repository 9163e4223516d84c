#include "gesture_learning/common/legacy_yaml.h"

#include "gesture_learning/common/dataset.h"

#include <map>
#include <sstream>
#include <vector>

namespace gesture_learning::common {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::size_t indentOf(const std::string& line) {
  const auto b = line.find_first_not_of(' ');
  return b == std::string::npos ? line.size() : b;
}

// Splits text into lines, keeping no terminators.
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    out.push_back(l);
  }
  return out;
}

}  // namespace

// Hand-written because the fix is needed *before* cv::FileStorage can parse the text at all; yaml-cpp would
// parse it but then the matrix would have to be decoded twice, by two parsers, with two sets of rules.
std::string normaliseLegacyOpenCvYaml(const std::string& text, const std::string& source) {
  std::vector<std::string> in = lines(text);
  std::vector<std::string> out;
  out.reserve(in.size() + 1);

  std::size_t i = 0;
  if (!in.empty() && in[0].rfind("%YAML", 0) == 0) {
    out.push_back(in[0]);
    i = 1;
    std::size_t j = i;
    while (j < in.size() && (trim(in[j]).empty() || trim(in[j])[0] == '#')) ++j;
    if (j >= in.size() || trim(in[j]) != "---") out.push_back("---");
  }

  for (; i < in.size(); ++i) {
    const std::string& line = in[i];
    out.push_back(line);
    if (line.find("!!opencv-matrix") == std::string::npos) continue;

    // Collect the mapping: the following lines indented deeper than the key line.
    const std::size_t keyIndent = indentOf(line);
    std::map<std::string, std::string> fields;
    std::string current;
    bool insideList = false;  // inside a [ ... ] flow sequence that spans lines
    std::size_t childIndent = keyIndent + 3;
    std::size_t j = i + 1;
    for (; j < in.size(); ++j) {
      const std::string t = trim(in[j]);
      if (t.empty()) continue;
      if (!insideList && indentOf(in[j]) <= keyIndent) break;
      const auto colon = t.find(':');
      if (!insideList && colon != std::string::npos) {
        childIndent = indentOf(in[j]);
        current = trim(t.substr(0, colon));
        fields[current] = trim(t.substr(colon + 1));
      } else if (!current.empty()) {
        fields[current] += " " + t;
      }
      const std::string& v = fields[current];
      insideList = !v.empty() && v.front() == '[' && v.find(']') == std::string::npos;
    }
    for (const char* key : {"rows", "cols", "dt", "data"}) {
      if (!fields.count(key))
        throw DatasetError(source + ": matrix at line " + std::to_string(i + 1) + " has no '" + key + "' field");
    }
    const std::string& data = fields["data"];
    if (data.empty() || data.front() != '[' || data.find(']') == std::string::npos)
      throw DatasetError(source + ": matrix at line " + std::to_string(i + 1) + ": 'data' is not a closed [ ... ] list");
    const std::string pad(childIndent, ' ');
    for (const char* key : {"rows", "cols", "dt", "data"}) out.push_back(pad + key + ": " + fields[key]);
    i = j - 1;
  }

  std::string result;
  for (const auto& l : out) result += l + "\n";
  return result;
}

}  // namespace gesture_learning::common
