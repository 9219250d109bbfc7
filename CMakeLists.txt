# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(wardtone VERSION 1.0.0 DESCRIPTION "Ward's contrast-based scale factor for absolute HDR pictures" LANGUAGES CXX)

set(WARDTONE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(WARDTONE_TOP_LEVEL ON)
endif()

# Shared by default when built on its own; inside another project the parent's
# BUILD_SHARED_LIBS decides.
if(WARDTONE_TOP_LEVEL)
  option(BUILD_SHARED_LIBS "Build libwardtone as a shared library (OFF: a static archive)" ON)
endif()
option(WARDTONE_BUILD_TESTS "Build the test suite" ${WARDTONE_TOP_LEVEL})
option(WARDTONE_BUILD_TOOLS "Build the sample generator" ${WARDTONE_TOP_LEVEL})
option(WARDTONE_WERROR "Treat warnings as errors" OFF)
# The codecs whose libraries may be left out. OFF leaves the codec's sources
# out of the library and skips its package; <wardtone/config.hpp> says which
# are in. Without cairo the false-colour legend has its colour band and tick
# marks but no text.
option(WARDTONE_WITH_OPENEXR "Read and write OpenEXR (OpenEXR 3)" ON)
option(WARDTONE_WITH_TIFF "Read and write TIFF (libtiff)" ON)
option(WARDTONE_WITH_JPEG "Write JPEG (libjpeg)" ON)
option(WARDTONE_WITH_CAIRO "Label the false-colour legend with text (cairo)" ON)
option(WARDTONE_WITH_AVIF "Write AVIF, 8/10/12-bit with CICP (libavif)" ON)
option(WARDTONE_WITH_JXL "Write JPEG XL with its colour encoding (libjxl)" ON)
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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
if(WARDTONE_WITH_TIFF)
  find_package(TIFF REQUIRED)
endif()
if(WARDTONE_WITH_JPEG)
  find_package(JPEG REQUIRED)
endif()
if(WARDTONE_WITH_OPENEXR)
  find_package(OpenEXR 3 REQUIRED CONFIG)
endif()
find_package(TBB REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
if(WARDTONE_WITH_CAIRO)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
endif()
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
# Little CMS makes the displays' ICC profiles (and reads measured monitors').
pkg_check_modules(LCMS2 REQUIRED IMPORTED_TARGET lcms2)
if(WARDTONE_WITH_AVIF)
  pkg_check_modules(AVIF REQUIRED IMPORTED_TARGET libavif)
endif()
if(WARDTONE_WITH_JXL)
  pkg_check_modules(JXL REQUIRED IMPORTED_TARGET libjxl)
endif()
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)

add_library(wardtone_warnings INTERFACE)
target_compile_options(wardtone_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-qual -Wformat=2
  $<$<BOOL:${WARDTONE_WERROR}>:-Werror>)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/wardtone/version.hpp @ONLY)
# libtiff, OpenEXR, libavif, libjxl and cairo bring some 55 shared libraries
# that every run would load and relocate before main() (12 to 17 ms), though
# few runs use them. A shared build puts their code in modules opened on
# first use (src/modules/module_loader.hpp); a static one links them in, and
# so does a fuzzing build: libFuzzer takes the coverage counters of what is
# loaded at its start, and a reader opened later would be fuzzed blind.
set(WARDTONE_CODEC_MODULES_BY_DEFAULT OFF)
if(BUILD_SHARED_LIBS AND NOT WARDTONE_FUZZ)
  set(WARDTONE_CODEC_MODULES_BY_DEFAULT ON)
endif()
option(WARDTONE_CODEC_MODULES "Put the codecs' code in modules opened on first use (a shared build)"
  ${WARDTONE_CODEC_MODULES_BY_DEFAULT})
if(WARDTONE_CODEC_MODULES AND NOT BUILD_SHARED_LIBS)
  message(FATAL_ERROR "WARDTONE_CODEC_MODULES needs a shared library (BUILD_SHARED_LIBS=ON)")
endif()
configure_file(cmake/config.hpp.in ${PROJECT_BINARY_DIR}/generated/wardtone/config.hpp @ONLY)

