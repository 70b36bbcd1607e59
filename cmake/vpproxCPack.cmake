# SPDX-License-Identifier: GPL-2.0-or-later
# Debian package of the installed tree: `cpack -G DEB` in the build folder (or --config
# <build>/CPackConfig.cmake). The dependencies are the Debian packages a user of the installed
# headers, libraries and tools needs (scripts/setup.sh installs them for a build).
set(CPACK_PACKAGE_NAME "visp-proximity")
set(CPACK_PACKAGE_VENDOR "visp_proximity developers")
set(CPACK_PACKAGE_CONTACT "visp_proximity developers <visp-proximity@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Proximity-based control as a ViSP extension, and a simulated Franka Panda (Thomas & Chaumette, RA-L 2023)")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
# GPL-2.0-or-later: LICENSE (the text) and a Debian copyright file in <prefix>/share/doc/visp_proximity.
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_RESOURCE_FILE_README "${PROJECT_SOURCE_DIR}/README.md")
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The headers and CMake package need the -dev packages of the public dependencies; the static
# simulator library also needs Bullet and yaml-cpp at link time; the tools read YAML with yaml-cpp.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libvisp-dev (>= 3.5), libeigen3-dev (>= 3.3), libopencv-dev, libbullet-dev, libbullet-extras-dev, libyaml-cpp-dev, pkg-config")
# libjs-mathjax: the formulas of the API documentation (share/doc/visp_proximity/html) when it was built.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-matplotlib, python3-numpy, openmpi-bin, libjs-mathjax")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # dpkg-shlibdeps adds the tools' shared-library packages
include(CPack)
