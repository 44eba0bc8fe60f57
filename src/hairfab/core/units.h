// Length units. Hair files differ (USC-HairSalon is in centimetres, TressFX
// and cyHair are unitless, CT2Hair in millimetres); printing works in mm.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace hairfab {

enum class LengthUnit { kUnknown, kMillimeter, kCentimeter, kMeter, kInch };

// Millimetres per unit; kUnknown counts as 1 (no conversion).
double millimeters_per(LengthUnit unit);
// Factor that converts lengths in `from` into `to`.
double unit_scale(LengthUnit from, LengthUnit to);
// "mm", "cm", "m", "in", "unknown".
std::string_view unit_name(LengthUnit unit);
// Parses "mm", "cm", "m", "in"/"inch", "unknown"; nullopt otherwise.
std::optional<LengthUnit> parse_unit(std::string_view name);

}  // namespace hairfab
