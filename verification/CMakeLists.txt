# Verification cases: each file registers cases that compare shockdem against an independent reference.
add_library(shockdem_verification STATIC
  registry.cpp
  study_material.cpp
  thermo/reference_enthalpy.cpp
  thermo/phase_boundary.cpp
  thermo/thresholds.cpp
)
target_include_directories(shockdem_verification PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shockdem_verification PUBLIC shockdem_verify shockdem_io PRIVATE shockdem_warnings)
