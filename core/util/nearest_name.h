#pragma once
// The known name closest to a mistyped one, for "did you mean" in every refusal of an unknown name
// (settings keys, tasks, methods, agents, relabelers, augmentations).
#include <optional>
#include <string>
#include <vector>

namespace skipframe {

// Levenshtein distance: insertions, deletions and substitutions of single characters.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `name`, when it is near enough to be a typo (within max(3, |name|/3)
// edits); ties go to the earlier candidate.
std::optional<std::string> nearest_name(const std::string& name, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" for the nearest candidate, or an empty string.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace skipframe
