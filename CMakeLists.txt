cmake_minimum_required(VERSION 3.25)
project(granpack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GRANPACK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GRANPACK_NATIVE "Optimise for the build machine (-march=native)" ON)
option(GRANPACK_TESTS "Build the tests" ON)
option(GRANPACK_PYTHON_MODULE "Build the Python module (python/granpack, pybind11)" ON)
# Fuzz build (clang only, `make fuzz`): the input readers and what they need,
# instrumented for libFuzzer + ASan + UBSan, and the fuzz/ targets; nothing else.
option(GRANPACK_FUZZ "Build the libFuzzer targets of the input readers (clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# Debian packages: see scripts/install-deps.sh.
find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CHOLMOD REQUIRED)
find_package(UMFPACK REQUIRED)  # the non-symmetric tangent of frictional packings (response/sparse_lu.h)
find_package(LAPACK REQUIRED)
find_package(Spectra REQUIRED)
include(FindMatplotlibPython)

set(GRANPACK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND GRANPACK_NATIVE AND NOT GRANPACK_SANITIZE)
  # GCC 12 flags Eigen's AVX-512 intrinsics as maybe-uninitialized (a known
  # false positive in avx512fintrin.h); the warning stays on elsewhere.
  # Applied to every target: Eigen's fixed-size types must have the same
  # alignment in the library and in the tests that link it.
  add_compile_options(-march=native -Wno-maybe-uninitialized)
endif()
# sqrt never sets errno (nothing reads it): without this GCC keeps a branch
# to the library call beside every sqrt and cannot vectorise the contact
# loop (dynamics/contact_forces.cpp). Results are the same: sqrt is exact.
add_compile_options(-fno-math-errno)
# The contact loops ask for vectorisation (omp simd); a sanitised clang
# build (the fuzzers) cannot honour it and would fail on the warning.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wno-pass-failed)
endif()
if(GRANPACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GRANPACK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  file(GLOB_RECURSE GRANPACK_LIB_SOURCES CONFIGURE_DEPENDS
    src/core/*.cpp src/contact/*.cpp src/neighbor/*.cpp src/dynamics/*.cpp src/io/*.cpp)
else()
  file(GLOB_RECURSE GRANPACK_LIB_SOURCES CONFIGURE_DEPENDS
    src/core/*.cpp src/contact/*.cpp src/neighbor/*.cpp src/dynamics/*.cpp
    src/measure/*.cpp src/response/*.cpp src/protocol/*.cpp src/workflow/*.cpp src/theory/*.cpp src/io/*.cpp)
endif()
add_library(granpack_lib STATIC ${GRANPACK_LIB_SOURCES})
# Unity batches: the library's heavy headers (Eigen, fmt, json) are parsed
# once per 8 sources, which cuts its compile time by about 60 % (make check
# builds it twice). sparse_cholesky.cpp holds CHOLMOD's state in an
# anonymous-namespace type that may not join a batch.
set_target_properties(granpack_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(src/response/sparse_cholesky.cpp src/response/sparse_lu.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Position-independent, so that the Python module (a shared object) can link
# it; -fno-semantic-interposition keeps GCC inlining the library's own
# functions as it does without -fPIC.
if(GRANPACK_PYTHON_MODULE AND NOT GRANPACK_SANITIZE)
  set_target_properties(granpack_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(granpack_lib PRIVATE -fno-semantic-interposition)
endif()
target_include_directories(granpack_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_options(granpack_lib PRIVATE ${GRANPACK_WARNINGS})
target_compile_definitions(granpack_lib PUBLIC
  GRANPACK_VERSION="${PROJECT_VERSION}"
  GRANPACK_PYTHON="${GRANPACK_PYTHON}"
  GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(granpack_lib PUBLIC
  OpenMP::OpenMP_CXX Eigen3::Eigen GSL::gsl fmt::fmt nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus CLI11::CLI11 CHOLMOD::CHOLMOD UMFPACK::UMFPACK Spectra::Spectra LAPACK::LAPACK ${HDF5_C_LIBRARIES})
target_include_directories(granpack_lib SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})

if(GRANPACK_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

file(GLOB GRANPACK_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(granpack ${GRANPACK_CLI_SOURCES})
target_compile_options(granpack PRIVATE ${GRANPACK_WARNINGS})
target_link_libraries(granpack PRIVATE granpack_lib)

# import granpack: the pybind11 module _granpack and the package's Python
# files, assembled in build/python/granpack (docs/python.md). Not in the
# sanitizer build (an instrumented module needs an instrumented interpreter).
if(GRANPACK_PYTHON_MODULE AND NOT GRANPACK_SANITIZE)
  # Debian's interpreter, the one the README names (not whichever python3 is first on PATH).
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB GRANPACK_PYTHON_BINDINGS CONFIGURE_DEPENDS src/python/*.cpp)
  pybind11_add_module(granpack_python MODULE ${GRANPACK_PYTHON_BINDINGS})
  set_target_properties(granpack_python PROPERTIES OUTPUT_NAME _granpack
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/granpack)
  target_compile_options(granpack_python PRIVATE ${GRANPACK_WARNINGS})
  target_link_libraries(granpack_python PRIVATE granpack_lib)
  file(GLOB GRANPACK_PYTHON_FILES CONFIGURE_DEPENDS python/granpack/*.py)
  foreach(f ${GRANPACK_PYTHON_FILES})
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${CMAKE_BINARY_DIR}/python/granpack/${name} COPYONLY)
  endforeach()
  # Where `granpack sweep --executor dask://...` finds granpack.sweep, and
  # the granpack command this build made, which granpack.sweep runs on its
  # workers (docs/python.md "Sweeps on Dask or MPI").
  target_compile_definitions(granpack PRIVATE GRANPACK_PYTHON_PACKAGE_DIR="${CMAKE_BINARY_DIR}/python"
                                              GRANPACK_MODULE_PYTHON="${Python_EXECUTABLE}")
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/granpack/_build.py
       CONTENT "BINARY = \"$<TARGET_FILE:granpack>\"\n")
endif()

if(GRANPACK_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
