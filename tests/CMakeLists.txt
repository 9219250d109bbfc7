# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# The tests and support files that need a codec which the build may leave out
# (WARDTONE_WITH_*). A file that needs several is listed under each: it stays
# out while any of them is off. Mixed files (the CLI's format round trips,
# the format table, the crashers) go out whole until they are split.
set(WARDTONE_TESTS_NEEDING_OPENEXR
  support/exr_fixture.cpp            # writes EXR files with OpenEXR itself
  formats/openexr_reader_test.cpp
  formats/openexr_writer_test.cpp
  formats/exr_half_test.cpp          # the kept HALF picture's conversion (formats/openexr/exr_half)
  formats/crashers_test.cpp          # fuzz_harness.hpp: the EXR reader's internals, exr_fixture
  formats/format_table_test.cpp      # detects EXR, maps .exr / "openexr"
  convert/convert_test.cpp           # converts to out.exr, lists exr among the formats
  cli/cli_formats_test.cpp           # reads the CLI's .exr output back with openexr::open_reader
  cli/cli_streaming_memory_test.cpp  # writes its big EXR with openexr::make_writer
  cli/cli_threads_test.cpp           # compares out.exr across thread counts
  cli/cli_lazy_modules_test.cpp)     # opens the OpenEXR module
set(WARDTONE_TESTS_NEEDING_TIFF
  support/tiff_files.cpp             # libtiff itself
  formats/tiff_reader_test.cpp
  formats/tiff_writer_test.cpp
  formats/crashers_test.cpp          # replays the tiff target
  formats/format_table_test.cpp      # detects TIFF, maps .tif / "tiff"
  convert/convert_test.cpp           # out.tif, the list of formats
  cli/cli_formats_test.cpp           # out.tif
  cli/cli_threads_test.cpp           # out.tif
  cli/cli_lazy_modules_test.cpp)     # opens the TIFF module
set(WARDTONE_TESTS_NEEDING_JPEG
  support/jpeg_decode.cpp            # libjpeg itself
  formats/jpeg_writer_test.cpp
  formats/format_table_test.cpp      # maps .jpg / "jpeg"
  convert/convert_test.cpp           # out.jpg, JPEG settings, the list of formats
  cli/cli_formats_test.cpp           # out.jpg
  cli/cli_threads_test.cpp)          # out.jpg
set(WARDTONE_TESTS_NEEDING_CAIRO
  pipeline/false_color_test.cpp      # the legend's labels and unit, their layout and pixels
  cli/cli_lazy_modules_test.cpp)     # opens the cairo module
set(WARDTONE_TESTS_NEEDING_AVIF
  formats/avif_writer_test.cpp       # avifdec round trips
  formats/format_table_test.cpp      # lists avif among the formats
  cli/cli_formats_test.cpp           # out.avif, the list of formats
  cli/cli_lazy_modules_test.cpp)     # opens the AVIF module
set(WARDTONE_TESTS_NEEDING_JXL
  formats/jxl_writer_test.cpp        # djxl round trips, libjxl's decoder for the colour encoding
  formats/format_table_test.cpp      # lists jxl among the formats
  cli/cli_formats_test.cpp           # out.jxl, the list of formats
  cli/cli_lazy_modules_test.cpp)     # opens the JPEG XL module

