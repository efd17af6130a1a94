#include "lieslam/simulation_length.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lieslam {

int SimulatedSteps(double duration, double rate, const char* caller) {
  const double steps = std::round(duration * rate);
  if (!std::isfinite(steps) || steps > kMaxSimulatedSteps) {
    char message[160];
    std::snprintf(message, sizeof(message),
                  "%s: duration %g s x rate %g Hz = %g steps, more than the "
                  "%g a simulated run may have",
                  caller, duration, rate, steps, kMaxSimulatedSteps);
    throw std::invalid_argument(message);
  }
  return static_cast<int>(steps);
}

}  // namespace lieslam
