// walkopt: the one error a bad study config produces.
//
// LoadStudy (study.h) never runs with a guess: the first problem it meets in
// a config (YAML syntax, an unknown or duplicate key, a wrong type, a missing
// required key, NaN or Inf, a value out of range, a file that cannot be
// read) is thrown as a ConfigError whose what() is one line of the form
//
//   configs/table1.yaml:7:11: task.period: value out of range: found -0.4;
//   allowed: a number >= 0.001 (s)
//
// (printed on one line), so that editors can jump to it. The fields are also
// available one by one for programs that present errors their own way.
//
//   try {
//     walkopt::Study study = walkopt::LoadStudy("configs/table1.yaml", {});
//   } catch (const walkopt::ConfigError& error) {
//     std::cerr << "walkopt: " << error.what() << "\n";
//     return 2;
//   }
//
// Pitfall: line and column are 1-based; 0 means "not known" (a problem of the
// whole file, or of a `--set` override, which has no line).
#ifndef WALKOPT_CONFIG_ERROR_H_
#define WALKOPT_CONFIG_ERROR_H_

#include <stdexcept>
#include <string>

namespace walkopt {

// Where a config value came from.
struct ConfigLocation {
  std::string source;  // file name as given, or "--set key=value"
  int line = 0;        // 1-based; 0: unknown
  int column = 0;      // 1-based; 0: unknown

  // "file:line:col", "file:line" or "file".
  std::string ToString() const;
};

class ConfigError : public std::runtime_error {
 public:
  ConfigError(ConfigLocation location, std::string key_path,
              std::string problem, std::string found, std::string allowed,
              std::string hint = "");

  const ConfigLocation& location() const { return location_; }
  // Dotted path of the offending key ("task.period", "cases[1].id",
  // "sweep.grid.task.period[2]"); empty for a problem of the whole file.
  const std::string& key_path() const { return key_path_; }
  // "unknown key", "duplicate key", "wrong type", "missing required key",
  // "not a finite number", "value out of range", "cannot read file",
  // "empty file", "YAML syntax error" (the complaint in found(): a quote
  // never closed, a bad --set value), or for the parser's own errors
  // "YAML syntax error: " and its complaint ("...: end of sequence flow
  // not found").
  const std::string& problem() const { return problem_; }
  const std::string& found() const { return found_; }
  const std::string& allowed() const { return allowed_; }
  // "did you mean 'period'?" or empty.
  const std::string& hint() const { return hint_; }

 private:
  ConfigLocation location_;
  std::string key_path_, problem_, found_, allowed_, hint_;
};

}  // namespace walkopt

#endif  // WALKOPT_CONFIG_ERROR_H_
