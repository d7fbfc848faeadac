find_package(GTest REQUIRED)

# The heavy headers every test parses (gtest, json, fmt, Eigen, the
# standard library), precompiled once in the first test and reused by the
# others: about 2 s less per test file, over 40 files and two builds. A
# reusing target must compile with the same flags, so every test gets the
# same definitions (GRANPACK_TEST_DATA, and GRANPACK_LAMMPS where found).
set(GRANPACK_TEST_PCH_HEADERS <gtest/gtest.h> <nlohmann/json.hpp> <fmt/format.h> <Eigen/Dense> <Eigen/SparseCore>
    <algorithm> <cmath> <filesystem> <fstream> <functional> <map> <optional> <random> <sstream> <string> <vector>)
find_program(GRANPACK_LAMMPS_EXECUTABLE NAMES lmp lmp_serial)
if(NOT GRANPACK_LAMMPS_EXECUTABLE)
  message(STATUS "LAMMPS not found: the peer comparison tests will fail (install the Debian package lammps)")
endif()

# granpack_test(<name> <label> [sources...]): one executable per file; the
# label picks the suite: unit (fast, also run under the sanitizers),
# physics (small simulations), interface (the granpack command).
function(granpack_test name label)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE granpack_lib GTest::gtest GTest::gtest_main)
  # -Winvalid-pch: with -Werror, a test that cannot use the shared header fails to build instead of silently parsing it again.
  target_compile_options(${name} PRIVATE ${GRANPACK_WARNINGS} -Winvalid-pch)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE GRANPACK_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  if(GRANPACK_LAMMPS_EXECUTABLE)
    target_compile_definitions(${name} PRIVATE GRANPACK_LAMMPS="${GRANPACK_LAMMPS_EXECUTABLE}")
  endif()
  get_property(pch_owner GLOBAL PROPERTY GRANPACK_TEST_PCH_OWNER)
  if(pch_owner)
    target_precompile_headers(${name} REUSE_FROM ${pch_owner})
  else()
    target_precompile_headers(${name} PRIVATE ${GRANPACK_TEST_PCH_HEADERS})
    set_property(GLOBAL PROPERTY GRANPACK_TEST_PCH_OWNER ${name})
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${label}
    ENVIRONMENT "GRANPACK_BIN=$<TARGET_FILE:granpack>;GRANPACK_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
  if(label STREQUAL "unit")
    set_property(GLOBAL APPEND PROPERTY GRANPACK_UNIT_TESTS ${name})
  endif()
endfunction()

granpack_test(test_cell unit)
granpack_test(test_contact_law unit)
granpack_test(test_microslip unit)
granpack_test(test_neighbor unit)
granpack_test(test_thread_governor unit)
granpack_test(test_dynamics unit)
granpack_test(test_impacts physics)
granpack_test(test_relaxation unit)
granpack_test(test_lammps_peer physics)
granpack_test(test_state_file unit)
granpack_test(test_bad_input interface)
granpack_test(test_malformed_input interface)
granpack_test(test_moduli physics)
granpack_test(test_moduli_cli interface)
granpack_test(test_frictional_cli interface)
granpack_test(test_equilibrium unit)
granpack_test(test_structure unit)
granpack_test(test_equilibrium_cli interface)
granpack_test(test_sweep_table unit)
granpack_test(test_seed_tables unit)
granpack_test(test_sweep_cli interface)
granpack_test(test_first_hour interface)
granpack_test(test_prepare physics)
granpack_test(test_enthalpy_preparation physics)
granpack_test(test_reference_packings physics)
granpack_test(test_sound physics)
granpack_test(test_lammps_pulse physics)

# The repository's text cites only files inside it (docs/equations.md for
# the paper's numbers): a grep, no build.
add_test(NAME check_citations COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check_citations PROPERTIES LABELS unit)
if(GRANPACK_PYTHON)
  set(GRANPACK_LAYER_PYTHON ${GRANPACK_PYTHON})
else()
  set(GRANPACK_LAYER_PYTHON python3)
endif()
add_test(NAME check_layers COMMAND ${GRANPACK_LAYER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(check_layers PROPERTIES LABELS unit)
# docs/cli.md holds every command's --help as the program prints it.
add_test(NAME check_cli_doc COMMAND ${GRANPACK_LAYER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_doc.py $<TARGET_FILE:granpack>
                                    ${PROJECT_SOURCE_DIR}/docs/cli.md)
set_tests_properties(check_cli_doc PROPERTIES LABELS interface)

# Theory (pure functions) and linear response tests.
add_subdirectory(theory)
add_subdirectory(response)
add_subdirectory(analysis)
add_subdirectory(reproduce)
add_subdirectory(robustness)
add_subdirectory(python)

# `make sanitize` builds only these (the unit tests) under ASan + UBSan.
get_property(granpack_unit_tests GLOBAL PROPERTY GRANPACK_UNIT_TESTS)
add_custom_target(unit_tests DEPENDS ${granpack_unit_tests})
