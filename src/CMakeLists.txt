# Libraries, one per concept; the CLI links them. Physics libraries know nothing of files or the CLI.

# Units, errors, the task pool, numerics and the thermodynamics of two-phase materials.
add_library(shockdem_thermo STATIC
  core/units.cpp
  core/task_pool.cpp
  numerics/brent_root.cpp
  thermo/phase.cpp
  thermo/mie_gruneisen.cpp
  thermo/mie_gruneisen_element.cpp
  thermo/cold_curve.cpp
  thermo/two_phase.cpp
  thermo/phase_boundary.cpp
  thermo/mixture_batch.cpp
)
target_include_directories(shockdem_thermo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_thermo PUBLIC fmt::fmt GSL::gsl Threads::Threads PRIVATE shockdem_warnings)
# The batched mixture Newton reproduces the scalar solve's bits: no contraction of a * b + c into one FMA rounding.
set_source_files_properties(thermo/mixture_batch.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The verification harness (check rows, verdicts, runner, progress lines); the cases live in verification/.
add_library(shockdem_verify STATIC
  verify/check.cpp
  verify/runner.cpp
  verify/suite_progress.cpp
)
target_include_directories(shockdem_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_verify PUBLIC fmt::fmt PRIVATE shockdem_thermo shockdem_warnings)

# File formats: TOML input, tables, reports.
add_library(shockdem_io STATIC
  io/toml_reader.cpp
  io/material_file.cpp
  io/table.cpp
  io/verification_report.cpp
  io/deck.cpp
  io/input_ranges.cpp
  io/pressure_history.cpp
)
target_link_libraries(shockdem_io PUBLIC shockdem_thermo shockdem_verify tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json PRIVATE shockdem_warnings)
target_compile_definitions(shockdem_io PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Simulation output and checkpoints in HDF5 (C API) with an XDMF index; time-series CSV.
add_library(shockdem_output STATIC
  io/hdf5_file.cpp
  io/hdf5_snapshot_writer.cpp
  io/xdmf_writer.cpp
  io/timeseries_writer.cpp
  io/checkpoint_archive.cpp
  io/model_file.cpp
)
target_include_directories(shockdem_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_output PUBLIC fmt::fmt HDF5::HDF5 PRIVATE shockdem_warnings)

# Shock analysis on 1D profiles: fronts, wave speeds, plateau states, Rankine-Hugoniot helpers. No file formats.
add_library(shockdem_analysis STATIC
  analysis/profile.cpp
  analysis/fronts.cpp
  analysis/hugoniot.cpp
  analysis/free_surface.cpp
  analysis/poly/front_line.cpp
  analysis/poly/boundary_statistics.cpp
  analysis/poly/pressure_lambda.cpp
  analysis/poly/seed_spread.cpp
)
target_include_directories(shockdem_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_analysis PUBLIC shockdem_thermo PRIVATE shockdem_warnings)

# Per-element transformation kinetics and temperature (SUNDIALS CVODE); no geometry, no files.
add_library(shockdem_kinetics STATIC
  kinetics/element_model.cpp
  kinetics/compact_nvector.cpp
  kinetics/cvode_element_solver.cpp
  kinetics/kinetics_engine.cpp
  kinetics/rest_band.cpp
  kinetics/branch_steps.cpp
  kinetics/cvode_steps.cpp
  kinetics/element_history.cpp
)
target_include_directories(shockdem_kinetics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_kinetics PUBLIC shockdem_thermo SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared PRIVATE shockdem_warnings)
target_link_libraries(shockdem_kinetics PUBLIC OpenMP::OpenMP_CXX)

# DEM mechanics: particles, lattice builders, bond laws, contacts, velocity-Verlet stepper, diagnostics.
# Knows no iron, files or CLI. -fno-math-errno lets sqrt inline in the pair loop (portable; no -march).
option(SHOCKDEM_NATIVE_ARCH "Compile the DEM kernels with -march=native (not for CI/portable builds)" OFF)
add_library(shockdem_dem STATIC
  dem/particles.cpp
  dem/bond_law.cpp
  dem/pair_energy_table.cpp
  dem/geometry/lattice.cpp
  dem/geometry/voronoi_grains.cpp
  dem/geometry/gap_filler.cpp
  dem/geometry/power_cells.cpp
  dem/geometry/polycrystal.cpp
  dem/diagnostics.cpp
  dem/strain.cpp
  dem/thermal_pressure_forces.cpp
  dem/lattice_response.cpp
  dem/lattice_stability.cpp
  dem/contact_search.cpp
  dem/force_evaluation.cpp
  dem/pair_diagnostics.cpp
  dem/model_work.cpp
  dem/plastic_relaxation.cpp
  dem/simulation.cpp
  dem/simulation_whole_state.cpp
  dem/simulation_domain.cpp
  dem/simd_kernels.cpp
  dem/threads.cpp
  dem/watchdog.cpp
)
target_include_directories(shockdem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_dem PUBLIC shockdem_thermo Eigen3::Eigen GSL::gsl PRIVATE shockdem_warnings)
target_link_libraries(shockdem_dem PUBLIC OpenMP::OpenMP_CXX)
target_compile_options(shockdem_dem PRIVATE -fno-math-errno)
# The SIMD kernels reproduce the scalar code's bits: no contraction of a * b + c into one FMA rounding.
set_source_files_properties(dem/simd_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(SHOCKDEM_NATIVE_ARCH)
  target_compile_options(shockdem_dem PRIVATE -march=native)
endif()

# The coupled transition: the DEM's per-element hook joining mechanics, thermodynamics and kinetics (no files).
add_library(shockdem_coupling STATIC
  coupling/transition_coupling.cpp
)
target_include_directories(shockdem_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_coupling PUBLIC shockdem_dem shockdem_kinetics PRIVATE shockdem_warnings)
target_link_libraries(shockdem_coupling PUBLIC OpenMP::OpenMP_CXX)

# The process's place among MPI ranks (the only code that includes <mpi.h>; without SHOCKDEM_MPI a world of one).
add_library(shockdem_ranks STATIC ranks/ranks.cpp ranks/slab_domain.cpp)
target_include_directories(shockdem_ranks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_ranks PUBLIC shockdem_dem PRIVATE fmt::fmt shockdem_warnings)
if(SHOCKDEM_MPI)
  target_link_libraries(shockdem_ranks PRIVATE MPI::MPI_CXX)
  target_compile_definitions(shockdem_ranks PRIVATE SHOCKDEM_HAVE_MPI)
endif()

# The run pipeline: deck -> simulation -> snapshots, profiles, time series, checkpoints (shockdem run, hugoniot).
add_library(shockdem_run STATIC
  run/build_simulation.cpp
  run/runner.cpp
  run/decomposed_checkpoint.cpp
  run/load_balance.cpp
  run/shock_acceptance.cpp
  run/parallel_runs.cpp
  run/progress.cpp
  run/convergence.cpp
  run/poly_run.cpp
  run/poly_study.cpp
  run/poly_convergence.cpp
  run/restart_checks.cpp
  run/memory_estimate.cpp
  run/interrupt.cpp
  run/ramp.cpp
)
target_include_directories(shockdem_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shockdem_run PUBLIC shockdem_dem shockdem_coupling shockdem_io shockdem_output shockdem_analysis Threads::Threads
                      shockdem_ranks cereal::cereal PRIVATE shockdem_warnings)

# The command-line program.
add_executable(shockdem
  cli/cmd_run.cpp
  cli/cmd_hugoniot.cpp
  cli/cmd_converge.cpp
  cli/cmd_converge_poly.cpp
  cli/main.cpp
  cli/common_options.cpp
  cli/subprocess.cpp
  cli/cmd_thermo.cpp
  cli/cmd_verify.cpp
  cli/bench_command.cpp
  cli/cmd_bench_thermo.cpp
  cli/cmd_element.cpp
  cli/cmd_ramp.cpp
  cli/cmd_bench_kinetics.cpp
  cli/cmd_bench_mechanics.cpp
  cli/bench_simulation.cpp
  cli/cmd_bench_coupled.cpp
  cli/cmd_export_lammps.cpp
  cli/cmd_build.cpp
  cli/cmd_poly.cpp
)
target_link_libraries(shockdem PRIVATE shockdem_io shockdem_verification CLI11::CLI11 shockdem_warnings)
target_link_libraries(shockdem PRIVATE shockdem_kinetics)
target_link_libraries(shockdem PRIVATE shockdem_dem)
target_link_libraries(shockdem PRIVATE shockdem_run Threads::Threads)
target_compile_definitions(shockdem PRIVATE SHOCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The program users run sits at the top of the build tree: build/shockdem.
set_target_properties(shockdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
