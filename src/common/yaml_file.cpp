#include "gesture_learning/common/yaml_file.h"

#include "gesture_learning/common/text_file.h"

#include <cstring>
#include <set>

namespace gesture_learning::common {
namespace {

// Whether a block mapping's key at `pos` has its ':' on its own line. yaml-cpp takes a line without one (such as
// "25, -0.25]" left behind by an edit) as a key with a null value; PyYAML, like the YAML spec, refuses it.
bool hasColonOnItsLine(const std::string& text, int pos) {
  if (pos < 0 || static_cast<std::size_t>(pos) >= text.size()) return true;  // no mark: nothing to check
  if (pos >= 2 && text.compare(static_cast<std::size_t>(pos) - 2, 2, "? ") == 0) return true;  // explicit key
  const std::size_t end = text.find('\n', static_cast<std::size_t>(pos));
  const std::size_t colon = text.find(':', static_cast<std::size_t>(pos));
  return colon != std::string::npos && (end == std::string::npos || colon < end);
}

// Whether the text at a null node's mark spells a null (~, null): yaml-cpp also makes nulls of the empty entries
// of "[1, , 2]", which PyYAML refuses.
bool spelledNull(const std::string& text, int pos) {
  if (pos < 0 || static_cast<std::size_t>(pos) >= text.size()) return true;
  for (const char* word : {"~", "null", "Null", "NULL"})
    if (text.compare(static_cast<std::size_t>(pos), std::strlen(word), word) == 0) return true;
  return false;
}

// A plain scalar spread over lines: yaml-cpp and PyYAML fold them differently inside [...] and {...} (one refuses
// what the other reads), so both refuse them everywhere. A plain scalar on one line is spelled at its mark as it is.
std::string scalarProblem(const YAML::Node& n, const std::string& text) {
  if (!n.IsScalar() || n.Tag() != "?" || n.Scalar().empty()) return "";
  const int pos = n.Mark().pos;
  if (pos < 0 || static_cast<std::size_t>(pos) >= text.size()) return "";
  if (text.compare(static_cast<std::size_t>(pos), n.Scalar().size(), n.Scalar()) != 0)
    return "a plain value spread over lines (line " + std::to_string(n.Mark().line + 1) + "): quote it";
  return "";
}

// The first problem of an item of a flow collection that PyYAML refuses and yaml-cpp takes, or "".
std::string flowItemProblem(const YAML::Node& item, const std::string& text) {
  const std::string line = std::to_string(item.Mark().line + 1);
  if (item.IsNull() && !spelledNull(text, item.Mark().pos)) return "an empty entry in a [...] or {...} (line " + line + ")";
  const std::string spread = scalarProblem(item, text);
  if (!spread.empty()) return spread;
  // a plain scalar cannot start with ':' or '?' inside [...] or {...} (YAML; yaml-cpp reads ":2" as text)
  if (item.IsScalar() && item.Tag() == "?" && !item.Scalar().empty() &&
      (item.Scalar()[0] == ':' || item.Scalar()[0] == '?'))
    return "'" + item.Scalar() + "' in a [...] or {...} (line " + line + ")";
  return "";
}

// The first structural problem PyYAML would refuse and yaml-cpp takes: a key twice in one mapping, a block
// mapping line without ':', an empty or ':'-led entry of a flow collection; "" when there is none. Depth is bounded
// by the nesting check that ran before the parse.
std::string structureProblem(const YAML::Node& node, const std::string& text) {
  // yaml-cpp keeps a tag it does not know (!seed); PyYAML's safe loader refuses it
  const std::string& tag = node.Tag();
  if (!tag.empty() && tag != "?" && tag != "!" && tag.rfind("tag:yaml.org,2002:", 0) != 0)
    return "an unknown tag '" + tag + "' (line " + std::to_string(node.Mark().line + 1) + ")";
  const bool flow = node.Style() == YAML::EmitterStyle::Flow;
  if (node.IsMap()) {
    std::set<std::string> seen;
    const bool block = node.Style() != YAML::EmitterStyle::Flow;
    for (const auto& kv : node) {
      const std::string line = std::to_string(kv.first.Mark().line + 1);
      if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second)
        return "key '" + kv.first.Scalar() + "' twice in one mapping (line " + line + ")";
      if (block && kv.second.IsNull() && !hasColonOnItsLine(text, kv.first.Mark().pos))
        return "line " + line + " is neither a key with ':' nor part of a value";
      if (block && kv.first.IsNull() && !spelledNull(text, kv.first.Mark().pos))
        return "an empty key (line " + line + ")";
      for (const auto* n : {&kv.first, &kv.second}) {
        const std::string p = scalarProblem(*n, text);
        if (!p.empty()) return p;
      }
      if (flow) {
        std::string p = flowItemProblem(kv.first, text);
        if (p.empty() && !kv.second.IsNull()) p = flowItemProblem(kv.second, text);  // {a} is a null value
        if (!p.empty()) return p;
      }
      const std::string key = structureProblem(kv.first, text);  // a key may carry a tag too
      if (!key.empty()) return key;
      const std::string inner = structureProblem(kv.second, text);
      if (!inner.empty()) return inner;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      const std::string inner = flow ? flowItemProblem(item, text) : scalarProblem(item, text);
      if (!inner.empty()) return inner;
      const std::string deeper = structureProblem(item, text);
      if (!deeper.empty()) return deeper;
    }
  }
  return "";
}

// Anchors and aliases (&a, *a) are refused in both languages: yaml-cpp shares the aliased node, so a file of a
// few lines can make a cycle or expand a billion times in any walk over it; no file of the package uses them.
// A node starts at a line's first non-space character, after "- ", ": ", "[", "{" or ",".
std::string aliasProblem(const std::string& text) {
  char quote = 0, prev = '\n', before = '\n';
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      quote = 0;
    } else if (quote) {
      if (quote == '"' && c == '\\') ++i;
      else if (c == quote) quote = 0;
    } else if (c == '#' && (prev == ' ' || prev == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if ((c == '"' || c == '\'') &&
               (prev == ' ' || prev == '\n' || prev == '[' || prev == '{' || prev == ',' || prev == ':')) {
      quote = c;
    } else if (c == '&' || c == '*') {
      bool lineStart = true;  // only spaces since the newline
      for (std::size_t k = i; k > 0 && text[k - 1] != '\n'; --k)
        if (text[k - 1] != ' ') lineStart = false;
      const bool afterIndicator = prev == '[' || prev == '{' || prev == ',' ||
                                  (prev == ' ' && (before == ':' || before == '-' || before == ',' || before == '['));
      if (lineStart || afterIndicator)
        return std::string(c == '&' ? "an anchor" : "an alias") + " on line " + std::to_string(line) +
               " (not supported: write the value out)";
    }
    if (c != ' ' || prev != ' ') before = prev;  // the character before the current run of spaces
    prev = c;
  }
  return "";
}

// PyYAML refuses a tab wherever a token could start (indentation, after ':' or ','), yaml-cpp takes it: a tab
// outside quotes and comments is refused here, with its line.
std::string tabProblem(const std::string& text) {
  char quote = 0, prev = '\n';
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      quote = 0;  // as nestingProblem: a quoted scalar over lines is read conservatively
    } else if (quote) {
      if (quote == '"' && c == '\\') ++i;
      else if (c == quote) quote = 0;
    } else if (c == '#' && (prev == ' ' || prev == '\n' || prev == '\t')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if ((c == '"' || c == '\'') &&
               (prev == ' ' || prev == '\n' || prev == '[' || prev == '{' || prev == ',' || prev == ':')) {
      quote = c;
    } else if (c == '\t') {
      return "a tab on line " + std::to_string(line) + " (YAML indents and separates with spaces)";
    }
    prev = c;
  }
  return "";
}

}  // namespace

YAML::Node parseYaml(const std::string& file_text, const std::string& source) {
  // yaml-cpp's marks do not count a UTF-8 byte-order mark: without it, positions match the text
  const std::string text = file_text.rfind("\xEF\xBB\xBF", 0) == 0 ? file_text.substr(3) : file_text;
  const std::string nesting = nestingProblem(text);
  if (!nesting.empty()) throw TextFileError(source + ": " + nesting);
  const std::string tab = tabProblem(text);
  if (!tab.empty()) throw TextFileError(source + ": " + tab);
  const std::string alias = aliasProblem(text);
  if (!alias.empty()) throw TextFileError(source + ": " + alias);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw TextFileError(source + ": not valid YAML: " + e.what());
  }
  const std::string problem = structureProblem(root, text);
  if (!problem.empty()) throw TextFileError(source + ": " + problem);
  return root;
}

YAML::Node loadYamlFile(const std::string& path) { return parseYaml(readTextFile(path), path); }

}  // namespace gesture_learning::common
