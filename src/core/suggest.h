// "Did you mean ...": the known word nearest to a mistyped one, by edit distance (a letter added,
// left out, changed, or two neighbours swapped), when it is near enough to be a typo. Used by the
// command line (options, commands) and the scene reader (keys, node kinds).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace rm {

// The optimal-string-alignment distance between a and b.
inline size_t editDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

// The candidate nearest to `word` (the first of equals), or "" when none is within a typo's
// reach: at most a third of the word's letters (at least one) and fewer than all of them.
inline std::string nearestWord(const std::string& word,
                               const std::vector<std::string>& candidates) {
  if (word.size() > 200) return "";  // not a typo; and the distance costs its length squared
  const size_t reach = std::max<size_t>(1, word.size() / 3);
  std::string best;
  size_t bestDistance = reach + 1;
  for (const std::string& c : candidates) {
    const size_t dist = editDistance(word, c);
    if (dist < bestDistance && dist < word.size() && dist > 0) {
      best = c;
      bestDistance = dist;
    }
  }
  return best;
}

// " (did you mean 'X'?)" for nearestWord, or "".
inline std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = nearestWord(word, candidates);
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace rm
