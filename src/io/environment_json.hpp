#pragma once
// The environment sections of an auvplan-mission/1 document, read into EnvironmentSpec and
// written back. Internal to src/io (mission_json.cpp).

#include <nlohmann/json.hpp>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/model/environment_spec.hpp"

namespace auvplan {

/// The sections of the document `root` (types, keys and bounds checked; InputError at
/// "$.currents.step" style paths). Sections in lat/lon, gridded currents and bathymetry
/// need the mission origin (`has_origin`). NetCDF files are named, not opened.
EnvironmentSpec environment_from_json(const JsonObject& root, bool has_origin);

/// InputError at the first "file" key inside any environment section of `root` (in the
/// sections' alphabetical order), whatever the section's other contents.
void refuse_environment_files(const JsonObject& root);

/// Adds the given sections to `doc`, with the keys they were read with.
void environment_to_json(const EnvironmentSpec& env, nlohmann::json& doc);

}  // namespace auvplan
