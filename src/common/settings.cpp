#include "gesture_learning/common/settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <type_traits>

namespace gesture_learning::common {

namespace {

// The shortest text that reads back as the same double (0.2, not 0.20000000000000001): what a person wrote.
std::string shortest(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Exponents only for very small or large magnitudes: 20, not 2e+01.
  const bool exponent = v != 0 && (std::fabs(v) < 1e-4 || std::fabs(v) >= 1e15);
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v && (exponent || !std::strchr(buf, 'e'))) break;
  }
  return buf;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string withUnit(const std::string& what, const std::string& unit) {
  return unit.empty() ? what : what + " " + unit;
}

// Levenshtein distance: a misspelt key is usually one or two edits from the one meant.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

bool isNumber(const SettingValue& v) {
  return v.kind == SettingValue::Kind::Int || v.kind == SettingValue::Kind::Double;
}
double number(const SettingValue& v) {
  return v.kind == SettingValue::Kind::Int ? static_cast<double>(v.integer) : v.real;
}

std::string rangeProblem(double v, const SettingInfo& info) {
  if (info.range.contains(v)) return "";
  return "must be " + withUnit(info.range.text(), info.unit) + ", got " + shortest(v);
}

std::string choiceProblem(const std::string& v, const SettingInfo& info) {
  if (info.choices.empty() || std::find(info.choices.begin(), info.choices.end(), v) != info.choices.end()) return "";
  return "must be one of " + joined(info.choices) + ", got " + quoted(v);
}

[[noreturn]] void refuse(const std::string& why) { throw SettingError(why); }

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  return hi_open ? v < hi : v <= hi;
}

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "any";
  if (!has_hi) return std::string(lo_open ? "> " : ">= ") + shortest(lo);
  if (!has_lo) return std::string(hi_open ? "< " : "<= ") + shortest(hi);
  return std::string(lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) + (hi_open ? ")" : "]");
}

std::string typeName(SettingType t) {
  switch (t) {
    case SettingType::Bool: return "bool";
    case SettingType::Int: return "int";
    case SettingType::UInt32: return "int";
    case SettingType::Double: return "double";
    case SettingType::Text: return "text";
    case SettingType::TextList: return "list of text";
    case SettingType::NumberMap: return "map of numbers";
  }
  return "?";
}

SettingValue SettingValue::ofBool(bool b) {
  SettingValue v;
  v.kind = Kind::Bool;
  v.flag = b;
  return v;
}
SettingValue SettingValue::ofInt(long long i) {
  SettingValue v;
  v.kind = Kind::Int;
  v.integer = i;
  return v;
}
SettingValue SettingValue::ofDouble(double d) {
  SettingValue v;
  v.kind = Kind::Double;
  v.real = d;
  return v;
}
SettingValue SettingValue::ofText(std::string s) {
  SettingValue v;
  v.kind = Kind::Text;
  v.text = std::move(s);
  return v;
}

std::string SettingValue::describe() const {
  switch (kind) {
    case Kind::Null: return "no value";
    case Kind::Bool: return std::string("bool ") + (flag ? "true" : "false");
    case Kind::Int: return "int " + std::to_string(integer);
    case Kind::Double: return "double " + shortest(real);
    case Kind::Text: return "text " + quoted(text);
    case Kind::List: return "a list";
    case Kind::Map: return "a map";
  }
  return "?";
}

