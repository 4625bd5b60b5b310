// Number <-> text for every file walkopt writes. Doubles are printed with the
// fewest significant digits (at most 17) that read back to the same bits, so
// a summary rebuilt from solution.json files is byte-identical to the one
// written from the results in memory.
#ifndef WALKOPT_SRC_NUMBER_FORMAT_H_
#define WALKOPT_SRC_NUMBER_FORMAT_H_

#include <string>
#include <utility>
#include <vector>

namespace walkopt {

// "0.4", "1e-08", "-0", "nan", "inf", "-inf".
std::string FormatDouble(double value);

// `value` through a printf format with one double conversion ("%.2e").
std::string FormatPrintf(const char* format, double value);

// "1 case", "3 cases": a count and its noun, plural by an appended "s".
std::string Counted(long count, const std::string& noun);

// "a, b, c and 8 more": the first `shown` names, then how many are left.
std::string NamedList(const std::vector<std::string>& names, size_t shown);

// One line per distinct problem, not one per case, in the order the
// problems first appear: "case A: why" or "11 cases (case-001, case-002,
// case-003 and 8 more): why". `problems` holds (case id, problem) pairs.
std::vector<std::string> CaseProblemLines(
    const std::vector<std::pair<std::string, std::string>>& problems);

// Strict parse of a whole string as a decimal floating-point number (no
// leading/trailing space, no hex). NaN and Inf spellings parse to NaN/Inf;
// callers decide whether they are allowed. False if `text` is not a number.
bool ParseDouble(const std::string& text, double* value);
// Strict parse of a decimal integer that fits in an int.
bool ParseInt(const std::string& text, int* value);

}  // namespace walkopt

#endif  // WALKOPT_SRC_NUMBER_FORMAT_H_
