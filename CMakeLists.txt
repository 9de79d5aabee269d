cmake_minimum_required(VERSION 3.18)
project(becca VERSION 0.1.0 DESCRIPTION "S-Learning (Rohrer) in C++ with Python bindings" LANGUAGES CXX)

# Options carry the project prefix and default from whether this is the top-level project,
# so a parent project that add_subdirectory()s us gets only the libraries.
option(BECCA_BUILD_TESTS "Build the C++ unit tests (GoogleTest, run with ctest)" ${PROJECT_IS_TOP_LEVEL})
option(BECCA_BUILD_BENCHMARKS "Build the C++ benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(BECCA_BUILD_PYTHON "Build the pybind11 extension module becca_cpp._core" OFF)
option(BECCA_INSTALL "Generate install rules for headers, libraries and the CMake package" ${PROJECT_IS_TOP_LEVEL})
set(BECCA_SANITIZERS "" CACHE STRING "Semicolon-separated sanitizers to build with, e.g. 'address;undefined'")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(BECCA_SANITIZERS)
  list(JOIN BECCA_SANITIZERS "," _becca_san)
  add_compile_options(-fsanitize=${_becca_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_becca_san})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Debian's libode-dev ships ode.pc; its build is double precision (dDOUBLE in ode/precision.h).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_subdirectory(cpp)

if(BECCA_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
endif()

if(BECCA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(BECCA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(BECCA_INSTALL AND NOT SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY cpp/include/becca DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
  install(TARGETS becca_core becca_arm becca_agent EXPORT beccaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT beccaTargets NAMESPACE becca:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/becca COMPONENT devel)
  configure_package_config_file(cmake/becca-config.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/becca-config.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/becca)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/becca-config-version.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/becca-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/becca-config-version.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/becca COMPONENT devel)
endif()
