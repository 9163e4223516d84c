// What every command-line tool of the package does with -h / --help: prints its usage on stdout and exits 0,
// wherever the flag stands (before any argument is parsed, so a tool that needs arguments still answers it).
#pragma once

#include <cstdio>
#include <string>

namespace gesture_learning::common {

inline bool helpRequested(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help") return true;
  return false;
}

// Prints `usage` and returns true when help was asked for: `if (printHelp(argc, argv, kUsage)) return 0;`
inline bool printHelp(int argc, char** argv, const char* usage) {
  if (!helpRequested(argc, argv)) return false;
  std::fputs(usage, stdout);
  return true;
}

}  // namespace gesture_learning::common