template <class T>
void SettingGroup::bind(T& field, SettingInfo info, SettingType type) {
  Entry e;
  e.type = type;
  std::ostringstream text;
  if constexpr (std::is_same_v<T, bool>) {
    text << (field ? "true" : "false");
  } else if constexpr (std::is_same_v<T, double>) {
    text << shortest(field);
  } else if constexpr (std::is_same_v<T, std::string>) {
    text << field;
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    text << "[" << joined(field) << "]";
  } else if constexpr (std::is_same_v<T, std::map<std::string, double>>) {
    std::vector<std::string> items;
    for (const auto& [k, v] : field) items.push_back(k + ": " + shortest(v));
    text << "{" << joined(items) << "}";
  } else {
    text << field;
  }
  e.value_text = text.str();
  e.info = std::move(info);
  const SettingInfo info_copy = e.info;  // the lambdas own a copy: entries_ may reallocate
  T* f = &field;
  e.assign = [f, info_copy](const SettingValue& v) {
    using K = SettingValue::Kind;
    if constexpr (std::is_same_v<T, bool>) {
      if (v.kind != K::Bool) refuse("must be a bool (true or false), got " + v.describe());
      *f = v.flag;
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint32_t>) {
      const long long lo = std::is_same_v<T, int> ? std::numeric_limits<int>::min() : 0;
      const long long hi = std::numeric_limits<T>::max();
      if (v.kind != K::Int) refuse("must be an int, got " + v.describe());
      if (v.integer < lo || v.integer > hi)
        refuse("must be an int in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               std::to_string(v.integer));
      const std::string why = rangeProblem(static_cast<double>(v.integer), info_copy);
      if (!why.empty()) refuse(why);
      *f = static_cast<T>(v.integer);
    } else if constexpr (std::is_same_v<T, double>) {
      if (!isNumber(v)) refuse("must be a number, got " + v.describe());
      const std::string why = rangeProblem(number(v), info_copy);
      if (!why.empty()) refuse(why);
      *f = number(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (v.kind != K::Text) refuse("must be text" + std::string(v.kind == K::Null ? " (\"\" for none)" : "") +
                                    ", got " + v.describe());
      const std::string why = choiceProblem(v.text, info_copy);
      if (!why.empty()) refuse(why);
      *f = v.text;
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      if (v.kind != K::List) refuse("must be a list of text, got " + v.describe());
      std::vector<std::string> out;
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        if (v.items[i].kind != K::Text) refuse("must be a list of text, got " + v.items[i].describe() + " at index " +
                                               std::to_string(i));
        out.push_back(v.items[i].text);
      }
      *f = std::move(out);
    } else {
      static_assert(std::is_same_v<T, std::map<std::string, double>>);
      if (v.kind != K::Map) refuse("must be a map of name: number, got " + v.describe());
      std::map<std::string, double> out;
      for (const auto& [name, item] : v.fields) {
        if (!isNumber(item)) refuse("entry '" + name + "' must be a number, got " + item.describe());
        const std::string why = rangeProblem(number(item), info_copy);
        if (!why.empty()) refuse("entry '" + name + "' " + why);
        out[name] = number(item);
      }
      *f = std::move(out);
    }
  };
  e.problem = [f, info_copy]() -> std::string {
    if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint32_t> || std::is_same_v<T, double>) {
      return rangeProblem(static_cast<double>(*f), info_copy);
    } else if constexpr (std::is_same_v<T, std::string>) {
      return choiceProblem(*f, info_copy);
    } else if constexpr (std::is_same_v<T, std::map<std::string, double>>) {
      for (const auto& [name, v] : *f) {
        const std::string why = rangeProblem(v, info_copy);
        if (!why.empty()) return "entry '" + name + "' " + why;
      }
      return "";
    } else {
      return "";
    }
  };
  e.current = [f]() -> SettingValue {
    if constexpr (std::is_same_v<T, bool>) return SettingValue::ofBool(*f);
    else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint32_t>) return SettingValue::ofInt(*f);
    else if constexpr (std::is_same_v<T, double>) return SettingValue::ofDouble(*f);
    else if constexpr (std::is_same_v<T, std::string>) return SettingValue::ofText(*f);
    else return SettingValue{};
  };
  for (const Entry& other : entries_)
    if (other.info.key == e.info.key)
      throw std::logic_error("settings group " + name_ + ": key '" + e.info.key + "' declared twice");
  entries_.push_back(std::move(e));
}

