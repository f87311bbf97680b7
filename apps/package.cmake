# A Debian package of qpath (cpack -G DEB in the build folder, or `make package`): the tools,
# the shared library, the headers and CMake package, share/qpath, man pages and completions,
# under /usr. Dependencies: the shared libraries' packages, found by dpkg-shlibdeps, and gnuplot
# for --plot (recommended).
set(CPACK_PACKAGE_NAME qpath)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "qpath developers <qpath@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Multirotor paths: compile, check against the vehicle, simulate the closed loop")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "pathc compiles turn-command scripts into curvature-continuous paths (solving free values "
    "through gates), pathcheck checks them against a vehicle and derives the design velocity, "
    "pathsim flies them in closed loop; CSV, MCAP and ROS 2 bag output; libqpath for C++.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
# For building against libqpath (find_package or pkg-config): the public headers use these.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libfmt-dev")
set(CPACK_GENERATOR DEB)
include(CPack)
