# SPDX-License-Identifier: MIT
# cmake -DPROGRAM=wardtone -DARGUMENTS="--completion;bash" -DOUTPUT=FILE -P write_documentation.cmake
# Runs the program and keeps what it prints in FILE, failing the build when
# it fails (a shell redirection would not be portable across generators).
get_filename_component(directory ${OUTPUT} DIRECTORY)
file(MAKE_DIRECTORY ${directory})
execute_process(COMMAND ${PROGRAM} ${ARGUMENTS} OUTPUT_FILE ${OUTPUT}.tmp RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  file(REMOVE ${OUTPUT}.tmp)
  message(FATAL_ERROR "${PROGRAM} ${ARGUMENTS} failed: ${result}")
endif()
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
