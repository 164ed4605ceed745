// "Did you mean ...?" for a word a user mistyped: a subcommand (`emu rn`), an option
// (`--firmwre`), a firmware module's name. Levenshtein distance, case-sensitive.
#pragma once

#include <string>
#include <vector>

namespace emu::cli {

// The candidate nearest to `word` if it is close enough to be a typo (at most 2 edits, and
// fewer than half the word's length); "" otherwise. Ties go to the first in `candidates`.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

// " Did you mean 'X'?" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace emu::cli
