cmake_minimum_required(VERSION 3.22)
project(rsym VERSION 0.1.0 LANGUAGES C CXX)

# Benchmarks and tests are only meaningful optimised; Debug is for debugging only.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(RSYM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RSYM_BUILD_BENCH "Build the benchmarks under bench/" ON)
# Checked builds, each in a build tree of its own (never the Release tree the results come from).
# RSYM_SANITIZE: AddressSanitizer and UndefinedBehaviorSanitizer on every target
# (tools/run-sanitizers.sh); any report aborts the process, so a finding fails its test.
# RSYM_FUZZ: the libFuzzer targets of tests/fuzz (clang only, tools/fuzz.sh); the libraries
# get coverage instrumentation and the same sanitizers.
option(RSYM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(RSYM_FUZZ "Build the libFuzzer targets under tests/fuzz/ (needs clang)" OFF)
if(RSYM_SANITIZE OR RSYM_FUZZ)
  set(RSYM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer)
  add_compile_options(${RSYM_SANITIZER_FLAGS})
  add_link_options(${RSYM_SANITIZER_FLAGS})
endif()
if(RSYM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RSYM_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Debian bookworm packages only (see .ci/install-deps); nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(spectra REQUIRED)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
if(RSYM_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
add_compile_definitions(RSYM_VERSION="${PROJECT_VERSION}")

# kernels/: numerical algorithms on Eigen, Spectra and oneTBB only (no I/O, no CGAL).
file(GLOB RSYM_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cpp)
add_library(rsym_kernels STATIC ${RSYM_KERNEL_SOURCES})
target_include_directories(rsym_kernels PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rsym_kernels PUBLIC Eigen3::Eigen TBB::tbb Spectra::Spectra)

# io/: mesh readers and writers, mesh preparation (the only CGAL translation units), HDF5,
# PNG images (libpng).
file(GLOB RSYM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/io/*.cpp)
add_library(rsym_io STATIC ${RSYM_IO_SOURCES})
target_link_libraries(rsym_io PUBLIC rsym_kernels PRIVATE CGAL::CGAL hdf5::hdf5 PNG::PNG)
target_compile_definitions(rsym_io PRIVATE CGAL_EIGEN3_ENABLED)

# engine/: the flow graph, the command line and run orchestration.
file(GLOB RSYM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/*.cpp)
list(REMOVE_ITEM RSYM_ENGINE_SOURCES ${CMAKE_SOURCE_DIR}/engine/main.cpp)
add_library(rsym_engine STATIC ${RSYM_ENGINE_SOURCES})
target_link_libraries(rsym_engine PUBLIC rsym_io CLI11::CLI11 TBB::tbb)

add_executable(rsym engine/main.cpp)
target_link_libraries(rsym PRIVATE rsym_engine)

if(RSYM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RSYM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RSYM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
