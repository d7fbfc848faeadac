# libFuzzer targets of the input readers (GRANPACK_FUZZ=ON, clang; `make fuzz`,
# scripts/fuzz.sh). Each links the readers built with the same instrumentation.
set(GRANPACK_FUZZERS config_fuzzer lammps_data_fuzzer lammps_dump_fuzzer state_file_fuzzer state_file_raw_fuzzer)
foreach(fuzzer ${GRANPACK_FUZZERS})
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_link_libraries(${fuzzer} PRIVATE granpack_lib)
  target_compile_options(${fuzzer} PRIVATE ${GRANPACK_WARNINGS})
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${GRANPACK_FUZZERS})