void SettingGroup::add(bool& field, SettingInfo info) { bind(field, std::move(info), SettingType::Bool); }
void SettingGroup::add(int& field, SettingInfo info) { bind(field, std::move(info), SettingType::Int); }
void SettingGroup::add(std::uint32_t& field, SettingInfo info) { bind(field, std::move(info), SettingType::UInt32); }
void SettingGroup::add(double& field, SettingInfo info) { bind(field, std::move(info), SettingType::Double); }
void SettingGroup::add(std::string& field, SettingInfo info) { bind(field, std::move(info), SettingType::Text); }
void SettingGroup::add(std::vector<std::string>& field, SettingInfo info) {
  bind(field, std::move(info), SettingType::TextList);
}
void SettingGroup::add(std::map<std::string, double>& field, SettingInfo info) {
  bind(field, std::move(info), SettingType::NumberMap);
}

void SettingGroup::markLive(const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.info.key == key; });
    if (it == entries_.end())
      throw std::logic_error("settings group " + name_ + ": live key '" + key + "' is not declared");
    if (it->type == SettingType::TextList || it->type == SettingType::NumberMap)
      throw std::logic_error("settings group " + name_ + ": key '" + key + "' cannot be live (" +
                             typeName(it->type) + ")");
    it->live = true;
  }
}

const SettingGroup::Entry* SettingGroup::find(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.info.key == key) return &e;
  return nullptr;
}

const SettingGroup::Entry* SettingGroup::owner(const std::string& key) const {
  if (const Entry* e = find(key)) return e;
  for (const Entry& e : entries_)
    if (e.type == SettingType::NumberMap && key.rfind(e.info.key + "/", 0) == 0) return &e;
  return nullptr;
}

std::string closestKey(const SettingGroup& group, const std::string& key) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 4) + 1;  // further away: not a misspelling
  for (const auto& e : group.entries()) {
    const std::size_t d = editDistance(key, e.info.key);
    if (d < best_distance) best_distance = d, best = e.info.key;
  }
  return best;
}

void SettingGroup::set(const std::string& key, const SettingValue& value, const std::string& source) {
  const Entry* e = find(key);
  if (!e) {
    const std::string near = closestKey(*this, key);
    throw SettingError(source + ": unknown key " + quoted(key) + " in the " + name_ + " settings" +
                       (near.empty() ? "" : " (did you mean " + quoted(near) + "?)"));
  }
  try {
    e->assign(value);
  } catch (const SettingError& why) {
    throw SettingError(source + ": key " + quoted(key) + " " + why.what());
  }
}

void SettingGroup::validate(const std::string& source) const {
  for (const Entry& e : entries_) {
    const std::string why = e.problem();
    if (!why.empty()) throw SettingError(source + ": key " + quoted(e.info.key) + " " + why);
  }
}

std::string settingsTable(const SettingGroup& group) {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::ostringstream t;
  t << "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& e : group.entries()) {
    std::string range = "";
    if (e.type == SettingType::Int || e.type == SettingType::UInt32 || e.type == SettingType::Double)
      range = e.info.range.text();
    else if (e.type == SettingType::NumberMap) range = "each " + e.info.range.text();
    else if (e.type == SettingType::Text && !e.info.choices.empty()) range = joined(e.info.choices);
    const std::string value = e.type == SettingType::Text && e.value_text.empty() ? "\"\"" : e.value_text;
    t << "| `" << e.info.key << "` | " << typeName(e.type) << " | `" << cell(value) << "` | " << cell(e.info.unit)
      << " | " << cell(range) << " | " << cell(e.info.doc) << (e.live ? " (live)" : "") << " |\n";
  }
  return t.str();
}

std::string withSettingsTable(const std::string& document, const SettingGroup& group) {
  const std::string open = "<!-- settings:" + group.name() + " -->", close = "<!-- /settings:" + group.name() + " -->";
  const std::size_t a = document.find(open), b = document.find(close);
  if (a == std::string::npos || b == std::string::npos || b < a)
    throw SettingError("no " + open + " ... " + close + " markers for the " + group.name() + " settings table");
  return document.substr(0, a + open.size()) + "\n" + settingsTable(group) + document.substr(b);
}

}  // namespace gesture_learning::common