# The library: every source under src/ but those of the codecs left out.
file(GLOB_RECURSE WARDTONE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
foreach(codec IN ITEMS openexr tiff jpeg avif jxl)
  string(TOUPPER ${codec} CODEC)
  if(NOT WARDTONE_WITH_${CODEC})
    file(GLOB_RECURSE WARDTONE_LEFT_OUT CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/formats/${codec}/*.cpp)
    if(WARDTONE_LEFT_OUT)
      list(REMOVE_ITEM WARDTONE_SOURCES ${WARDTONE_LEFT_OUT})
    endif()
  endif()
endforeach()
# The false-colour legend: with cairo its labels, without it
# false_color_legend_plain.cpp (the same functions, no text).
if(WARDTONE_WITH_CAIRO)
  list(REMOVE_ITEM WARDTONE_SOURCES ${PROJECT_SOURCE_DIR}/src/pipeline/false_color_legend_plain.cpp)
else()
  list(REMOVE_ITEM WARDTONE_SOURCES ${PROJECT_SOURCE_DIR}/src/pipeline/false_color_legend.cpp
    ${PROJECT_SOURCE_DIR}/src/pipeline/false_color_legend_text.cpp)
endif()
# TIFF and OpenEXR are read and written only by some runs, and their
# libraries (libtiff with six codecs, OpenEXR with Imath, Iex, IlmThread)
# took 2.4 ms of every start.
set(WARDTONE_MODULE_SOURCES_tiff ${PROJECT_SOURCE_DIR}/src/formats/tiff/tiff_client.cpp
  ${PROJECT_SOURCE_DIR}/src/formats/tiff/tiff_reader.cpp ${PROJECT_SOURCE_DIR}/src/formats/tiff/tiff_writer.cpp)
file(GLOB WARDTONE_MODULE_SOURCES_openexr CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/formats/openexr/exr_*.cpp)
set(WARDTONE_MODULE_SOURCES_avif ${PROJECT_SOURCE_DIR}/src/formats/avif/avif_writer.cpp)
set(WARDTONE_MODULE_SOURCES_jxl ${PROJECT_SOURCE_DIR}/src/formats/jxl/jxl_writer.cpp)
set(WARDTONE_MODULE_SOURCES_cairo ${PROJECT_SOURCE_DIR}/src/pipeline/false_color_legend.cpp)
set(WARDTONE_MODULE_LIBRARY_tiff TIFF::TIFF)
set(WARDTONE_MODULE_LIBRARY_openexr OpenEXR::OpenEXR)
set(WARDTONE_MODULE_LIBRARY_avif PkgConfig::AVIF)
set(WARDTONE_MODULE_LIBRARY_jxl PkgConfig::JXL)
set(WARDTONE_MODULE_LIBRARY_cairo PkgConfig::CAIRO)
# The modules to build, or else the libraries the library links itself.
set(WARDTONE_MODULES)
set(WARDTONE_LINKED_MODULE_LIBRARIES)
foreach(module IN ITEMS tiff openexr avif jxl cairo)
  string(TOUPPER ${module} MODULE)
  if(NOT WARDTONE_WITH_${MODULE})
    continue()
  endif()
  if(WARDTONE_CODEC_MODULES)
    list(APPEND WARDTONE_MODULES ${module})
    list(REMOVE_ITEM WARDTONE_SOURCES ${WARDTONE_MODULE_SOURCES_${module}})
  else()
    list(APPEND WARDTONE_LINKED_MODULE_LIBRARIES ${WARDTONE_MODULE_LIBRARY_${module}})
    list(REMOVE_ITEM WARDTONE_SOURCES ${PROJECT_SOURCE_DIR}/src/formats/${module}/${module}_loader.cpp)
  endif()
endforeach()
if(NOT WARDTONE_CODEC_MODULES)
  list(REMOVE_ITEM WARDTONE_SOURCES ${PROJECT_SOURCE_DIR}/src/modules/module_loader.cpp)
endif()

# STATIC or SHARED as BUILD_SHARED_LIBS says. Default symbol visibility: the
# public API is what include/ declares, and the tests, fuzzers and benchmarks
# still reach the internals under src/ through the shared library.
add_library(wardtone ${WARDTONE_SOURCES})
add_library(wardtone::wardtone ALIAS wardtone)
# The viewer page's HTML, CSS and JavaScript, compiled in.
include(cmake/viewer_assets.cmake)
set_target_properties(wardtone PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME wardtone)
# Position-independent code lets GCC assume any exported function may be
# replaced at load time, so it stops inlining and specialising calls between
# the library's own functions: the statistics pass lost a sixth of its speed.
# Nothing interposes on wardtone's symbols, so the library says so.
target_compile_options(wardtone PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
# No fused multiply-adds anywhere: the vector kernels match their scalar
# code bit for bit, operation for operation, and a contraction on either
# side (AVX-512's target has FMA, and so has every target of a build with
# -march=x86-64-v3 or native) would round differently and change codes.
target_compile_options(wardtone PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
target_include_directories(wardtone
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Every dependency is private: the public headers use only the standard
# library. A static archive still carries them into its exported target as
# link-only entries, which wardtoneConfig.cmake finds; the header-only
# nlohmann_json is needed to compile the library and never by a consumer.
target_link_libraries(wardtone PRIVATE PNG::PNG ZLIB::ZLIB TBB::tbb PkgConfig::ISAL fmt::fmt
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:wardtone_warnings>)
if(WARDTONE_WITH_JPEG)
  target_link_libraries(wardtone PRIVATE JPEG::JPEG)
endif()
target_link_libraries(wardtone PRIVATE PkgConfig::LCMS2 ${WARDTONE_LINKED_MODULE_LIBRARIES})
# Whatever runs the library depends on this target, so that a build of it
# alone (cmake --build --target wardtone_cli) has the modules beside it.
add_custom_target(wardtone_modules)
foreach(module IN LISTS WARDTONE_MODULES)
  # Named with the version: a module holds C++ types of this very build.
  add_library(wardtone_${module} MODULE ${WARDTONE_MODULE_SOURCES_${module}})
  set_target_properties(wardtone_${module} PROPERTIES OUTPUT_NAME wardtone_${module}-${PROJECT_VERSION}
    LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:wardtone>)
  target_compile_definitions(wardtone_${module} PRIVATE WARDTONE_IN_MODULE=1)
  target_compile_options(wardtone_${module} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition -ffp-contract=off>)
  target_include_directories(wardtone_${module} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(wardtone_${module} PRIVATE wardtone ${WARDTONE_MODULE_LIBRARY_${module}} fmt::fmt wardtone_warnings)
  add_dependencies(wardtone_modules wardtone_${module})
  install(TARGETS wardtone_${module} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
target_compile_features(wardtone PUBLIC cxx_std_20)

get_target_property(WARDTONE_LIBRARY_TYPE wardtone TYPE)
if(WARDTONE_LIBRARY_TYPE STREQUAL "SHARED_LIBRARY")
  set(WARDTONE_SHARED ON)
else()
  set(WARDTONE_SHARED OFF)
endif()

file(GLOB WARDTONE_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.cpp)
add_executable(wardtone_cli ${WARDTONE_APP_SOURCES})
set_target_properties(wardtone_cli PROPERTIES OUTPUT_NAME wardtone)
add_dependencies(wardtone_cli wardtone_modules)
target_link_libraries(wardtone_cli PRIVATE wardtone::wardtone CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json TBB::tbb wardtone_warnings)
if(WARDTONE_SHARED)
  # The build tree's RPATH is CMake's own; the installed program finds the
  # library relative to itself, wherever the prefix is.
  file(RELATIVE_PATH WARDTONE_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(wardtone_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${WARDTONE_BIN_TO_LIB}")
endif()

# The man page and the shell completions: written at build time by the
# program from the option table that drives --help (app/documentation.hpp).
set(WARDTONE_DOCUMENTATION_DIR ${PROJECT_BINARY_DIR}/documentation)
set(WARDTONE_DOCUMENTATION_FILES)
foreach(document IN ITEMS "wardtone.1:--help-man" "wardtone.bash:--completion;bash" "_wardtone:--completion;zsh"
                          "wardtone.fish:--completion;fish")
  string(REPLACE ":" ";" document "${document}")
  list(POP_FRONT document file)
  add_custom_command(OUTPUT ${WARDTONE_DOCUMENTATION_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:wardtone_cli> "-DARGUMENTS=${document}"
            -DOUTPUT=${WARDTONE_DOCUMENTATION_DIR}/${file} -P ${PROJECT_SOURCE_DIR}/cmake/write_documentation.cmake
    DEPENDS wardtone_cli ${PROJECT_SOURCE_DIR}/cmake/write_documentation.cmake
    COMMENT "wardtone ${document}: ${file}"
    VERBATIM)
  list(APPEND WARDTONE_DOCUMENTATION_FILES ${WARDTONE_DOCUMENTATION_DIR}/${file})
endforeach()
add_custom_target(wardtone_documentation ALL DEPENDS ${WARDTONE_DOCUMENTATION_FILES})
install(FILES ${WARDTONE_DOCUMENTATION_DIR}/wardtone.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${WARDTONE_DOCUMENTATION_DIR}/wardtone.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME wardtone)
install(FILES ${WARDTONE_DOCUMENTATION_DIR}/_wardtone DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)
install(FILES ${WARDTONE_DOCUMENTATION_DIR}/wardtone.fish DESTINATION ${CMAKE_INSTALL_DATADIR}/fish/vendor_completions.d)

if(WARDTONE_BUILD_TOOLS)
  add_executable(wardtone_make_sample tools/make_sample.cpp)
  target_link_libraries(wardtone_make_sample PRIVATE wardtone::wardtone wardtone_warnings)
  # docs/adaptation_step.svg: the temporal models beside CIE 88's curve.
  add_executable(wardtone_plot_adaptation tools/plot_adaptation.cpp)
  target_link_libraries(wardtone_plot_adaptation PRIVATE wardtone::wardtone fmt::fmt wardtone_warnings)
endif()

# The fuzzers and the benchmarks exercise every reader, so they need every codec.
set(WARDTONE_ALL_CODECS OFF)
if(WARDTONE_WITH_OPENEXR AND WARDTONE_WITH_TIFF AND WARDTONE_WITH_JPEG)
  set(WARDTONE_ALL_CODECS ON)
endif()

if(WARDTONE_FUZZ)
  if(NOT WARDTONE_ALL_CODECS)
    message(FATAL_ERROR "WARDTONE_FUZZ needs WARDTONE_WITH_OPENEXR, WARDTONE_WITH_TIFF and WARDTONE_WITH_JPEG")
  endif()
  add_subdirectory(fuzz)
endif()

if(WARDTONE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Python bindings (python/, docs/PYTHON.md): on when pybind11 is found, for
# Debian's interpreter unless told otherwise (its numpy, pytest and Dask are
# Debian packages).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
option(WARDTONE_PYTHON "Build the Python module (pybind11)" ${pybind11_FOUND})
if(WARDTONE_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "WARDTONE_PYTHON needs pybind11 (Debian: pybind11-dev python3-pybind11) and python3-dev")
  endif()
  add_subdirectory(python)
endif()

if(WARDTONE_BUILD_BENCH AND NOT WARDTONE_ALL_CODECS)
  message(STATUS "wardtone: the benchmarks need every codec; left out")
elseif(WARDTONE_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

# API documentation of include/: `cmake --build BUILD --target docs` writes
# BUILD/docs/html when Doxygen is installed (wardtone_docs inside another
# project, whose own target may be called docs). Not part of the default build.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(WARDTONE_DOCS_TARGET docs)
  if(NOT WARDTONE_TOP_LEVEL)
    set(WARDTONE_DOCS_TARGET wardtone_docs)
  endif()
  configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  add_custom_target(${WARDTONE_DOCS_TARGET}
    COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/docs/Doxyfile
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/docs
    COMMENT "Doxygen: the API documentation in ${PROJECT_BINARY_DIR}/docs/html"
    VERBATIM)
endif()

# Installation: the library, its headers, the CMake package (wardtone::wardtone)
# and a pkg-config file.
set(WARDTONE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wardtone)
install(TARGETS wardtone EXPORT wardtoneTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS wardtone_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/wardtone/version.hpp ${PROJECT_BINARY_DIR}/generated/wardtone/config.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wardtone)
install(EXPORT wardtoneTargets NAMESPACE wardtone:: DESTINATION ${WARDTONE_CMAKE_DIR})
configure_package_config_file(cmake/wardtoneConfig.cmake.in ${PROJECT_BINARY_DIR}/wardtoneConfig.cmake
  INSTALL_DESTINATION ${WARDTONE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wardtoneConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wardtoneConfig.cmake ${PROJECT_BINARY_DIR}/wardtoneConfigVersion.cmake
  DESTINATION ${WARDTONE_CMAKE_DIR})

# wardtone.pc, relocatable (the prefix is found from the file's own folder).
# For the static archive, Requires.private names the pkg-config modules of the
# private dependencies this build uses (`pkg-config --static`), and a
# dependency without a module goes into Libs.private as plain flags. The
# shared library carries its dependencies itself (DT_NEEDED) and its headers
# need none of theirs, so its wardtone.pc requires nothing: pkg-config would
# otherwise insist on every dependency's development files being installed
# and add their include folders to every consumer's flags.
set(WARDTONE_PC_REQUIRES_PRIVATE "")
set(WARDTONE_PC_LIBS_PRIVATE "")
function(wardtone_pc_dependency module)
  if(WARDTONE_SHARED)
    return()
  endif()
  pkg_check_modules(WARDTONE_PC_${module} QUIET ${module})
  if(WARDTONE_PC_${module}_FOUND)
    set(WARDTONE_PC_REQUIRES_PRIVATE "${WARDTONE_PC_REQUIRES_PRIVATE} ${module}" PARENT_SCOPE)
  else()
    set(WARDTONE_PC_LIBS_PRIVATE "${WARDTONE_PC_LIBS_PRIVATE} ${ARGN}" PARENT_SCOPE)
  endif()
endfunction()
wardtone_pc_dependency(libpng -lpng)
wardtone_pc_dependency(zlib -lz)
wardtone_pc_dependency(libisal -lisal)
wardtone_pc_dependency(tbb -ltbb)
wardtone_pc_dependency(fmt -lfmt)
if(WARDTONE_WITH_TIFF)
  wardtone_pc_dependency(libtiff-4 -ltiff)
endif()
if(WARDTONE_WITH_JPEG)
  wardtone_pc_dependency(libjpeg -ljpeg)
endif()
if(WARDTONE_WITH_OPENEXR)
  wardtone_pc_dependency(OpenEXR -lOpenEXR -lOpenEXRCore -lIex -lIlmThread)
endif()
if(WARDTONE_WITH_CAIRO)
  wardtone_pc_dependency(cairo -lcairo)
endif()
wardtone_pc_dependency(lcms2 -llcms2)
if(WARDTONE_WITH_AVIF)
  wardtone_pc_dependency(libavif -lavif)
endif()
if(WARDTONE_WITH_JXL)
  wardtone_pc_dependency(libjxl -ljxl)
endif()
string(STRIP "${WARDTONE_PC_REQUIRES_PRIVATE}" WARDTONE_PC_REQUIRES_PRIVATE)
string(STRIP "${WARDTONE_PC_LIBS_PRIVATE}" WARDTONE_PC_LIBS_PRIVATE)
set(WARDTONE_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(WARDTONE_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH WARDTONE_PC_PREFIX /prefix/${WARDTONE_PC_DIR} /prefix)
  string(REGEX REPLACE "/$" "" WARDTONE_PC_PREFIX "${WARDTONE_PC_PREFIX}")
  set(WARDTONE_PC_PREFIX "\${pcfiledir}/${WARDTONE_PC_PREFIX}")
endif()
set(WARDTONE_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(WARDTONE_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
endif()
set(WARDTONE_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(WARDTONE_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(cmake/wardtone.pc.in ${PROJECT_BINARY_DIR}/wardtone.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/wardtone.pc DESTINATION ${WARDTONE_PC_DIR})
