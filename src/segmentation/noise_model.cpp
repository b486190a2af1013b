#include "facet/segmentation/noise_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace facet {

namespace {
void RequireNonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("RangeNoiseModel.") + field + " must be finite and >= 0, got " +
                                std::to_string(value));
}
}  // namespace

void Validate(const RangeNoiseModel& model) {
  RequireNonNegative(model.a_m, "a_m");
  RequireNonNegative(model.b, "b");
  RequireNonNegative(model.c_per_m, "c_per_m");
  if (model.a_m == 0.0 && model.b == 0.0 && model.c_per_m == 0.0)
    throw std::invalid_argument("RangeNoiseModel.a_m, b, c_per_m are all 0: sigma(r) would be 0");
}

}  // namespace facet
