#include "number_format.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace walkopt {

std::string Counted(long count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

std::string NamedList(const std::vector<std::string>& names, size_t shown) {
  std::string list;
  for (size_t k = 0; k < names.size() && k < shown; ++k) {
    list += (k > 0 ? ", " : "") + names[k];
  }
  if (names.size() > shown) {
    list += " and " + std::to_string(names.size() - shown) + " more";
  }
  return list;
}

std::vector<std::string> CaseProblemLines(
    const std::vector<std::pair<std::string, std::string>>& problems) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  for (const auto& entry : problems) {
    const std::string& problem = entry.second;
    auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return g.first == problem;
    });
    if (group == groups.end()) {
      groups.push_back({problem, {}});
      group = groups.end() - 1;
    }
    group->second.push_back(entry.first);
  }
  std::vector<std::string> lines;
  for (const auto& [problem, ids] : groups) {
    lines.push_back(ids.size() == 1
                        ? "case " + ids[0] + ": " + problem
                        : Counted(static_cast<long>(ids.size()), "case") +
                              " (" + NamedList(ids, 3) + "): " + problem);
  }
  return lines;
}

std::string FormatPrintf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[40];
  // Integral values as integers ("80", not "8e+01"), exactly.
  if (std::fabs(value) < 1e15 && std::floor(value) == value) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
    return std::signbit(value) && value == 0 ? "-0" : buffer;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

namespace {

bool IsNonFiniteSpelling(const std::string& text, double* value) {
  std::string t = text;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t = t.substr(1);
  }
  if (!t.empty() && t[0] == '.') t = t.substr(1);  // YAML's .inf / .nan
  for (char& c : t) c = static_cast<char>(std::tolower(c));
  if (t == "nan") {
    *value = std::nan("");
    return true;
  }
  if (t == "inf" || t == "infinity") {
    *value = negative ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  return false;
}

}  // namespace

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty() || text.size() > 400) return false;
  if (IsNonFiniteSpelling(text, value)) return true;
  // Only decimal syntax: digits, one point, an exponent, a leading sign.
  for (char c : text) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' ||
          c == 'E' || c == '+' || c == '-')) {
      return false;
    }
  }
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  if (errno == ERANGE && std::isinf(parsed)) {
    *value = parsed;  // overflow: reported as not finite by the caller
    return true;
  }
  *value = parsed;
  return true;
}

bool ParseInt(const std::string& text, int* value) {
  if (text.empty() || text.size() > 20) return false;
  size_t start = (text[0] == '+' || text[0] == '-') ? 1 : 0;
  if (start == text.size()) return false;
  for (size_t i = start; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  errno = 0;
  const long long parsed = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE || parsed < INT_MIN || parsed > INT_MAX) return false;
  *value = static_cast<int>(parsed);
  return true;
}

}  // namespace walkopt