file(GLOB WARDTONE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
file(GLOB_RECURSE WARDTONE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(WARDTONE_TEST_CODEC_LIBRARIES)
foreach(codec IN ITEMS OPENEXR TIFF JPEG CAIRO AVIF JXL)
  foreach(file IN LISTS WARDTONE_TESTS_NEEDING_${codec})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
      message(AUTHOR_WARNING "tests/CMakeLists.txt: WARDTONE_TESTS_NEEDING_${codec} names ${file}, which is gone")
    endif()
  endforeach()
  if(WARDTONE_WITH_${codec})
    continue()
  endif()
  list(TRANSFORM WARDTONE_TESTS_NEEDING_${codec} PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE left_out)
  list(REMOVE_ITEM WARDTONE_TEST_SUPPORT ${left_out})
  list(REMOVE_ITEM WARDTONE_TEST_SOURCES ${left_out})
  list(JOIN WARDTONE_TESTS_NEEDING_${codec} ", " left_out)
  message(STATUS "wardtone tests: WARDTONE_WITH_${codec} is off; left out: ${left_out}")
endforeach()
if(WARDTONE_WITH_TIFF)
  list(APPEND WARDTONE_TEST_CODEC_LIBRARIES TIFF::TIFF)
endif()
if(WARDTONE_WITH_JPEG)
  list(APPEND WARDTONE_TEST_CODEC_LIBRARIES JPEG::JPEG)
endif()
if(WARDTONE_WITH_OPENEXR)
  list(APPEND WARDTONE_TEST_CODEC_LIBRARIES OpenEXR::OpenEXR)
endif()
# Little CMS checks the displays' profiles; libjxl's decoder reads the colour encoding back.
list(APPEND WARDTONE_TEST_CODEC_LIBRARIES PkgConfig::LCMS2)
if(WARDTONE_WITH_JXL)
  list(APPEND WARDTONE_TEST_CODEC_LIBRARIES PkgConfig::JXL)
endif()

add_library(wardtone_test_support STATIC ${WARDTONE_TEST_SUPPORT})
# The tests also see the private headers under src/ (white-box tests of internals).
target_include_directories(wardtone_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(wardtone_test_support PUBLIC wardtone::wardtone fmt::fmt GTest::gtest PNG::PNG TBB::tbb
  ${WARDTONE_TEST_CODEC_LIBRARIES} nlohmann_json::nlohmann_json wardtone_warnings)
target_compile_definitions(wardtone_test_support PUBLIC
  WARDTONE_EXECUTABLE="$<TARGET_FILE:wardtone_cli>"
  WARDTONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WARDTONE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

add_executable(wardtone_tests ${WARDTONE_TEST_SOURCES})
# The kept HALF picture's conversion lives in the OpenEXR module of a shared
# build, which nothing links; its test compiles it in.
if(WARDTONE_CODEC_MODULES AND WARDTONE_WITH_OPENEXR)
  target_sources(wardtone_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/formats/openexr/exr_half.cpp)
endif()
target_link_libraries(wardtone_tests PRIVATE wardtone_test_support GTest::gtest_main)
add_dependencies(wardtone_tests wardtone_cli wardtone_documentation)
gtest_discover_tests(wardtone_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The installed package as a consumer sees it: installs this build into a
# temporary prefix, then builds tests/consumer/ against it with
# find_package(wardtone) and with pkg-config, and runs both.
find_program(WARDTONE_BASH bash)
if(WARDTONE_BASH)
  add_test(NAME install_consumer
    COMMAND ${WARDTONE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer PROPERTIES
    LABELS install
    TIMEOUT 600
    ENVIRONMENT "WARDTONE_CMAKE=${CMAKE_COMMAND};WARDTONE_CONFIG=$<CONFIG>;WARDTONE_CXX=${CMAKE_CXX_COMPILER};WARDTONE_CXX_FLAGS=${CMAKE_CXX_FLAGS};WARDTONE_LIBDIR=${CMAKE_INSTALL_LIBDIR};WARDTONE_SHARED=$<BOOL:${WARDTONE_SHARED}>;WARDTONE_VERSION=${PROJECT_VERSION}")
endif()

# The viewer page in headless Chromium, driven by Node's test runner with
# puppeteer-core (tests/viewer; `npm ci` there first). Skipped when node,
# the npm packages or chromium are missing.
if(WARDTONE_BASH)
  add_test(NAME viewer_browser
    COMMAND ${WARDTONE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/run_tests.sh $<TARGET_FILE:wardtone_cli>
            ${PROJECT_SOURCE_DIR}/sample/daylit_room.hdr ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
  set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS browser)
endif()
# The page's math modules in Node alone; needs node, not the npm packages.
find_program(WARDTONE_NODE node)
if(WARDTONE_NODE)
  add_test(NAME viewer_math COMMAND ${WARDTONE_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_math.test.js)
endif()
