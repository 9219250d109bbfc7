# SPDX-License-Identifier: MIT
# The tiled sample is shared by the micro-benchmarks and the generator of the
# end-to-end script's pictures.
add_library(wardtone_bench_scene STATIC tiled_scene.cpp openexr_frame.cpp)
target_include_directories(wardtone_bench_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wardtone_bench_scene PUBLIC wardtone::wardtone PRIVATE OpenEXR::OpenEXR fmt::fmt wardtone_warnings)
target_compile_definitions(wardtone_bench_scene PRIVATE WARDTONE_BENCH_SAMPLE="${PROJECT_SOURCE_DIR}/sample/daylit_room.hdr")

add_executable(wardtone_make_bench_picture make_bench_picture.cpp)
target_link_libraries(wardtone_make_bench_picture PRIVATE wardtone_bench_scene fmt::fmt wardtone_warnings)

# Renderer-like OpenEXR frames for bench/sequence_vs_ffmpeg.sh.
add_executable(wardtone_make_bench_frames make_bench_frames.cpp)
target_link_libraries(wardtone_make_bench_frames PRIVATE wardtone_bench_scene fmt::fmt wardtone_warnings)

add_executable(wardtone_bench
  main.cpp workload.cpp decoder_inputs.cpp
  decode_bench.cpp statistics_bench.cpp mapping_bench.cpp display_bench.cpp encode_bench.cpp pipeline_bench.cpp
  false_color_bench.cpp
  reduction_bench.cpp)
# The false-colour writer is internal (src/pipeline), as the tests see it.
target_include_directories(wardtone_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(wardtone_bench PRIVATE wardtone_bench_scene benchmark::benchmark TBB::tbb
  OpenEXR::OpenEXR TIFF::TIFF fmt::fmt wardtone_warnings)
add_dependencies(wardtone_bench wardtone_modules)

# The libvips peer of end_to_end.sh, where libvips-dev is installed.
pkg_check_modules(VIPS QUIET IMPORTED_TARGET vips)
if(VIPS_FOUND)
  enable_language(C)
  add_executable(wardtone_vips_peer vips_peer.c)
  # wardtone_warnings holds C++-only flags.
  target_compile_options(wardtone_vips_peer PRIVATE -Wall -Wextra $<$<BOOL:${WARDTONE_WERROR}>:-Werror>)
  target_link_libraries(wardtone_vips_peer PRIVATE PkgConfig::VIPS)
else()
  message(STATUS "wardtone: libvips not found; bench/end_to_end.sh runs without its libvips peer")
endif()

if(WARDTONE_BUILD_TESTS)
  # Every benchmark once on a tiny picture, so that none can rot; no timing is checked.
  add_test(NAME bench_smoke COMMAND wardtone_bench --benchmark_min_time=0.001)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 60
    ENVIRONMENT "WARDTONE_BENCH_WIDTH=64;WARDTONE_BENCH_HEIGHT=32")
  # The sequence comparison once on tiny frames, so that it cannot rot.
  add_test(NAME bench_sequence_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sequence_vs_ffmpeg.sh
    --build ${PROJECT_BINARY_DIR} --frames 2 --size 64x32 --runs 1)
  set_tests_properties(bench_sequence_smoke PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "throughput is [0-9.]+× ffmpeg's")
endif()
