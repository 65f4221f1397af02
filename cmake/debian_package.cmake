# The Debian package: `cpack -G DEB` in a build directory writes
# flocksim_<version>_<arch>.deb, installing under /usr the same files as
# `cmake --install` (docs/architecture.md#install-layout).
set(CPACK_PACKAGE_NAME flocksim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "flocking control of robot swarms: simulator, C++ library, figures and replay viewer")
set(CPACK_PACKAGE_CONTACT "flocksim maintainers <flocksim@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the programs link (libyaml-cpp, libfmt, libstdc++, libhdf5 and
# Open MPI for flocksim-mpi when built) become Depends through dpkg-shlibdeps
# (Debian: dpkg-dev); the Python packages run under /usr/bin/python3 and import
# from its dist-packages.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(FLOCKSIM_DEB_PYTHON "python3")
if(FLOCKSIM_PYTHON_VERSION MATCHES "^3\\.([0-9]+)$")
  math(EXPR FLOCKSIM_NEXT_MINOR "${CMAKE_MATCH_1} + 1")
  set(FLOCKSIM_DEB_PYTHON "python3 (>= ${FLOCKSIM_PYTHON_VERSION}), python3 (<< 3.${FLOCKSIM_NEXT_MINOR})")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${FLOCKSIM_DEB_PYTHON}, python3-numpy, python3-matplotlib, python3-yaml, python3-h5py")
# What find_package(flocksim) needs to build against the installed library.
# OpenBLAS: CHOLMOD's BLAS, about 4× faster for λ₂ of large swarms than the reference one (docs/metrics.md#cost).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, libyaml-cpp-dev, libfmt-dev, nlohmann-json3-dev, libopenblas0-serial")
include(CPack)
