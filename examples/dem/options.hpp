// Command lines of the examples: "--name value" pairs, nothing else.
#pragma once

#include <stdexcept>
#include <string>

namespace dem {

// Calls set(name, value) for each pair; set returns false for a name it does
// not know. Throws std::invalid_argument for an unknown name or a name
// without its value.
template <class Set>
void parse_option_pairs(int argc, char** argv, Set&& set) {
  for (int i = 1; i < argc; i += 2) {
    const std::string name = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument("missing value after " + name);
    if (!set(name, std::string(argv[i + 1]))) throw std::invalid_argument("unknown option " + name);
  }
}

}  // namespace dem
