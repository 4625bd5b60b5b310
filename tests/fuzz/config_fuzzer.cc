// libFuzzer target for the config loader: any YAML text must either load or
// give a ConfigError; never crash, hang or throw anything else. A config
// that loads must survive its own resolved form: every case's config.yaml
// reloads to the same case.
//
//   make fuzz                         # build-fuzz/bin/config_fuzzer, seeded
//                                     # with configs/
//   build-fuzz/bin/config_fuzzer -max_total_time=60 corpus/ configs/
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "walkopt/config_error.h"
#include "walkopt/study.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  walkopt::Study study;
  try {
    study = walkopt::LoadStudyFromString(text, "fuzz.yaml", {});
  } catch (const walkopt::ConfigError& error) {
    if (std::string(error.what()).empty()) std::abort();
    return 0;
  }
  // Only a few cases: the round trip is the expensive part.
  for (size_t i = 0; i < study.cases.size() && i < 4; ++i) {
    const walkopt::StudyCase& c = study.cases[i];
    const std::string resolved = walkopt::CaseConfigYaml(study, c);
    try {
      const walkopt::Study again =
          walkopt::LoadStudyFromString(resolved, "resolved.yaml", {});
      if (again.cases.size() != 1 || again.cases[0].id != c.id ||
          walkopt::CaseConfigJson(again.cases[0]) !=
              walkopt::CaseConfigJson(c)) {
        std::cerr << "resolved config differs:\n" << resolved;
        std::abort();
      }
    } catch (const walkopt::ConfigError& error) {
      std::cerr << "resolved config does not load: " << error.what() << "\n"
                << resolved;
      std::abort();
    }
  }
  return 0;
}
