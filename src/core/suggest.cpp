#include "flocksim/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>

namespace flocksim {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::size_t levenshtein(std::string_view a, std::string_view b) {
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

}  // namespace

std::optional<std::string> suggest(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string w = lower(word);
  const std::size_t allowed = std::max<std::size_t>(2, w.size() / 3);
  std::optional<std::string> best;
  std::size_t best_distance = SIZE_MAX;
  for (const auto& candidate : candidates) {
    // The distance is at least the difference in length: a candidate that
    // cannot be within `allowed` or beat the best is not worth the O(n·m)
    // table. A long mistyped (or fuzzed, 8 KB) key then costs a length test
    // per candidate, not a table each (docs/fuzzing.md, "Where an input's time goes").
    const std::size_t gap = w.size() > candidate.size() ? w.size() - candidate.size() : candidate.size() - w.size();
    if (gap > allowed || gap >= best_distance || gap >= w.size()) continue;
    const std::size_t d = levenshtein(w, lower(candidate));
    if (d <= allowed && d < w.size() && d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace flocksim
