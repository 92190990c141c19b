# Benchmarks: plain executables that print a report (not CTest tests); run them from a
# Release build on an otherwise idle machine.

# bench_geodesic_tables: rsym's local geodesic table, and rsym detect's geodesic stage, against
# CGAL's Heat method (speed) and CGAL's exact geodesics (accuracy). The CGAL code lives in rsym_cgal_reference, which
# tests/CMakeLists.txt defines, so the bench exists only when the tests are configured.
if(TARGET rsym_cgal_reference)
  add_executable(bench_geodesic_tables bench_geodesic_tables.cpp)
  target_link_libraries(bench_geodesic_tables PRIVATE rsym_engine rsym_cgal_reference TBB::tbb)
  target_compile_definitions(bench_geodesic_tables PRIVATE
    RSYM_BENCH_DEFAULT_MESH="${CMAKE_SOURCE_DIR}/../shared/datasets/watertight/Meshes/123.off")
else()
  message(STATUS "bench_geodesic_tables skipped: it needs rsym_cgal_reference (RSYM_BUILD_TESTS=ON)")
endif()

# bench_slippage: the intrinsic slippage stage (kernels/slippage_analysis.h): per-sample cost
# against one dense LDLT of the same matrix, throughput and parallel efficiency.
add_executable(bench_slippage bench_slippage.cpp)
target_link_libraries(bench_slippage PRIVATE rsym_kernels rsym_io TBB::tbb)
target_compile_definitions(bench_slippage PRIVATE
  RSYM_BENCH_DEFAULT_MESH="${CMAKE_SOURCE_DIR}/../shared/datasets/tosca_isometric/vtx_5k/cat0.off")

# bench_batch_scaling: a fixed subset of datasets.txt through the detect graph at 1..P threads,
# repeated: speedup, efficiency, serial fraction, identical results, projection to 16-64 cores
# (docs/SCALING.md).
add_executable(bench_batch_scaling bench_batch_scaling.cpp)
target_link_libraries(bench_batch_scaling PRIVATE rsym_engine TBB::tbb)
target_compile_definitions(bench_batch_scaling PRIVATE
  RSYM_BENCH_DEFAULT_MANIFEST="${CMAKE_SOURCE_DIR}/datasets.txt"
  RSYM_BENCH_DEFAULT_OUTPUT_DIR="${CMAKE_SOURCE_DIR}/bench/results")
