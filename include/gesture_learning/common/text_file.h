// Reading a text file before a parser sees it: size and nesting limits every file reader shares.
//
// OpenCV's FileStorage and yaml-cpp parse nested collections by recursion, so a file of a few hundred KB of
// `[[[[...` overflows the stack and kills the process (the nodelet manager with it) before any error can be
// reported. Every reader therefore reads the text itself, checks it here, and hands the parser text from memory.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace gesture_learning::common {

// The deepest nesting of collections a file may have: shipped files need at most 4; OpenCV's parser overflows
// the stack (8 MB) between 20 000 and 50 000.
constexpr int kMaxNesting = 64;
// The largest text file any reader accepts: a 10-gesture dataset's biggest file is under 2 MB.
constexpr std::size_t kMaxTextFileBytes = std::size_t(256) << 20;

// A file that cannot be read as text: the message names the file and what is wrong.
class TextFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file. Throws TextFileError when it is missing, a folder, unreadable or larger than maxBytes.
std::string readTextFile(const std::string& path, std::size_t maxBytes = kMaxTextFileBytes);

// "" when YAML (or JSON) text nests collections at most maxDepth deep; otherwise the problem, with its line
// ("collections nested deeper than 64 levels (line 3)"). Counts flow collections ([ {) outside quotes and
// comments, and block levels (indentation and compact "- - " sequences) on top of them.
std::string nestingProblem(const std::string& text, int maxDepth = kMaxNesting);

}  // namespace gesture_learning::common
