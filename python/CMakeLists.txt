# python/: the `stickslip` Python module (docs/python.md), built only where pybind11 and the Python
# development files are found (Debian: pybind11-dev, python3-dev); the CLI builds without them.
# Debian's /usr/bin/python3 is preferred (its numpy, pytest and matplotlib are Debian's): another
# python3 first on PATH (pyenv, a venv) would otherwise be found first.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the stickslip module is built for")
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(stickslip_python_found OFF)
if(Python_FOUND AND pybind11_FOUND)
  set(stickslip_python_found ON)
endif()
# AUTO (the default): built when found, so a configure before the packages were installed does not
# leave it off for good; ON: required; OFF: not built.
set(STICKSLIP_BUILD_PYTHON AUTO CACHE STRING "Build the stickslip Python module: AUTO (when pybind11-dev and python3-dev are found), ON, OFF")
set_property(CACHE STICKSLIP_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(STICKSLIP_BUILD_PYTHON STREQUAL "OFF" OR (STICKSLIP_BUILD_PYTHON STREQUAL "AUTO" AND NOT stickslip_python_found))
  if(stickslip_python_found)
    message(STATUS "stickslip: Python module not built (STICKSLIP_BUILD_PYTHON=OFF)")
  else()
    message(STATUS "stickslip: Python module not built: pybind11 (pybind11-dev) or the Python development files "
                   "(python3-dev) not found; bash scripts/setup.sh installs them")
  endif()
  return()
endif()
if(NOT stickslip_python_found)
  message(FATAL_ERROR "STICKSLIP_BUILD_PYTHON=ON needs Python ${Python_EXECUTABLE} with its development files and "
                      "pybind11 (Debian: python3-dev pybind11-dev; bash scripts/setup.sh)")
endif()
message(STATUS "stickslip: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

# The package as Python imports it: build/<preset>/python/stickslip/{__init__.py,_core*.so}.
pybind11_add_module(stickslip_python NO_EXTRAS module.cpp arguments.cpp)  # NO_EXTRAS: no LTO (its false -Wrestrict), no strip
set_target_properties(stickslip_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/stickslip)
target_include_directories(stickslip_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickslip_python PRIVATE stickslip_app)
# The static libraries the module links go into a shared object: position-independent, and still
# inlined within each library as the executable's are (no interposition of their own functions).
foreach(lib stickslip_app stickslip_bulk_io stickslip_bed stickslip_soft stickslip_event stickslip_run stickslip_sampling
            stickslip_scene stickslip_tables stickslip_calibration stickslip_impact stickslip_contact)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
configure_file(stickslip/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/stickslip/__init__.py COPYONLY)
configure_file(stickslip/run.py ${CMAKE_CURRENT_BINARY_DIR}/stickslip/run.py COPYONLY)

# The Python tests (pytest, against the stickslip executable) and the worked example of
# docs/python.md, run by ctest with the interpreter the module was built for.
if(STICKSLIP_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE stickslip_pytest_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT stickslip_pytest_rc EQUAL 0)
    message(WARNING "stickslip: ${Python_EXECUTABLE} lacks numpy or pytest (Debian: python3-numpy python3-pytest; "
                    "bash scripts/setup.sh): the Python tests are not registered")
    return()
  endif()
  set(stickslip_python_env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
      STICKSLIP_BINARY=$<TARGET_FILE:stickslip> STICKSLIP_SOURCE_DIR=${PROJECT_SOURCE_DIR})
  if(STICKSLIP_SANITIZE)
    # The interpreter is not instrumented: the sanitizers' runtime is loaded before it, with the C++
    # runtime (the python binary does not link it, and ASan's __cxa_throw interceptor needs it at
    # start), and the interpreter's own allocations kept until exit are not reported as leaks.
    foreach(runtime libasan.so libstdc++.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime} OUTPUT_VARIABLE stickslip_runtime
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND stickslip_preload ${stickslip_runtime})
    endforeach()
    list(JOIN stickslip_preload ":" stickslip_preload)
    list(APPEND stickslip_python_env LD_PRELOAD=${stickslip_preload} ASAN_OPTIONS=detect_leaks=0)
  endif()
  foreach(part impact table calibrate bed docs)
    add_test(NAME python_${part}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_tmp_${part} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${part}.py)
    set_tests_properties(python_${part} PROPERTIES ENVIRONMENT "${stickslip_python_env}" TIMEOUT 300)
  endforeach()
  # docs/python.md's example as written, its figures and run into the build directory.
  add_test(NAME python_example
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/beta_and_bed.py
                   ${CMAKE_CURRENT_BINARY_DIR}/example_out)
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "${stickslip_python_env}" TIMEOUT 300)
endif()
