# Tests mirror the source tree: tests/kernels, tests/io, tests/engine. Each folder is one
# Catch2 executable; CTest runs each one (and the engine's command-line scripts).
add_library(rsym_test_main STATIC support/catch_main.cpp)
target_link_libraries(rsym_test_main PUBLIC Catch2::Catch2)

# CGAL reference geodesics (exact Surface_mesh_shortest_path), the oracle of the accuracy tests.
add_library(rsym_cgal_reference STATIC support/cgal_reference.cpp)
target_link_libraries(rsym_cgal_reference PUBLIC rsym_kernels PRIVATE CGAL::CGAL)
target_compile_definitions(rsym_cgal_reference PRIVATE CGAL_EIGEN3_ENABLED)

# The repository and rsym binary paths, defined for this one source only (support/test_paths.h).
add_library(rsym_test_paths STATIC support/test_paths.cpp)
target_include_directories(rsym_test_paths PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(rsym_test_paths PRIVATE
  RSYM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  RSYM_BINARY="$<TARGET_FILE:rsym>")

foreach(area kernels io engine)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(sources)
    add_executable(test_${area} ${sources})
    target_link_libraries(test_${area} PRIVATE rsym_test_main rsym_test_paths rsym_engine rsym_cgal_reference)
    add_dependencies(test_${area} rsym)
    if(area STREQUAL "io")
      target_link_libraries(test_io PRIVATE hdf5::hdf5)  # files written with the C API as damage would leave them
    endif()
    add_test(NAME ${area} COMMAND test_${area})
  endif()
endforeach()
# The two executables of library-level tests (the Dockerfile's RSYM_IMAGE_TESTS=unit runs them).
set_tests_properties(kernels io PROPERTIES LABELS unit)

# Delivery checks (tests/tools mirrors tools/): they check the CI host's view of the Dockerfile
# and the Slurm scripts, not the engine, so the Docker build stage excludes the label.
# Exit code 77 means "cannot run here" and shows as Skipped; under CI=true they fail instead.
find_program(RSYM_BASH bash REQUIRED)
set(RSYM_TOOL_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/tools)
add_test(NAME dockerfile_packages
         COMMAND ${RSYM_BASH} ${RSYM_TOOL_TESTS}/test_dockerfile_checks.sh packages $<TARGET_FILE:rsym>)
add_test(NAME dockerfile_lint COMMAND ${RSYM_BASH} ${RSYM_TOOL_TESTS}/test_dockerfile_checks.sh lint)
add_test(NAME slurm_scripts COMMAND ${RSYM_BASH} ${RSYM_TOOL_TESTS}/test_slurm_scripts.sh)
add_test(NAME slurm_array COMMAND ${RSYM_BASH} ${RSYM_TOOL_TESTS}/test_slurm_array.sh $<TARGET_FILE:rsym>)
set_tests_properties(dockerfile_packages dockerfile_lint slurm_scripts slurm_array PROPERTIES
                     LABELS delivery SKIP_RETURN_CODE 77)
set_tests_properties(dockerfile_packages dockerfile_lint slurm_scripts PROPERTIES TIMEOUT 120)
# The array test has its own 240 s wait for the jobs; this is the backstop.
set_tests_properties(slurm_array PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
add_test(NAME docker_runtime COMMAND ${RSYM_BASH} ${RSYM_TOOL_TESTS}/test_docker_runtime.sh $<TARGET_FILE:rsym>)
set_tests_properties(docker_runtime PROPERTIES LABELS delivery SKIP_RETURN_CODE 77 TIMEOUT 300)

# tools/hash-results.py, the bitwise check of result files, on a built-in shape at 1 and 2 threads.
add_test(NAME hash_results COMMAND ${RSYM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_hash_results.sh $<TARGET_FILE:rsym>)
set_tests_properties(hash_results PROPERTIES TIMEOUT 300)

# tools/rsym_results.py, the Python reader, against `rsym export` and h5py on a built-in shape.
add_test(NAME rsym_results COMMAND ${RSYM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_rsym_results.sh $<TARGET_FILE:rsym>)
set_tests_properties(rsym_results PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# Fault tests of the command line (tests/engine/test_faults.sh; docs/FAULTS.md): one CTest
# entry per part; 77 means the part cannot run here (no tmpfs mount, no h5py).
foreach(part disk-full concurrent same-file special signals coarse corrupt)
  add_test(NAME faults_${part}
           COMMAND ${RSYM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_faults.sh ${part} $<TARGET_FILE:rsym>)
  set_tests_properties(faults_${part} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# `rsym view` in headless chromium: the page's self-test against h5py, and a screenshot.
add_test(NAME view_page COMMAND ${RSYM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_view.sh $<TARGET_FILE:rsym>)
set_tests_properties(view_page PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
