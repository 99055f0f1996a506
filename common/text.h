// Small text helpers shared by the loaders, the reports and the benchmarks: one "did you mean"
// rule for unknown names, one way to print a number in a message, and one way to print a
// duration (an ETA, a run's wall time).
#pragma once

#include <string>
#include <vector>

namespace brhpo {

// Levenshtein distance between a and b, ignoring ASCII case (insertions, deletions and
// substitutions each cost 1).
int EditDistance(const std::string& a, const std::string& b);

// " (did you mean 'x'?)" for the candidate closest to word, or "" when none is close enough.
// The one rule of the project: the case-insensitive edit distance, where a candidate that
// starts with word (word at least 4 characters: "batch" for "batch_size") counts as 1; a
// candidate is close enough within max(2, word length / 3) edits; of equally close candidates
// the first in the list wins.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

// A number as messages and reports print it: printf's %g with `significant` digits (6 by
// default, the same text as a default std::ostream), "inf" / "-inf", and "nan" for every NaN.
std::string FormatNumber(double value, int significant = 6);

// Seconds as progress lines print them, rounded to the second: "4m10s" under an hour,
// "1h05m" from an hour on; "?" for a negative or NaN value and for one above 1e8 s (about three
// years: an ETA at a rate that is still nearly 0). `brhpo train` and `brhpo sweep run` use it.
std::string FormatDuration(double seconds);

}  // namespace brhpo
