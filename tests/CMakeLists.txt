find_package(GTest REQUIRED)
include(GoogleTest)

# Each suite is its own executable so helpers can build and run one at a time.
set(FLOCKSIM_TEST_SUITES
  test_core
  test_kinematics
  test_world
  test_world2d
  test_sensing
  test_scenario
  test_leader_flocking
  test_method_b_family
  test_method_b_claims
  test_sa_flocking
  test_olfati_saber
  test_olfati_saber_claims
  test_vicsek
  test_vicsek_claims
  test_argos_flocking
  test_argos_flocking_claims
  test_simulation
  test_batch
  test_end_to_end
  test_cli
  test_cli_runs
  test_method_a
  test_method_a_claims
  test_plot
  test_faults
  test_soak
  test_overrides
  test_sweep
  test_fuzz_regressions
  test_swarm_metrics
  test_extra_method
  test_model_json
  test_param_docs
  test_trajectory
  test_vasarhelyi
  test_reynolds
  test_compare
  test_run_metrics
  test_swarmlab_peer
  test_tune
  test_argos_peer
  test_rigid_physics
)
# Suites whose paper-claim tests (gtest suites named *Claims) are discovered
# apart, labelled `claims`: Release-only, test.sh's ASan pass skips them. Each
# claim is its own ctest test, so test_label_counts sees a renamed suite empty
# the label (a --gtest_filter that matches nothing exits 0 in GoogleTest 1.12).
set(FLOCKSIM_CLAIM_SUITES test_vasarhelyi test_reynolds test_compare)
foreach(suite IN LISTS FLOCKSIM_TEST_SUITES)
  # A listed suite whose file is gone is a configure error, not a silently smaller suite.
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}.cpp)
    message(FATAL_ERROR "tests/CMakeLists.txt lists ${suite}, but tests/${suite}.cpp does not exist")
  endif()
  add_executable(${suite} ${suite}.cpp)
  target_link_libraries(${suite} PRIVATE flocksim::flocksim GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${suite} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${suite} PRIVATE
    FLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLOCKSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLOCKSIM_CLI="$<TARGET_FILE:flocksim_cli>")
  target_compile_options(${suite} PRIVATE ${FLOCKSIM_WARNINGS} $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
  # The soak runs 10^6 robot-steps per method: too slow under the sanitizers,
  # whose pass excludes the `soak` label.
  if(suite STREQUAL "test_argos_peer")
    # ARGoS's own recording of its N = 100 run (tests/data/peers/argos/): ~15 s in a Release build.
    gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS peers)
  elseif(suite STREQUAL "test_soak")
    gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS soak)
  elseif(suite STREQUAL "test_tune")
    # TuneCli.* drive pagmo's CMA-ES through the CLI (label `optimiser`: what
    # needs libpagmo at run time; under ASan it needs the asan preset's
    # EIGEN_MALLOC_ALREADY_ALIGNED, docs/tune.md).
    gtest_discover_tests(${suite} TEST_FILTER "-TuneCli.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    gtest_discover_tests(${suite} TEST_FILTER "TuneCli.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS optimiser)
  elseif(suite MATCHES "_claims$")
    # A baseline's paper claims, end to end: Release only (the ASan pass skips `claims`).
    gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS claims)
  elseif(suite IN_LIST FLOCKSIM_CLAIM_SUITES)
    gtest_discover_tests(${suite} TEST_FILTER "-*Claims.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    gtest_discover_tests(${suite} TEST_FILTER "*Claims.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS claims)
  elseif(suite STREQUAL "test_fuzz_regressions")
    # The hang guard of the saved fuzz inputs (the fuzzer's -timeout is 10 s
    # per input): a ctest timeout, not a clock in the test, which runs under
    # ASan next to other suites (ctest -j).
    gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  else()
    gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endforeach()
