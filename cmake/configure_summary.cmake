# The configure summary: every optional part, built or not and why, printed at
# the end of every configure and written to <build>/flocksim_parts.txt (one
# "part yes|no reason" line each), which scripts/test.sh reads in CI mode to
# fail when a part CI must test is missing.

set(_parts "")
set(_lines "")
macro(_part name built reason)
  if(${built})
    set(_state yes)
    set(_shown "built")
  else()
    set(_state no)
    set(_shown "NOT built")
  endif()
  string(APPEND _parts "${name} ${_state} ${reason}\n")
  string(LENGTH "${name}" _len)
  math(EXPR _pad "10 - ${_len}")
  string(REPEAT " " ${_pad} _spaces)
  string(APPEND _lines "\n  ${name}${_spaces}${_shown}: ${reason}")
endmacro()

# flocksim-mpi and test_mpi.
if(FLOCKSIM_WITH_MPI AND FLOCKSIM_BUILD_TESTS AND NOT MPIEXEC_EXECUTABLE)
  _part(mpi FALSE "flocksim-mpi is built, but no mpiexec was found, so test_mpi is not registered (Debian: openmpi-bin)")
elseif(FLOCKSIM_WITH_MPI)
  _part(mpi TRUE "flocksim-mpi (MPI ${MPI_CXX_VERSION}); test_mpi under ${MPIEXEC_EXECUTABLE}, label mpi")
elseif(MPI_CXX_FOUND)
  _part(mpi FALSE "FLOCKSIM_BUILD_MPI=${FLOCKSIM_BUILD_MPI} although MPI was found (-DFLOCKSIM_BUILD_MPI=AUTO builds it)")
else()
  _part(mpi FALSE "no MPI found (Debian: apt-get install libopenmpi-dev openmpi-bin), so no flocksim-mpi and no test_mpi")
endif()

# The Python module, its pytest suite and examples.
if(FLOCKSIM_WITH_PYTHON)
  _part(python TRUE "module flocksim (pybind11 ${pybind11_VERSION}, Python ${Python3_VERSION}); pytest suite and examples, label python")
elseif(pybind11_FOUND)
  _part(python FALSE "FLOCKSIM_BUILD_PYTHON=${FLOCKSIM_BUILD_PYTHON} although pybind11 was found (-DFLOCKSIM_BUILD_PYTHON=AUTO builds it)")
elseif(NOT Python3_FOUND)
  _part(python FALSE "no Python 3 with its development files (Debian: apt-get install python3-dev), so no module, pytest suite or examples")
else()
  _part(python FALSE "no pybind11 found (Debian: apt-get install pybind11-dev), so no module, pytest suite or examples")
endif()

# `flocksim tune` (pagmo2's CMA-ES) and test_tune's end-to-end tests.
if(FLOCKSIM_WITH_TUNE)
  _part(tune TRUE "flocksim tune with pagmo2 ${Pagmo_VERSION} (CMA-ES, docs/tune.md)")
else()
  _part(tune FALSE "no pagmo2 found (Debian: apt-get install libpagmo-dev), so `flocksim tune` only says so and test_tune skips")
endif()

# HDF5 is not optional (trajectory.h5): find_package(HDF5 REQUIRED) above.
_part(hdf5 TRUE "required: trajectory.h5 through the HDF5 C API (HDF5 ${HDF5_VERSION})")
# Chipmunk is not optional either (world.physics: rigid): find_library(chipmunk REQUIRED).
_part(chipmunk TRUE "required: world.physics: rigid through Chipmunk ${CHIPMUNK_VERSION} (${CHIPMUNK_LIBRARY})")
# CHOLMOD too (λ₂'s shift-invert factor); its speed is its BLAS's (docs/metrics.md#cost).
_part(cholmod TRUE "required: lambda2 of large swarms through CHOLMOD (${CHOLMOD_LIBRARY}); fastest with OpenBLAS as libblas.so.3 (Debian: libopenblas0-serial)")

# The viewer bundle is built by viewer/build.sh (Node.js), not by CMake.
find_program(FLOCKSIM_NODE node)
if(EXISTS ${FLOCKSIM_VIEWER_BUNDLE})
  _part(viewer TRUE "viewer/dist/viewer.js is there (viewer/build.sh rebuilds it; flocksim view and the install embed it)")
elseif(FLOCKSIM_NODE)
  _part(viewer FALSE "viewer/dist/viewer.js is not built yet: bash viewer/build.sh (scripts/build.sh runs it)")
else()
  _part(viewer FALSE "no viewer/dist/viewer.js and no node to build it (Debian: apt-get install nodejs npm)")
endif()

# The browser tests in headless Chromium (label browser).
if(NOT FLOCKSIM_BUILD_TESTS)
  _part(browser FALSE "FLOCKSIM_BUILD_TESTS=OFF")
elseif(NOT FLOCKSIM_NODE OR NOT EXISTS /usr/bin/chromium)
  _part(browser FALSE "browser_viewer_tests is registered but will fail: it needs node and /usr/bin/chromium (Debian: apt-get install nodejs chromium)")
else()
  _part(browser TRUE "browser_viewer_tests in headless Chromium, label browser")
endif()

if(FLOCKSIM_BUILD_FUZZERS)
  _part(fuzz TRUE "libFuzzer target fuzz_scenario (scripts/fuzz.sh)")
else()
  _part(fuzz FALSE "FLOCKSIM_BUILD_FUZZERS=OFF: the fuzzer needs clang and is the `fuzz` preset (scripts/fuzz.sh); test_fuzz_regressions replays its saved inputs here")
endif()

if(FLOCKSIM_BUILD_BENCHMARKS)
  _part(bench TRUE "flocksim_bench (Google Benchmark)")
else()
  _part(bench FALSE "FLOCKSIM_BUILD_BENCHMARKS=OFF")
endif()

if(FLOCKSIM_BUILD_TESTS)
  _part(tests TRUE "GoogleTest suites, goldens, install test (the Debian package test runs only as root with CI=true)")
else()
  _part(tests FALSE "FLOCKSIM_BUILD_TESTS=OFF")
endif()

file(WRITE ${CMAKE_BINARY_DIR}/flocksim_parts.txt "${_parts}")
message(STATUS "flocksim configure summary (also in ${CMAKE_BINARY_DIR}/flocksim_parts.txt):${_lines}")
