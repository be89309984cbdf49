# Catch2 (v2) unit tests, mirroring src/. Each directory is one test executable; every TEST_CASE is a CTest test.
add_library(shockdem_catch_main OBJECT catch_main.cpp)
target_link_libraries(shockdem_catch_main PUBLIC Catch2::Catch2 PRIVATE shockdem_warnings)

# shockdem_add_tests(<name> SOURCES ... LIBS ... [LABEL label]): LABEL defaults to unit.
function(shockdem_add_tests name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  # catch_discover_tests splits a test name at ';' (a CMake list separator): the pieces become CTest tests that
  # select no Catch test case and pass without running anything. Refuse such names. The sources are configure
  # dependencies, so a name added by an edit is checked by the next build, not only by a fresh configure.
  foreach(src ${T_SOURCES})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} bad REGEX "TEST_CASE\\(\"[^\"]*[;]")
    if(bad)
      message(FATAL_ERROR "tests/${src}: a TEST_CASE name contains ';', which CTest would split into tests that run nothing")
    endif()
    # A name starting with '-' reaches Catch as an option (a name "--help ..." printed Catch's help and passed).
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} bad REGEX "TEST_CASE\\(\"-")
    if(bad)
      message(FATAL_ERROR "tests/${src}: a TEST_CASE name starts with '-', which Catch reads as an option and runs nothing")
    endif()
  endforeach()
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:shockdem_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 shockdem_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SHOCKDEM_BINARY="$<TARGET_FILE:shockdem>")
  if(SHOCKDEM_MPI)
    target_compile_definitions(${name} PRIVATE SHOCKDEM_MPI_BUILD)  # the binary under test is the MPI build
  endif()
  # A CTest test whose name selects no Catch test case would pass without running anything: it fails instead.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS ${T_LABEL} FAIL_REGULAR_EXPRESSION "No tests ran")
endfunction()

add_subdirectory(deps)

# The verification suite at its CI size: every PASS/FAIL row must pass (REPORT rows never fail).
add_test(NAME verification:quick COMMAND shockdem verify --quick)
set_tests_properties(verification:quick PROPERTIES LABELS verification)
# The full suite at the study's sizes (several minutes on 2 cores, includes transition.convergence at full size):
# excluded from the default `ctest -LE long`, run with `ctest --test-dir build -L long`.
add_test(NAME verification:full COMMAND shockdem verify)
set_tests_properties(verification:full PROPERTIES LABELS "verification;long" TIMEOUT 3600)
# The independent reference table (verification/reference/) is what its script makes: regenerated and compared.
add_test(NAME reference:table_fresh COMMAND ${PROJECT_SOURCE_DIR}/verification/reference/check_fresh.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reference_table_regenerated.csv)
set_tests_properties(reference:table_fresh PROPERTIES SKIP_RETURN_CODE 77 LABELS reference TIMEOUT 300)
shockdem_add_tests(test_core SOURCES core/test_units.cpp core/test_task_pool.cpp LIBS shockdem_thermo)
shockdem_add_tests(test_numerics SOURCES numerics/test_hermite_table.cpp LIBS shockdem_thermo)
shockdem_add_tests(test_thermo
  SOURCES thermo/test_murnaghan.cpp thermo/test_phase.cpp thermo/test_mixture.cpp thermo/test_phase_boundary.cpp
          thermo/test_mie_gruneisen.cpp thermo/test_mie_gruneisen_element.cpp thermo/test_cold_curve.cpp
          thermo/test_mixture_batch.cpp
  LIBS shockdem_thermo)
