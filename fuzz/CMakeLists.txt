# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader plus the whole conversion, and the seed
# generator. Configure a separate build folder with CC=clang CXX=clang++
# -DWARDTONE_FUZZ=ON (.ci/fuzz_smoke does).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WARDTONE_FUZZ needs clang and libFuzzer; configure with CC=clang CXX=clang++")
endif()

# The library must carry the same instrumentation as the targets, or the
# fuzzer is blind inside it and ASan misses its bugs. CMake takes a
# directory's CMAKE_CXX_FLAGS as they stand at the end of that directory, so
# setting them in the parent scope reaches every target of the top-level
# folder (the library, the program) and the folders added after this one;
# builds without WARDTONE_FUZZ never come here. -fno-sanitize-recover makes
# UBSan findings abort, which is what the fuzzer counts as a crash.
set(WARDTONE_FUZZ_FLAGS "-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${WARDTONE_FUZZ_FLAGS}")
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS}" PARENT_SCOPE)

foreach(target IN ITEMS radiance pfm openexr tiff pipeline)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  # OpenEXR and src/ for the headers of the readers' internals the harness
  # reaches (exr_detail.hpp includes its neighbours as the library does).
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${target} PRIVATE wardtone::wardtone OpenEXR::OpenEXR wardtone_warnings)
endforeach()

# The seeds come from the test suite's own fixture code, so that they cover
# what the tests cover; those sources need no GoogleTest.
add_library(wardtone_fuzz_fixtures STATIC
  ${PROJECT_SOURCE_DIR}/tests/support/radiance_fixture.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/exr_fixture.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/tiff_files.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/shared_data.cpp)
target_include_directories(wardtone_fuzz_fixtures PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(wardtone_fuzz_fixtures PUBLIC wardtone::wardtone TIFF::TIFF OpenEXR::OpenEXR wardtone_warnings)
target_compile_definitions(wardtone_fuzz_fixtures PRIVATE WARDTONE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE wardtone_fuzz_fixtures wardtone_warnings)

add_custom_target(fuzz_all DEPENDS fuzz_radiance fuzz_pfm fuzz_openexr fuzz_tiff fuzz_pipeline make_seeds)
