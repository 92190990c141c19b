# libFuzzer targets (RSYM_FUZZ=ON, clang; tools/fuzz.sh builds and runs them; docs/FUZZING.md).
# One target per reader entry point. They link only the sources of the readers and what those
# call (not the CGAL and flow-graph translation units, which the readers never reach), all
# built with -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists.txt.
set(RSYM_FUZZ_TARGETS
  fuzz_off fuzz_obj fuzz_ply fuzz_stl_ascii fuzz_stl_binary
  fuzz_manifest fuzz_symmetry_truth fuzz_result_reader)
set(sources
  io/off_reader.cpp io/obj_reader.cpp io/ply_reader.cpp io/stl_reader.cpp io/mesh_reader_common.cpp
  kernels/polygon_triangulation.cpp kernels/slippage_analysis.cpp
  io/symmetry_truth.cpp
  io/result_reader.cpp io/hdf5_reader.cpp io/hdf5_common.cpp io/input_file.cpp
  engine/dataset_manifest.cpp engine/detect_options.cpp engine/detect_parameters.cpp
  engine/kernel_options.cpp)
list(TRANSFORM sources PREPEND ${CMAKE_SOURCE_DIR}/)
add_library(rsym_fuzz_readers STATIC ${sources})
target_include_directories(rsym_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rsym_fuzz_readers PUBLIC Eigen3::Eigen TBB::tbb Spectra::Spectra hdf5::hdf5
                                               CLI11::CLI11)
foreach(target ${RSYM_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rsym_fuzz_readers)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
