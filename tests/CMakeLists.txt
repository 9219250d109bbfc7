# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB WARDTONE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(wardtone_test_support STATIC ${WARDTONE_TEST_SUPPORT})
target_include_directories(wardtone_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wardtone_test_support PUBLIC wardtone::wardtone fmt::fmt GTest::gtest PNG::PNG TIFF::TIFF JPEG::JPEG OpenEXR::OpenEXR nlohmann_json::nlohmann_json wardtone_warnings)
target_compile_definitions(wardtone_test_support PUBLIC
  WARDTONE_EXECUTABLE="$<TARGET_FILE:wardtone_cli>"
  WARDTONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WARDTONE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

file(GLOB_RECURSE WARDTONE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(wardtone_tests ${WARDTONE_TEST_SOURCES})
target_link_libraries(wardtone_tests PRIVATE wardtone_test_support GTest::gtest_main)
add_dependencies(wardtone_tests wardtone_cli)
gtest_discover_tests(wardtone_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
