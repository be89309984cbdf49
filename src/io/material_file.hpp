#pragma once
// Loads a two-phase material file (materials/*.toml; format in docs/material-file.md) into a
// thermo::TwoPhaseMaterial. Every dimensional value carries its unit and is checked; unknown keys, missing
// keys, non-physical values and malformed TOML are InputErrors naming file:line:column and key.
// Derived quantities (a reference enthalpy from an equilibrium point, threshold energies from critical
// pressures) are computed here with the thermo solvers and described in `derivations` for the user.
#include "thermo/two_phase.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::io {

struct MaterialFile {
    std::string file;
    thermo::TwoPhaseMaterial material;
    std::vector<std::string> derivations;           // one line each, e.g. "H0(epsilon) = 168.995 J/g derived from ..."
    std::map<std::string, std::string> sources;     // dotted key -> the source the file gives for that number
    std::vector<std::string> normalised;            // "key = value" lines, sorted (checkpoint fingerprints)
    // [material] hugoniot_melt_onset: the stress at which the real material starts to melt on its Hugoniot. Not part
    // of the model (which has no melt): `hugoniot` flags rows above it. Absent: no flag.
    std::optional<double> hugoniot_melt_onset_Pa;
};

MaterialFile load_material_file(const std::filesystem::path& file);
MaterialFile load_material_string(std::string_view toml_text, std::string display_name);

// The material file shipped with shockdem for iron (materials/iron.toml), located next to the executable's
// install tree or the source tree; used when the user gives no --material.
std::filesystem::path default_material_path();

} // namespace shockdem::io
