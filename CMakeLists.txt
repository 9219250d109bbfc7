# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(wardtone VERSION 1.0.0 DESCRIPTION "Ward's contrast-based scale factor for absolute HDR pictures" LANGUAGES CXX)

set(WARDTONE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(WARDTONE_TOP_LEVEL ON)
endif()

option(WARDTONE_BUILD_TESTS "Build the test suite" ${WARDTONE_TOP_LEVEL})
option(WARDTONE_BUILD_TOOLS "Build the sample generator" ${WARDTONE_TOP_LEVEL})
option(WARDTONE_WERROR "Treat warnings as errors" OFF)
# The benchmarks need Google Benchmark; without it the build goes on without them.
find_package(benchmark 1.7 QUIET CONFIG)
set(WARDTONE_BENCH_DEFAULT OFF)
if(WARDTONE_TOP_LEVEL AND benchmark_FOUND)
  set(WARDTONE_BENCH_DEFAULT ON)
endif()
option(WARDTONE_BUILD_BENCH "Build the benchmarks and their picture generator (Google Benchmark)" ${WARDTONE_BENCH_DEFAULT})
option(WARDTONE_FUZZ "Build the libFuzzer targets (clang; instruments the whole build with ASan and UBSan)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(JPEG REQUIRED)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)

add_library(wardtone_warnings INTERFACE)
target_compile_options(wardtone_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-qual -Wformat=2
  $<$<BOOL:${WARDTONE_WERROR}>:-Werror>)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/wardtone/version.hpp @ONLY)

file(GLOB_RECURSE WARDTONE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(wardtone ${WARDTONE_SOURCES})
add_library(wardtone::wardtone ALIAS wardtone)
target_include_directories(wardtone
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
         $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(wardtone PRIVATE PNG::PNG TIFF::TIFF JPEG::JPEG OpenEXR::OpenEXR TBB::tbb PkgConfig::CAIRO PkgConfig::ISAL nlohmann_json::nlohmann_json fmt::fmt $<BUILD_INTERFACE:wardtone_warnings>)
target_compile_features(wardtone PUBLIC cxx_std_20)

file(GLOB WARDTONE_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.cpp)
add_executable(wardtone_cli ${WARDTONE_APP_SOURCES})
set_target_properties(wardtone_cli PROPERTIES OUTPUT_NAME wardtone)
target_link_libraries(wardtone_cli PRIVATE wardtone::wardtone CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json TBB::tbb wardtone_warnings)

if(WARDTONE_BUILD_TOOLS)
  add_executable(wardtone_make_sample tools/make_sample.cpp)
  target_link_libraries(wardtone_make_sample PRIVATE wardtone::wardtone wardtone_warnings)
endif()

if(WARDTONE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(WARDTONE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(WARDTONE_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS wardtone EXPORT wardtoneTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS wardtone_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/wardtone/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wardtone)
install(EXPORT wardtoneTargets NAMESPACE wardtone:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wardtone)
configure_package_config_file(cmake/wardtoneConfig.cmake.in ${PROJECT_BINARY_DIR}/wardtoneConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wardtone)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wardtoneConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wardtoneConfig.cmake ${PROJECT_BINARY_DIR}/wardtoneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wardtone)
