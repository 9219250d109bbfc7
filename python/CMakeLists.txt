# SPDX-License-Identifier: MIT
# The Python package: the extension _wardtone and the pure-Python files,
# laid out as the package in ${CMAKE_BINARY_DIR}/python/wardtone so that the
# tests (and a user, with PYTHONPATH) import the build as it is.
pybind11_add_module(_wardtone MODULE NO_EXTRAS src/module.cpp src/array_io.cpp)
# src/ for the report (pipeline/report.hpp), which Mapping.to_dict() reuses.
target_include_directories(_wardtone PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(_wardtone PRIVATE wardtone::wardtone nlohmann_json::nlohmann_json wardtone_warnings)
add_dependencies(_wardtone wardtone_modules)
set(WARDTONE_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/wardtone)
set_target_properties(_wardtone PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${WARDTONE_PYTHON_PACKAGE})
if(WARDTONE_SHARED)
  set_target_properties(_wardtone PROPERTIES INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
endif()

set(WARDTONE_PYTHON_FILES __init__.py dask.py __init__.pyi dask.pyi py.typed)
foreach(file IN LISTS WARDTONE_PYTHON_FILES)
  configure_file(wardtone/${file} ${WARDTONE_PYTHON_PACKAGE}/${file} COPYONLY)
endforeach()

# `cmake --install build --component python` puts the package into the
# interpreter's site-packages (or WARDTONE_PYTHON_INSTALL_DIR); the plain install (and the consumer test that
# installs into a temporary prefix) leaves it out.
set(WARDTONE_PYTHON_INSTALL_DIR "${Python_SITEARCH}" CACHE PATH "Where cmake --install puts the wardtone package")
install(TARGETS _wardtone LIBRARY DESTINATION ${WARDTONE_PYTHON_INSTALL_DIR}/wardtone COMPONENT python EXCLUDE_FROM_ALL)
list(TRANSFORM WARDTONE_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/wardtone/ OUTPUT_VARIABLE WARDTONE_PYTHON_SOURCES)
install(FILES ${WARDTONE_PYTHON_SOURCES} DESTINATION ${WARDTONE_PYTHON_INSTALL_DIR}/wardtone COMPONENT python EXCLUDE_FROM_ALL)

if(WARDTONE_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_tests PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WARDTONE_EXECUTABLE=$<TARGET_FILE:wardtone_cli>;WARDTONE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