shockdem_add_tests(test_io SOURCES io/test_toml_reader.cpp io/test_material_file.cpp io/test_table.cpp LIBS shockdem_io)
shockdem_add_tests(test_verify SOURCES verify/test_check.cpp verify/test_suite_progress.cpp LIBS shockdem_verification)
shockdem_add_tests(test_cli SOURCES cli/test_cli_errors.cpp cli/test_cli_thermo.cpp cli/test_cli_verify.cpp LIBS fmt::fmt)
add_dependencies(test_cli shockdem)
# Run pipeline (issue 4): decks, HDF5/XDMF output and checkpoints, shock analysis.
shockdem_add_tests(test_deck SOURCES io/test_deck.cpp LIBS shockdem_io)
shockdem_add_tests(test_output SOURCES io/test_output.cpp LIBS shockdem_output shockdem_thermo)
shockdem_add_tests(test_analysis SOURCES analysis/test_fronts.cpp analysis/test_profile_fields.cpp analysis/test_poly_analysis.cpp LIBS shockdem_analysis)
shockdem_add_tests(test_run SOURCES run/test_progress.cpp run/test_parallel_runs.cpp run/test_shock_acceptance.cpp run/test_bonded_interface.cpp run/test_ramp.cpp run/test_result_archive.cpp LIBS shockdem_run)
shockdem_add_tests(test_cli_run SOURCES cli/test_cli_run.cpp cli/test_cli_hugoniot.cpp cli/test_cli_threads.cpp LIBS shockdem_output)
add_dependencies(test_cli_run shockdem)
# Sweeps over MPI ranks through mpirun (issue 21): needs openmpi-bin (scripts/dev.sh installs it) and h5diff.
if(SHOCKDEM_MPI)
  shockdem_add_tests(test_cli_mpi SOURCES cli/test_cli_mpi.cpp LIBS fmt::fmt LABEL mpi)
  target_compile_definitions(test_cli_mpi PRIVATE SHOCKDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(test_cli_mpi shockdem)
endif()
# ParaView 5.11 opens the XDMF of a run (pvpython, headless) and every field at every time step equals the HDF5
# data; fails (does not skip) where pvpython is absent: scripts/dev.sh installs paraview and python3-paraview.
add_test(NAME paraview:xdmf COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_xdmf_ctest.sh $<TARGET_FILE:shockdem>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paraview_xdmf_check)
set_tests_properties(paraview:xdmf PROPERTIES LABELS paraview TIMEOUT 300)
# DEM mechanics (issue 4): bond laws, lattice builders, cell list, stepper.
shockdem_add_tests(test_dem
  SOURCES dem/test_bond_law.cpp dem/test_lattice.cpp dem/test_lattice_stability.cpp dem/test_simulation.cpp dem/test_dem_cli.cpp dem/test_heat_conduction.cpp
          dem/test_polycrystal.cpp dem/test_contact_search.cpp dem/test_pairs.cpp
  LIBS shockdem_dem fmt::fmt)
add_dependencies(test_dem shockdem)
# One simulation decomposed over MPI ranks (ranks/slab_domain.hpp): its code path on one process.
shockdem_add_tests(test_ranks SOURCES ranks/test_slab_domain.cpp LIBS shockdem_ranks)
# Plastic relaxation of the lattice stress (dem/plastic_relaxation.hpp): steady states, energy, threads, restart, deck.
shockdem_add_tests(test_plastic_relaxation SOURCES dem/test_plastic_relaxation.cpp LIBS shockdem_run)
# The energy ledger's pair-energy table against the bond laws (issue 11).
shockdem_add_tests(test_pair_energy_table SOURCES dem/test_pair_energy_table.cpp LIBS shockdem_dem)
# The forces of the element model's isotropic stress (thermal pressure): virial, work, momentum, threads, ledger.
shockdem_add_tests(test_thermal_pressure SOURCES dem/test_thermal_pressure_forces.cpp LIBS shockdem_dem)
# The SIMD bond pass against the scalar one, bit for bit (issue 11).
shockdem_add_tests(test_simd_kernels SOURCES dem/test_simd_kernels.cpp LIBS shockdem_dem)
# Per-element kinetics and temperature (issue 3).
shockdem_add_tests(test_kinetics SOURCES kinetics/test_element_model.cpp kinetics/test_engine.cpp kinetics/test_branch_solution.cpp LIBS shockdem_kinetics)
shockdem_add_tests(test_coupling SOURCES coupling/test_transition_coupling.cpp LIBS shockdem_coupling)
# Bit-identity of the coupled step and the kinetics engine for 1 and 2 OpenMP threads (issue 11).
shockdem_add_tests(test_coupling_threads SOURCES coupling/test_coupling_threads.cpp LIBS shockdem_run)
shockdem_add_tests(test_cli_element SOURCES cli/test_cli_element.cpp LIBS fmt::fmt)
add_dependencies(test_cli_element shockdem)
# Resolution study (shockdem converge): observed orders, resolution -> deck mapping, the command.
shockdem_add_tests(test_convergence SOURCES run/test_convergence.cpp run/test_poly_convergence.cpp LIBS shockdem_run)
shockdem_add_tests(test_cli_converge SOURCES cli/test_cli_converge.cpp LIBS fmt::fmt)
shockdem_add_tests(test_cli_poly SOURCES cli/test_cli_poly.cpp LIBS fmt::fmt)
add_dependencies(test_cli_poly shockdem)
add_dependencies(test_cli_converge shockdem)
# Hardening (issue 10): the failure classes of bad input through the binary (checkpoints, signals, plotting,
# divergence), the bad-input corpus table and the seeded mutation fuzz of the deck and material readers.
shockdem_add_tests(test_cli_hardening SOURCES cli/test_cli_hardening.cpp LIBS shockdem_run)
add_dependencies(test_cli_hardening shockdem)
shockdem_add_tests(test_bad_input_corpus SOURCES cli/test_bad_input_corpus.cpp LIBS fmt::fmt)
add_dependencies(test_bad_input_corpus shockdem)
shockdem_add_tests(test_input_fuzz SOURCES cli/test_input_fuzz.cpp LIBS fmt::fmt)
add_dependencies(test_input_fuzz shockdem)
