# The Python module `sherd` (issue 9): pybind11 and numpy from Debian, built
# for Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise. The
# importable package lands in build/python/sherd/, so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import sherd" works.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(SHERD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(sherd_python MODULE sherd_python.cpp)
set_target_properties(sherd_python PROPERTIES OUTPUT_NAME _sherd LIBRARY_OUTPUT_DIRECTORY ${SHERD_PYTHON_DIR}/sherd)
target_link_libraries(sherd_python PRIVATE sherd::sherd sherd::eval sherd::synth TBB::tbb fmt::fmt
                      nlohmann_json::nlohmann_json sherd_warnings)
# The pure-Python part of the package, copied next to the extension.
file(GLOB SHERD_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sherd/*.py)
foreach(file ${SHERD_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${SHERD_PYTHON_DIR}/sherd/${name} COPYONLY)
endforeach()

if(SHERD_BUILD_TESTS)
  # The pytest suite (python/tests/), run with the interpreter the module is built for.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE SHERD_HAS_PYTEST
                  OUTPUT_QUIET ERROR_QUIET)
  if(SHERD_HAS_PYTEST EQUAL 0)
    add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                        ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_module PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${SHERD_PYTHON_DIR};SHERD_CLI=$<TARGET_FILE:sherd_cli>")
  else()
    message(FATAL_ERROR "SHERD_BUILD_PYTHON with tests needs pytest and numpy for ${Python_EXECUTABLE} (scripts/setup.sh)")
  endif()
endif()

# The example on the real scans, where they are and matplotlib is.
if(SHERD_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/../shared/data/real/brick_part02.obj)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import matplotlib" RESULT_VARIABLE SHERD_HAS_MATPLOTLIB
                  OUTPUT_QUIET ERROR_QUIET)
  if(SHERD_HAS_MATPLOTLIB EQUAL 0)
    add_test(NAME python_example_real_scans
             COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/segment_real_scans.py
                     ${CMAKE_CURRENT_BINARY_DIR}/roughness_plots)
    set_tests_properties(python_example_real_scans PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${SHERD_PYTHON_DIR};SHERD_REAL_DATA=${CMAKE_SOURCE_DIR}/../shared/data/real"
      PASS_REGULAR_EXPRESSION "brick_part02: .* faces, threshold")
  endif()
endif()
