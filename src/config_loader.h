// Private to the library: the YAML side of LoadStudy (study.h). yaml-cpp
// never appears in a public header.
#ifndef WALKOPT_SRC_CONFIG_LOADER_H_
#define WALKOPT_SRC_CONFIG_LOADER_H_

#include <string>
#include <vector>

#include "walkopt/study.h"

namespace walkopt {

// The whole file, or a ConfigError ("cannot read file", "empty file" is
// left to the parser, which sees comments too).
std::string ReadConfigFile(const std::string& path);

// The study name used when the config has no `name:`: the file's stem with
// characters outside [A-Za-z0-9_.-] replaced by '_'.
std::string DefaultStudyName(const std::string& path);

// True for [A-Za-z0-9_.-]{1,64}, not "." nor "..": safe as a folder name.
bool IsValidCaseId(const std::string& id);

// Writes a string as a double-quoted, escaped literal valid in both JSON
// and YAML.
std::string QuoteString(const std::string& text);

// The text with each byte that is not part of a UTF-8 sequence, and each
// control character but tab (line breaks too), written as \xHH: a file name or
// value from the command line made safe for one line of a YAML comment,
// a JSON string and an error message.
std::string PrintableText(const std::string& text);

}  // namespace walkopt

#endif  // WALKOPT_SRC_CONFIG_LOADER_H_
