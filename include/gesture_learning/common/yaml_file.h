// YAML text parsed for the package's C++ readers, checked as the Python readers check it (yaml_text.py), so that
// both languages accept and refuse the same files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace gesture_learning::common {

// The document in `text`. Throws TextFileError "<source>: ..." when it nests deeper than kMaxNesting (yaml-cpp
// parses by recursion: text_file.h), when yaml-cpp cannot parse it, or when a mapping holds a key twice (yaml-cpp
// would read the first value and PyYAML the last: two different files in the two languages).
YAML::Node parseYaml(const std::string& text, const std::string& source);

// readTextFile(path) parsed by parseYaml.
YAML::Node loadYamlFile(const std::string& path);

}  // namespace gesture_learning::common
