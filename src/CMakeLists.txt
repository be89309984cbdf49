# Libraries, one per concept; the CLI links them. Physics libraries know nothing of files or the CLI.

# Units, errors, numerics and the thermodynamics of two-phase materials.
add_library(shockdem_thermo STATIC
  core/units.cpp
  numerics/brent_root.cpp
  thermo/phase.cpp
  thermo/two_phase.cpp
  thermo/phase_boundary.cpp
)
target_include_directories(shockdem_thermo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_thermo PUBLIC fmt::fmt GSL::gsl PRIVATE shockdem_warnings)

# The verification harness (check rows, verdicts, runner); the cases live in verification/.
add_library(shockdem_verify STATIC
  verify/check.cpp
  verify/runner.cpp
)
target_include_directories(shockdem_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_verify PUBLIC fmt::fmt PRIVATE shockdem_warnings)

# File formats: TOML input, tables, reports.
add_library(shockdem_io STATIC
  io/toml_reader.cpp
  io/material_file.cpp
  io/table.cpp
  io/verification_report.cpp
)
target_link_libraries(shockdem_io PUBLIC shockdem_thermo shockdem_verify tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json PRIVATE shockdem_warnings)
target_compile_definitions(shockdem_io PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command-line program.
add_executable(shockdem
  cli/main.cpp
  cli/common_options.cpp
  cli/cmd_thermo.cpp
  cli/cmd_verify.cpp
)
target_link_libraries(shockdem PRIVATE shockdem_io shockdem_verification CLI11::CLI11 shockdem_warnings)
target_compile_definitions(shockdem PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The program users run sits at the top of the build tree: build/shockdem.
set_target_properties(shockdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
