# The Python module ltmc (ctypes over the C APIs of libltmc and libltmc_enc): its sources copied
# into BUILD/python/ltmc/ whenever they change, beside a generated _library_paths.py that names the
# libraries this build made, so that `PYTHONPATH=BUILD/python python3 -c 'import ltmc'` works.
set(LTMC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB ltmc_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ltmc/*.py)
set(ltmc_python_copies "")
foreach(source ${ltmc_python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${LTMC_PYTHON_DIR}/ltmc/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${LTMC_PYTHON_DIR}/ltmc/${name}
                     DEPENDS ${source}
                     COMMENT "Copying ${name} into python/ltmc" VERBATIM)
  list(APPEND ltmc_python_copies ${LTMC_PYTHON_DIR}/ltmc/${name})
endforeach()

# The encoder library joins once its target exists (issue 22); until then, ENCODER is None and
# the module looks for it in its folder and on the system only.
set(ltmc_python_encoder "None")
if(TARGET ltmc_enc)
  set(ltmc_python_encoder "r'$<TARGET_FILE:ltmc_enc>'")
endif()
file(GENERATE OUTPUT ${LTMC_PYTHON_DIR}/ltmc/_library_paths.py
     CONTENT "# Written by CMake (apps/python/CMakeLists.txt): the libraries of the build this copy of ltmc is in.\nDECODER = r'$<TARGET_FILE:ltmc>'\nENCODER = ${ltmc_python_encoder}\n")

add_custom_target(ltmc_python ALL DEPENDS ${ltmc_python_copies})
add_dependencies(ltmc_python ltmc)
if(TARGET ltmc_enc)
  add_dependencies(ltmc_python ltmc_enc)
endif()