# Reads SwarmLab's gzipped recordings (tests/data/peers/swarmlab/).
if(TARGET test_swarmlab_peer)
  find_package(ZLIB REQUIRED)
  target_link_libraries(test_swarmlab_peer PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
endif()
target_link_libraries(test_tune PRIVATE nlohmann_json::nlohmann_json)
# Reads trajectory.h5 back through the HDF5 C API.
target_link_libraries(test_trajectory PRIVATE HDF5::HDF5 ZLIB::ZLIB nlohmann_json::nlohmann_json fmt::fmt)
target_link_libraries(test_run_metrics PRIVATE HDF5::HDF5 nlohmann_json::nlohmann_json)
# A method defined in the test sources (tests/extra_method/), linked into its
# suite and into flocksim-extra, the CLI with that method registered.
if(TARGET test_extra_method)
  target_sources(test_extra_method PRIVATE extra_method/straight_line.cpp extra_method/peak_speed.cpp
    extra_method/runaway.cpp)
  add_executable(flocksim_extra ${PROJECT_SOURCE_DIR}/apps/flocksim/main.cpp extra_method/straight_line.cpp
    extra_method/runaway.cpp extra_method/register.cpp)
  target_link_libraries(flocksim_extra PRIVATE flocksim_cli_deps)
  get_target_property(cli_definitions flocksim_cli COMPILE_DEFINITIONS)
  target_compile_definitions(flocksim_extra PRIVATE ${cli_definitions})
  target_compile_definitions(test_extra_method PRIVATE FLOCKSIM_EXTRA_CLI="$<TARGET_FILE:flocksim_extra>")
  target_link_libraries(test_extra_method PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_extra_method flocksim_extra)
endif()
# compare on the test method: the library with straight_line, and flocksim-extra.
if(TARGET test_compare AND TARGET flocksim_extra)
  target_sources(test_compare PRIVATE extra_method/straight_line.cpp)
  target_compile_definitions(test_compare PRIVATE FLOCKSIM_EXTRA_CLI="$<TARGET_FILE:flocksim_extra>")
  target_link_libraries(test_compare PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_compare flocksim_extra)
endif()
# The fuzzer's body (fuzz/exercise_scenario.hpp) replays the saved fuzz inputs.
if(TARGET test_fuzz_regressions)
  target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()
foreach(cli_suite IN ITEMS test_cli test_cli_runs test_plot test_sweep test_tune)
  if(TARGET ${cli_suite})
    add_dependencies(${cli_suite} flocksim_cli)
  endif()
endforeach()

# flocksim-mpi under mpirun: only when it is built (MPI found). Open MPI leaks
# by design under LeakSanitizer, so the sanitizer pass excludes the `mpi` label.
if(TARGET flocksim_mpi AND NOT MPIEXEC_EXECUTABLE)
  message(WARNING "flocksim-mpi is built but no mpiexec was found (Debian: openmpi-bin): test_mpi is not registered")
elseif(TARGET flocksim_mpi)
  add_executable(test_mpi test_mpi.cpp)
  target_link_libraries(test_mpi PRIVATE GTest::gtest GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
  target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_mpi PRIVATE
    FLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLOCKSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FLOCKSIM_CLI="$<TARGET_FILE:flocksim_cli>"
    FLOCKSIM_MPI_CLI="$<TARGET_FILE:flocksim_mpi>"
    FLOCKSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  target_compile_options(test_mpi PRIVATE ${FLOCKSIM_WARNINGS} $<$<BOOL:${FLOCKSIM_WARNINGS_AS_ERRORS}>:-Werror>)
  add_dependencies(test_mpi flocksim_cli flocksim_mpi)
  gtest_discover_tests(test_mpi DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS mpi)
endif()
# docs/cluster.md's batch scripts on a real one-host Slurm cluster (munge,
# slurmctld, two slurmd, all in a temporary directory; tests/cluster/slurm_test.py):
# a sweep, a lost node and resume, two jobs on one DIR, a tune and its lost node. Needs root, slurm-wlm and
# munge (scripts/deps.sh --test); reports itself skipped otherwise, except in CI
# mode (CI=true), where it fails. Label `slurm`: `ctest -LE slurm` leaves it out.
if(TARGET flocksim_mpi AND MPIEXEC_EXECUTABLE)
  add_test(NAME slurm_cluster
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.py
            --build $<TARGET_FILE_DIR:flocksim_mpi> --source ${PROJECT_SOURCE_DIR} --timeout 540)
  set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 600 LABELS slurm SKIP_RETURN_CODE 77
    RESOURCE_LOCK slurm_cluster ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# The figures package (python/flocksim_plot) has its own unittest suite; it runs
# under the system Python, which has Debian's matplotlib, numpy and PyYAML.
add_test(NAME python_plot_tests
  COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/python/tests)
# FLOCKSIM_BIN: test_trajectory_formats.py runs it to write both trajectory formats.
# Python 3.11's unittest exits 0 when it finds no test: that is a failure here.
set_tests_properties(python_plot_tests PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Ran 0 tests"
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;FLOCKSIM_BIN=$<TARGET_FILE:flocksim_cli>")

# The project cites only its own docs: nothing points to the workspace outside a
# clone, and every citation such as "docs/method-a.md §A.3" names a doc and a
# section that exist (issue 23).
add_test(NAME doc_references
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_refs.py ${PROJECT_SOURCE_DIR})
add_test(NAME doc_references_self_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_refs.py --self-test)
set_tests_properties(doc_references doc_references_self_test PROPERTIES TIMEOUT 60 LABELS docs)
# Each tuned compare: entry carries the tune command scripts/tune_worlds.sh's table gives (issue 21).
add_test(NAME tune_worlds_entries COMMAND ${FLOCKSIM_BASH} ${PROJECT_SOURCE_DIR}/scripts/tune_worlds.sh --check)
set_tests_properties(tune_worlds_entries PROPERTIES TIMEOUT 60 LABELS docs)

# The replay viewer in headless Chromium (tests/browser/run.sh builds the
# bundle first). Software WebGL shares the two cores: run it alone.
find_program(FLOCKSIM_BASH bash)
add_test(NAME browser_viewer_tests COMMAND ${FLOCKSIM_BASH} ${PROJECT_SOURCE_DIR}/tests/browser/run.sh)
set_tests_properties(browser_viewer_tests PROPERTIES
  ENVIRONMENT "FLOCKSIM_CLI=$<TARGET_FILE:flocksim_cli>"
  RUN_SERIAL TRUE TIMEOUT 900 LABELS browser)

# Golden summaries: every shipped non-soak scenario, seeds 1-5, must reproduce
# tests/data/golden/ exactly (scripts/golden_check.sh; ~50 s in Release).
# FLOCKSIM_GOLDEN_SEEDS: the recorded seeds checked (the asan preset: 1 only).
set(FLOCKSIM_GOLDEN_SEEDS "1 2 3 4 5" CACHE STRING "seeds test_golden checks")
add_test(NAME test_golden
  COMMAND ${FLOCKSIM_BASH} ${PROJECT_SOURCE_DIR}/scripts/golden_check.sh check --quick
          --bin $<TARGET_FILE:flocksim_cli> --seeds ${FLOCKSIM_GOLDEN_SEEDS})
set_tests_properties(test_golden PROPERTIES TIMEOUT 900 LABELS golden)
# The soak scenarios' goldens (scenarios/stress/soak-*, 6 runs, ~85 s of CPU in
# Release): labelled `soak` too, so the sanitizer pass leaves them out.
add_test(NAME test_golden_stress
  COMMAND ${FLOCKSIM_BASH} ${PROJECT_SOURCE_DIR}/scripts/golden_check.sh check --stress
          --bin $<TARGET_FILE:flocksim_cli> --seeds ${FLOCKSIM_GOLDEN_SEEDS})
set_tests_properties(test_golden_stress PROPERTIES TIMEOUT 900 LABELS "golden;soak")

# The installed prefix, moved, used alone (tests/install/install_test.sh); and
# the Debian package, installed with apt-get (only as root with CI=true,
# otherwise reported as skipped). Both reuse this build tree.
# The third argument says whether the build has the Python module, which the
# installed prefix must then carry; without it CI=true fails the test.
if(TARGET flocksim_python)
  set(FLOCKSIM_INSTALL_TEST_PYTHON python)
else()
  set(FLOCKSIM_INSTALL_TEST_PYTHON no-python)
endif()
add_test(NAME install_test
  COMMAND ${FLOCKSIM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${FLOCKSIM_INSTALL_TEST_PYTHON})
set_tests_properties(install_test PROPERTIES TIMEOUT 600 LABELS install)
add_test(NAME deb_test COMMAND ${FLOCKSIM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(deb_test PROPERTIES TIMEOUT 600 LABELS "install;deb" SKIP_RETURN_CODE 77)

# The Python module flocksim (docs/python.md): its pytest suite and each example
# under /usr/bin/python3, with PYTHONPATH at the build's package directory.
# Label `python`: the ASan pass skips them (the interpreter is not sanitised).
if(TARGET flocksim_python)
  set(FLOCKSIM_PYTEST_ENV "PYTHONPATH=${FLOCKSIM_PYTHON_BUILD_DIR}" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg"
    "FLOCKSIM_CLI=$<TARGET_FILE:flocksim_cli>")
  add_test(NAME python_bindings_tests
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_bindings_tests PROPERTIES TIMEOUT 600 LABELS python ENVIRONMENT "${FLOCKSIM_PYTEST_ENV}")
  foreach(example run_paper_scenario sweep_dataframe python_controller)
    add_test(NAME python_example_${example}
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
        --out ${CMAKE_CURRENT_BINARY_DIR}/python_examples/${example})
    set_tests_properties(python_example_${example} PROPERTIES TIMEOUT 120 LABELS python
      ENVIRONMENT "${FLOCKSIM_PYTEST_ENV}")
  endforeach()
endif()

# Every command and code block of README.md and examples/ as written
# (tests/readme_commands.py): in a temporary checkout whose build/release is
# this build tree, so it needs the whole build (the Python module, the viewer
# bundle, `cmake --install`) as the install test does. Label `python` too: the
# ASan pass skips it.
if(TARGET flocksim_python)
  add_test(NAME readme_commands COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.py
    --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
  set_tests_properties(readme_commands PROPERTIES TIMEOUT 900 LABELS "readme;python")
endif()

# The number of ctest tests under each label may only grow: test_label_counts
# compares `ctest --show-only=json-v1` with tests/data/label_counts.json (a
# renamed gtest suite, a lost TEST_FILTER match or an unregistered part shows as
# a drop). Labels of parts this build leaves out (see the configure summary)
# are named so the check says so instead of failing.
set(FLOCKSIM_ABSENT_LABELS "")
if(NOT TARGET test_mpi)
  list(APPEND FLOCKSIM_ABSENT_LABELS mpi slurm)
endif()
if(NOT TARGET flocksim_python)
  # readme_commands needs the Python module too (it is registered with it).
  list(APPEND FLOCKSIM_ABSENT_LABELS python readme)
endif()
string(REPLACE ";" "," FLOCKSIM_ABSENT_LABELS "${FLOCKSIM_ABSENT_LABELS}")
add_test(NAME test_label_counts
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/label_counts.py --ctest ${CMAKE_CTEST_COMMAND}
          --build ${PROJECT_BINARY_DIR} --minimums ${CMAKE_CURRENT_SOURCE_DIR}/data/label_counts.json
          --absent "${FLOCKSIM_ABSENT_LABELS}")
set_tests_properties(test_label_counts PROPERTIES TIMEOUT 120 LABELS meta)
