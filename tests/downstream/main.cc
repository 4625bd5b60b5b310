// Uses the installed walkopt the way a user's program would.
#include <cstdio>
#include <string>

#include "walkopt/planar_model.h"
#include "walkopt/version.h"

int main() {
  const walkopt::PlanarModel model = walkopt::PlanarModel::SeedBiped();
  std::string error;
  if (!model.IsValid(&error)) {
    std::fprintf(stderr, "downstream: %s\n", error.c_str());
    return 1;
  }
  std::printf("walkopt %s: %s, %d coordinates, %.1f kg\n",
              WALKOPT_VERSION_STRING, model.name().c_str(),
              model.num_coordinates(), model.total_mass());
  return model.num_coordinates() == 7 ? 0 : 1;
}
