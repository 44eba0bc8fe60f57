#include "hairfab/core/units.h"

namespace hairfab {

double millimeters_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimeter: return 1.0;
    case LengthUnit::kCentimeter: return 10.0;
    case LengthUnit::kMeter: return 1000.0;
    case LengthUnit::kInch: return 25.4;
    case LengthUnit::kUnknown: return 1.0;
  }
  return 1.0;
}

double unit_scale(LengthUnit from, LengthUnit to) {
  if (from == LengthUnit::kUnknown || to == LengthUnit::kUnknown) return 1.0;
  return millimeters_per(from) / millimeters_per(to);
}

std::string_view unit_name(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimeter: return "mm";
    case LengthUnit::kCentimeter: return "cm";
    case LengthUnit::kMeter: return "m";
    case LengthUnit::kInch: return "in";
    case LengthUnit::kUnknown: return "unknown";
  }
  return "unknown";
}

std::optional<LengthUnit> parse_unit(std::string_view name) {
  if (name == "mm") return LengthUnit::kMillimeter;
  if (name == "cm") return LengthUnit::kCentimeter;
  if (name == "m") return LengthUnit::kMeter;
  if (name == "in" || name == "inch") return LengthUnit::kInch;
  if (name == "unknown") return LengthUnit::kUnknown;
  return std::nullopt;
}

}  // namespace hairfab
