#pragma once
// "1 goal", "2 goals": counts in the words a person reads (the UI and its messages).

#include <string>

namespace apprentice::engine {

/// "N noun" with the noun's plural (`plural`, default noun + "s") unless N is 1.
inline std::string Count(long long n, const std::string& noun, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? noun : plural.empty() ? noun + "s" : plural);
}

}  // namespace apprentice::engine
