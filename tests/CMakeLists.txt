# Catch2 (v2) unit tests, mirroring src/. Each directory is one test executable; every TEST_CASE is a CTest test.
add_library(shockdem_catch_main OBJECT catch_main.cpp)
target_link_libraries(shockdem_catch_main PUBLIC Catch2::Catch2)

# shockdem_add_tests(<name> SOURCES ... LIBS ...)
function(shockdem_add_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:shockdem_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 shockdem_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SHOCKDEM_BINARY="$<TARGET_FILE:shockdem>")
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS unit)
endfunction()

add_subdirectory(deps)

# The verification suite at its CI size: every PASS/FAIL row must pass (REPORT rows never fail).
add_test(NAME verification:quick COMMAND shockdem verify --quick)
set_tests_properties(verification:quick PROPERTIES LABELS verification)
shockdem_add_tests(test_core SOURCES core/test_units.cpp LIBS shockdem_thermo)
shockdem_add_tests(test_thermo
  SOURCES thermo/test_murnaghan.cpp thermo/test_phase.cpp thermo/test_mixture.cpp thermo/test_phase_boundary.cpp
  LIBS shockdem_thermo)
shockdem_add_tests(test_io SOURCES io/test_toml_reader.cpp io/test_material_file.cpp io/test_table.cpp LIBS shockdem_io)
shockdem_add_tests(test_verify SOURCES verify/test_check.cpp LIBS shockdem_verify)
shockdem_add_tests(test_cli SOURCES cli/test_cli_errors.cpp cli/test_cli_thermo.cpp LIBS fmt::fmt)
add_dependencies(test_cli shockdem)
