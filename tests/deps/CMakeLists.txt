# One tiny test per external dependency (deal.II style): a missing or broken package fails here, plainly,
# before any physics test. Each is its own executable and links only that dependency.
foreach(dep gsl sundials eigen hdf5 tomlplusplus)
  add_executable(test_dep_${dep} test_${dep}.cpp)
  target_link_libraries(test_dep_${dep} PRIVATE shockdem_warnings)
  add_test(NAME dependency:${dep} COMMAND test_dep_${dep})
  set_tests_properties(dependency:${dep} PROPERTIES LABELS dependency)
endforeach()
target_link_libraries(test_dep_gsl PRIVATE GSL::gsl)
target_link_libraries(test_dep_sundials PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
target_link_libraries(test_dep_eigen PRIVATE Eigen3::Eigen)
target_link_libraries(test_dep_hdf5 PRIVATE HDF5::HDF5)
target_link_libraries(test_dep_tomlplusplus PRIVATE tomlplusplus::tomlplusplus)
