#pragma once
// Vehicle files (share/vehicles/*.yaml): one flat YAML mapping whose keys are the fields of
// qpath::Vehicle, plus a `poles` mapping {omega_radps, zeta, real_radps}. Every key is required;
// unknown keys are errors.

#include <string>

#include "qpath/source_location.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! Parses a vehicle from YAML text; file_name is used in messages. Throws InputError naming
//! file:line:column for malformed, missing, unknown or out-of-range entries.
Vehicle parse_vehicle(const std::string& yaml_text, const std::string& file_name);

//! Reads and parses a vehicle file; "-" reads standard input.
Vehicle load_vehicle(const std::string& path);

//! The vehicle as YAML that parse_vehicle reads back to an identical Vehicle (shortest exact
//! numbers).
std::string format_vehicle(const Vehicle& vehicle);

//! Throws InputError (without a location) if the values are out of range or inconsistent,
//! e.g. a_z >= 0 or delta_T_min >= delta_T_max, or hover is not within the thrust range.
void validate_vehicle(const Vehicle& vehicle);

}  // namespace qpath
