// Near-miss suggestions for unknown names (config keys, registry entries, command-line values).
#pragma once

#include <string>
#include <vector>

namespace g2dp {

// Levenshtein distance between two strings.
int EditDistance(const std::string& a, const std::string& b);
// " (did you mean 'x'?)" for the closest candidate within distance max(2, |name| / 3), else "".
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);
// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);

}  // namespace g2dp
