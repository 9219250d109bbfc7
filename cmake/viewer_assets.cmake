# SPDX-License-Identifier: MIT
# The viewer page's web sources, compiled into the library (see
# embed_viewer_assets.cmake); rebuilt whenever one of them changes.
file(GLOB WARDTONE_VIEWER_WEB CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/viewer/web/*.html
     ${PROJECT_SOURCE_DIR}/src/viewer/web/*.css ${PROJECT_SOURCE_DIR}/src/viewer/web/*.js)
list(SORT WARDTONE_VIEWER_WEB)
# "|" between the names: a ";" list would split into several arguments.
list(JOIN WARDTONE_VIEWER_WEB "|" WARDTONE_VIEWER_WEB_ARGUMENT)
set(WARDTONE_VIEWER_ASSETS_CPP ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
add_custom_command(
  OUTPUT ${WARDTONE_VIEWER_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${WARDTONE_VIEWER_ASSETS_CPP}" "-DINPUTS=${WARDTONE_VIEWER_WEB_ARGUMENT}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_viewer_assets.cmake
  DEPENDS ${WARDTONE_VIEWER_WEB} ${PROJECT_SOURCE_DIR}/cmake/embed_viewer_assets.cmake
  COMMENT "Embedding the viewer page's web sources"
  VERBATIM)
target_sources(wardtone PRIVATE ${WARDTONE_VIEWER_ASSETS_CPP})
