cmake_minimum_required(VERSION 3.25)
project(flocksim VERSION 0.1.0 LANGUAGES CXX)

set(FLOCKSIM_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(FLOCKSIM_TOP_LEVEL ON)
endif()

if(FLOCKSIM_TOP_LEVEL)
  option(FLOCKSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
  option(FLOCKSIM_BUILD_BENCHMARKS "Build the Google Benchmark target" ON)
  option(FLOCKSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
  option(FLOCKSIM_BUILD_FUZZERS "Build the libFuzzer targets (clang only, see docs/fuzzing.md)" OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# Header-only sparse eigen-solver for λ₂ of large swarms (src/metrics/connectivity.cpp).
find_package(Spectra REQUIRED)
# Its shift-invert step factors L − σI with CHOLMOD's supernodal Cholesky
# (SuiteSparse; Debian: libsuitesparse-dev), whose dense kernels are BLAS: with
# OpenBLAS (libopenblas0-serial) about 4× faster than Eigen's simplicial LDLᵀ at
# N = 10⁴ (docs/metrics.md#cost). Debian's SuiteSparse 5 ships no CMake file.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION ${CHOLMOD_LIBRARY})
# trajectory.h5 (src/io/trajectory_hdf5.cpp), through the HDF5 C API (Debian: libhdf5-dev).
# FindHDF5 probes the HDF5 compiler wrapper with a C test program.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
# world.physics: rigid (src/world/rigid_world.cpp) steps Chipmunk 7, the 2D engine
# of ARGoS's dynamics2d. Debian's libchipmunk-dev ships neither a CMake nor a
# pkg-config file, so the header and library are found directly.
find_path(CHIPMUNK_INCLUDE_DIR chipmunk/chipmunk.h REQUIRED)
find_library(CHIPMUNK_LIBRARY chipmunk REQUIRED)
file(STRINGS ${CHIPMUNK_INCLUDE_DIR}/chipmunk/chipmunk.h _cp_version REGEX "#define CP_VERSION_(MAJOR|MINOR|RELEASE) ")
string(REGEX REPLACE "[^0-9;]" "" _cp_version "${_cp_version}")
string(REPLACE ";" "." CHIPMUNK_VERSION "${_cp_version}")
add_library(Chipmunk::Chipmunk UNKNOWN IMPORTED)
set_target_properties(Chipmunk::Chipmunk PROPERTIES IMPORTED_LOCATION ${CHIPMUNK_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${CHIPMUNK_INCLUDE_DIR})
# CRC-32 of the finished trajectory.h5, its checksum record (Debian: zlib1g-dev, which libhdf5-dev needs).
find_package(ZLIB REQUIRED)

# The install layout (docs/architecture.md#install-layout). Installed programs
# find their data relative to their own directory, so a prefix can be moved.
include(GNUInstallDirs)
set(FLOCKSIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/flocksim)
# Where /usr/bin/python3 finds modules under /usr and /usr/local on Debian.
set(FLOCKSIM_PYTHON_VERSION 3)
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
    OUTPUT_VARIABLE FLOCKSIM_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(FLOCKSIM_INSTALL_PYTHONDIR "lib/python${FLOCKSIM_PYTHON_VERSION}/dist-packages" CACHE STRING
  "Install directory of the Python packages (flocksim, flocksim_plot, flocksim_view), relative to the prefix")
function(flocksim_from_bindir out path)
  file(RELATIVE_PATH rel ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${path})
  set(${out} ${rel} PARENT_SCOPE)
endfunction()
flocksim_from_bindir(FLOCKSIM_REL_SCENARIOS ${FLOCKSIM_INSTALL_DATADIR}/scenarios)
flocksim_from_bindir(FLOCKSIM_REL_PYTHON ${FLOCKSIM_INSTALL_PYTHONDIR})
flocksim_from_bindir(FLOCKSIM_REL_VIEWER ${FLOCKSIM_INSTALL_DATADIR}/viewer/viewer.js)
set(FLOCKSIM_CLI_PATHS
  FLOCKSIM_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python"
  FLOCKSIM_INSTALLED_PYTHON_DIR="${FLOCKSIM_REL_PYTHON}"
  FLOCKSIM_VIEWER_JS="${CMAKE_CURRENT_SOURCE_DIR}/viewer/dist/viewer.js"
  FLOCKSIM_INSTALLED_VIEWER_JS="${FLOCKSIM_REL_VIEWER}")

# The build's fingerprint (flocksim/build.hpp): regenerated whenever a library
# source or header changes, so cell files of a changed flocksim are refused.
file(GLOB_RECURSE FLOCKSIM_FINGERPRINTED CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" FLOCKSIM_BUILD_TYPE_UPPER)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/build_fingerprint.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build_fingerprint.cpp
    -DVERSION=${PROJECT_VERSION}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${FLOCKSIM_BUILD_TYPE_UPPER}}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_fingerprint.cmake
  DEPENDS ${FLOCKSIM_FINGERPRINTED} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_fingerprint.cmake
  COMMENT "flocksim build fingerprint"
  VERBATIM)

add_library(flocksim
  src/core/rng.cpp
  src/core/data_paths.cpp
  src/world/world.cpp
  src/world/worker_pool.cpp
  src/world/shapes/sphere.cpp
  src/world/shapes/box.cpp
  src/world/shapes/circle.cpp
  src/world/shapes/convex_polygon.cpp
  src/world/shapes/plane.cpp
  src/world/shapes/cylinder.cpp
  src/core/spatial_grid.cpp
  src/sensing/sensing.cpp
  src/sensing/light.cpp
  src/sensing/medium.cpp
  src/world/simulation.cpp
  src/world/point_kinematics.cpp
  src/methods/registry.cpp
  src/core/params.cpp
  src/core/suggest.cpp
  src/world/unicycle.cpp
  src/world/rigid_world.cpp
  src/scenario/scenario.cpp
  src/scenario/yaml_fields.cpp
  src/scenario/schema.cpp
  src/scenario/engine_params.cpp
  src/scenario/world_section.cpp
  src/scenario/faults_section.cpp
  src/scenario/metrics_section.cpp
  src/scenario/robots_section.cpp
  src/scenario/method_section.cpp
  src/scenario/compare_section.cpp
  src/scenario/compare_world.cpp
  src/world/deployment.cpp
  src/core/errors.cpp
  src/scenario/overrides.cpp
  src/batch/batch.cpp
  src/batch/statistics.cpp
  src/batch/sweep.cpp
  src/batch/compare.cpp
  src/batch/objective.cpp
  src/batch/tune_spec.cpp
  src/batch/run_codec.cpp
  src/io/output.cpp
  src/io/dir_lock.cpp
  src/io/trajectory_hdf5.cpp
  src/io/model_json.cpp
  src/io/param_tables.cpp
  src/metrics/link_graph.cpp
  src/metrics/connectivity.cpp
  src/metrics/swarm_metrics.cpp
  src/metrics/run_metrics.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/build_fingerprint.cpp
)
add_library(flocksim::flocksim ALIAS flocksim)

# `flocksim tune` (docs/tune.md): pagmo2's CMA-ES (Debian: libpagmo-dev). Without
# it the command says how to get it; everything else is built as before.
# pagmo lives in a module of its own, flocksim_cmaes.so, which the first tune
# loads (src/batch/cmaes.hpp): linked into flocksim, libpagmo's static
# initialisers were 70 % of every command's process start (docs/performance.md).
find_package(Pagmo QUIET)
set(FLOCKSIM_WITH_TUNE OFF)
if(Pagmo_FOUND)
  set(FLOCKSIM_WITH_TUNE ON)
  target_sources(flocksim PRIVATE src/batch/tune.cpp src/batch/cmaes_loader.cpp)
  target_link_libraries(flocksim PRIVATE ${CMAKE_DL_LIBS})
  set_source_files_properties(src/batch/tune_spec.cpp PROPERTIES COMPILE_DEFINITIONS FLOCKSIM_WITH_TUNE)
  add_library(flocksim_cmaes MODULE src/batch/cmaes_pagmo.cpp)
  # Beside the executables (build tree), in lib/flocksim/ (installed): cmaes_loader.cpp looks in both.
  set_target_properties(flocksim_cmaes PROPERTIES PREFIX "" OUTPUT_NAME flocksim_cmaes
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_include_directories(flocksim_cmaes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(flocksim_cmaes PRIVATE Pagmo::pagmo)
  # Whatever runs a tune needs the module built.
  add_dependencies(flocksim flocksim_cmaes)
  set(FLOCKSIM_INSTALL_CMAESDIR ${CMAKE_INSTALL_LIBDIR}/flocksim)
  flocksim_from_bindir(FLOCKSIM_REL_CMAES ${FLOCKSIM_INSTALL_CMAESDIR})
  set_source_files_properties(src/batch/cmaes_loader.cpp PROPERTIES COMPILE_DEFINITIONS
    "FLOCKSIM_INSTALLED_CMAES_DIR=\"${FLOCKSIM_REL_CMAES}\"")
  install(TARGETS flocksim_cmaes LIBRARY DESTINATION ${FLOCKSIM_INSTALL_CMAESDIR})
endif()

# One line per method: its folder src/methods/<name>/ holds all of it, and
# src/methods/<name>/method.cpp defines `MethodInfo <name>_method()`. The list
# becomes build/generated/methods.cpp, the registry's built-in entries, in this order.
set(FLOCKSIM_METHODS "")
function(flocksim_add_method name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/methods/${name}/*.cpp)
  target_sources(flocksim PRIVATE ${sources})
  set(FLOCKSIM_METHODS ${FLOCKSIM_METHODS} ${name} PARENT_SCOPE)
endfunction()
flocksim_add_method(leader_flocking)
flocksim_add_method(sa_flocking)
flocksim_add_method(olfati_saber)
flocksim_add_method(vicsek)
flocksim_add_method(reynolds)
flocksim_add_method(vasarhelyi)
flocksim_add_method(argos_flocking)
set(FLOCKSIM_METHODS_CPP "// Generated by CMakeLists.txt from its flocksim_add_method() lines.\n#include \"flocksim/registry.hpp\"\nnamespace flocksim {\n")
foreach(m IN LISTS FLOCKSIM_METHODS)
  string(APPEND FLOCKSIM_METHODS_CPP "MethodInfo ${m}_method();\n")
endforeach()
string(APPEND FLOCKSIM_METHODS_CPP "std::vector<MethodInfo> builtin_methods() {\n  std::vector<MethodInfo> m;\n")
foreach(m IN LISTS FLOCKSIM_METHODS)
  string(APPEND FLOCKSIM_METHODS_CPP "  m.push_back(${m}_method());\n")
endforeach()
string(APPEND FLOCKSIM_METHODS_CPP "  return m;\n}\n}  // namespace flocksim\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/methods.cpp CONTENT "${FLOCKSIM_METHODS_CPP}")
target_sources(flocksim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/methods.cpp)
# Method A's enclosure of V_α is a loop of polynomials that must vectorise: no errno from sqrt,
# no trapping compares (its selects). Its results carry their own error bound (alpha_enclosure.hpp).
set_source_files_properties(src/methods/sa_flocking/alpha_enclosure.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
# Only the λ₂ solver includes CHOLMOD's headers (their directory also holds SuiteSparse's other headers).
set_source_files_properties(src/metrics/connectivity.cpp PROPERTIES INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
# Method folders hold their public headers: "methods/<name>/<header>.hpp".
target_include_directories(flocksim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:include>
  $<INSTALL_INTERFACE:include/flocksim>)
target_link_libraries(flocksim
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json fmt::fmt Threads::Threads Spectra::Spectra SuiteSparse::CHOLMOD
    HDF5::HDF5 Chipmunk::Chipmunk ZLIB::ZLIB)
# Designated initialisers that leave defaulted members out (ParamDoc, FigureInfo)
# are the idiom here; GCC 12's -Wextra still reports them (fixed in GCC 13). GCC
# 12's -Wrestrict reports std::string concatenation inside libstdc++ (GCC PR 105329).
set(FLOCKSIM_WARNINGS -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-missing-field-initializers> $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
target_compile_options(flocksim PRIVATE ${FLOCKSIM_WARNINGS}
  $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
if(TARGET flocksim_cmaes)
  target_compile_options(flocksim_cmaes PRIVATE ${FLOCKSIM_WARNINGS} $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
endif()
set_target_properties(flocksim PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Only data_paths.cpp carries the tree's paths, so every other object is the
# same in any checkout of the same sources (and a compiler cache can share it).
set_source_files_properties(src/core/data_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "FLOCKSIM_SCENARIO_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/scenarios\";FLOCKSIM_INSTALLED_SCENARIO_DIR=\"${FLOCKSIM_REL_SCENARIOS}\"")

# What every build of apps/flocksim/main.cpp links besides the library: the CLI
# keeps OpenMP serial (main.cpp), since only CHOLMOD, under λ₂, uses it.
add_library(flocksim_cli_deps INTERFACE)
target_link_libraries(flocksim_cli_deps INTERFACE flocksim CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(flocksim_cli_deps INTERFACE OpenMP::OpenMP_CXX)
  target_compile_definitions(flocksim_cli_deps INTERFACE FLOCKSIM_SERIAL_OPENMP=1)
endif()

add_executable(flocksim_cli apps/flocksim/main.cpp)
set_target_properties(flocksim_cli PROPERTIES OUTPUT_NAME flocksim)
target_link_libraries(flocksim_cli PRIVATE flocksim_cli_deps)
target_compile_definitions(flocksim_cli PRIVATE ${FLOCKSIM_CLI_PATHS})
target_compile_options(flocksim_cli PRIVATE ${FLOCKSIM_WARNINGS}
  $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)

# flocksim-mpi: the same CLI, whose sweep and mc run over the ranks of an MPI
# job (docs/cluster.md). Built when an MPI library is found (Debian: libopenmpi-dev).
# Optional parts are AUTO by default: decided again at every configure, so a
# tree configured before MPI (or pybind11) was installed builds the part once it
# is. Only an explicit ON or OFF is the user's choice and kept; the configure
# summary at the end says what is built and why not.
function(flocksim_part_option var doc)
  set(${var} AUTO CACHE STRING "${doc}: AUTO (when found), ON or OFF")
  set_property(CACHE ${var} PROPERTY STRINGS AUTO ON OFF)
endfunction()
function(flocksim_resolve_part var found out)
  if("${${var}}" STREQUAL "AUTO")
    set(${out} ${${found}} PARENT_SCOPE)
  elseif(${var})
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()
set(FLOCKSIM_WITH_MPI OFF)
if(FLOCKSIM_TOP_LEVEL)
  find_package(MPI COMPONENTS CXX QUIET)
  flocksim_part_option(FLOCKSIM_BUILD_MPI "Build flocksim-mpi (needs MPI, e.g. Open MPI)")
  flocksim_resolve_part(FLOCKSIM_BUILD_MPI MPI_CXX_FOUND FLOCKSIM_WITH_MPI)
endif()
if(FLOCKSIM_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "FLOCKSIM_BUILD_MPI is ON but no MPI was found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  add_executable(flocksim_mpi apps/flocksim/main.cpp src/mpi/mpi_driver.cpp)
  set_target_properties(flocksim_mpi PROPERTIES OUTPUT_NAME flocksim-mpi)
  target_include_directories(flocksim_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/mpi)
  target_link_libraries(flocksim_mpi PRIVATE flocksim_cli_deps MPI::MPI_CXX Threads::Threads)
  target_compile_definitions(flocksim_mpi PRIVATE FLOCKSIM_MPI ${FLOCKSIM_CLI_PATHS})
  target_compile_options(flocksim_mpi PRIVATE ${FLOCKSIM_WARNINGS}
    $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

# The Python module `flocksim` (docs/python.md): the extension _flocksim and the
# package python/flocksim/ around it, assembled in build/python/flocksim/.
set(FLOCKSIM_WITH_PYTHON OFF)
if(FLOCKSIM_TOP_LEVEL)
  if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
  endif()
  flocksim_part_option(FLOCKSIM_BUILD_PYTHON "Build the Python module flocksim (needs pybind11: apt-get install pybind11-dev)")
  flocksim_resolve_part(FLOCKSIM_BUILD_PYTHON pybind11_FOUND FLOCKSIM_WITH_PYTHON)
endif()
if(FLOCKSIM_WITH_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "FLOCKSIM_BUILD_PYTHON is ON but pybind11 was not found (Debian: apt-get install pybind11-dev python3-dev)")
  endif()
  set(FLOCKSIM_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/python)
  pybind11_add_module(flocksim_python MODULE
    python/_flocksim/module.cpp
    python/_flocksim/scenario_bindings.cpp
    python/_flocksim/simulation_bindings.cpp
    python/_flocksim/batch_bindings.cpp
    python/_flocksim/observation.cpp
    python/_flocksim/py_controller.cpp
    python/_flocksim/parallel_env.cpp)
  set_target_properties(flocksim_python PROPERTIES OUTPUT_NAME _flocksim
    LIBRARY_OUTPUT_DIRECTORY ${FLOCKSIM_PYTHON_BUILD_DIR}/flocksim)
  target_link_libraries(flocksim_python PRIVATE flocksim fmt::fmt)
  target_compile_options(flocksim_python PRIVATE ${FLOCKSIM_WARNINGS}
    $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
  # The package's Python files next to the extension, copied on every build.
  add_custom_target(flocksim_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/python/flocksim ${FLOCKSIM_PYTHON_BUILD_DIR}/flocksim
    COMMENT "flocksim Python package files")
  add_dependencies(flocksim_python flocksim_python_files)
  install(TARGETS flocksim_python LIBRARY DESTINATION ${FLOCKSIM_INSTALL_PYTHONDIR}/flocksim)
  install(DIRECTORY python/flocksim DESTINATION ${FLOCKSIM_INSTALL_PYTHONDIR} PATTERN __pycache__ EXCLUDE)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS flocksim flocksim_cli EXPORT flocksimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET flocksim_mpi)
  install(TARGETS flocksim_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY include/flocksim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/methods DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flocksim FILES_MATCHING PATTERN "*.hpp")
install(EXPORT flocksimTargets NAMESPACE flocksim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flocksim)
get_target_property(FLOCKSIM_LIBRARY_TYPE flocksim TYPE)
configure_package_config_file(cmake/flocksimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flocksimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flocksim
  PATH_VARS FLOCKSIM_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flocksimConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flocksimConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/flocksimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flocksim)
install(DIRECTORY scenarios DESTINATION ${FLOCKSIM_INSTALL_DATADIR})
install(DIRECTORY python/flocksim_common python/flocksim_plot python/flocksim_view
  DESTINATION ${FLOCKSIM_INSTALL_PYTHONDIR}
  PATTERN __pycache__ EXCLUDE)
# The viewer bundle is built by viewer/build.sh (Node.js), not by CMake.
set(FLOCKSIM_VIEWER_BUNDLE ${CMAKE_CURRENT_SOURCE_DIR}/viewer/dist/viewer.js)
install(CODE "if(NOT EXISTS \"${FLOCKSIM_VIEWER_BUNDLE}\")
  message(WARNING \"${FLOCKSIM_VIEWER_BUNDLE} is missing (build it with viewer/build.sh): the installed flocksim view will not work\")
endif()")
install(FILES ${FLOCKSIM_VIEWER_BUNDLE} DESTINATION ${FLOCKSIM_INSTALL_DATADIR}/viewer OPTIONAL)
include(cmake/debian_package.cmake)

if(FLOCKSIM_TOP_LEVEL AND FLOCKSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLOCKSIM_TOP_LEVEL AND FLOCKSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(FLOCKSIM_TOP_LEVEL AND FLOCKSIM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(FLOCKSIM_TOP_LEVEL)
  include(cmake/configure_summary.cmake)
endif()
