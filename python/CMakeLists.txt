# The Python module `sectio`: a package folder build/python/sectio/ holding __init__.py and
# the compiled extension _sectio, importable with PYTHONPATH=build/python, installed into
# Debian's site directory by `cmake --install`. Built against Debian's /usr/bin/python3
# (named explicitly: the machine's default python3 may be another interpreter without numpy).
option(SECTIO_BUILD_PYTHON "Build the Python module sectio (pybind11, /usr/bin/python3)" ON)
if(NOT SECTIO_BUILD_PYTHON)
  return()
endif()
set(SECTIO_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module")
set(Python_EXECUTABLE ${SECTIO_PYTHON_EXECUTABLE})
set(PYTHON_EXECUTABLE ${SECTIO_PYTHON_EXECUTABLE})
find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(SECTIO_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/sectio)
pybind11_add_module(_sectio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/bindings.cpp)
target_link_libraries(_sectio PRIVATE sectio_core)
set_target_properties(_sectio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SECTIO_PY_PACKAGE_DIR})

# The pure-Python part, copied next to the extension (configure_file re-runs CMake when a
# file changes, so the build tree always has the current version).
file(GLOB SECTIO_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sectio/*.py)
foreach(f ${SECTIO_PY_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${SECTIO_PY_PACKAGE_DIR}/${n} COPYONLY)
endforeach()

# Debian's interpreter searches lib/python3.X/dist-packages below /usr and /usr/local; the
# path is relative so that `cmake --install build --prefix DIR` puts it below DIR.
set(SECTIO_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Install folder of the sectio package, relative to the prefix")
install(TARGETS _sectio LIBRARY DESTINATION ${SECTIO_PYTHON_INSTALL_DIR}/sectio)
install(FILES ${SECTIO_PY_FILES} DESTINATION ${SECTIO_PYTHON_INSTALL_DIR}/sectio)

if(SECTIO_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${SECTIO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python/pytest
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    TIMEOUT 1800
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;SECTIO_BINARY=$<TARGET_FILE:sectio>;SECTIO_BUILD_DIR=${CMAKE_BINARY_DIR};SECTIO_CMAKE=${CMAKE_COMMAND}")
  # The packaging test: pip wheel and pip install of pyproject.toml (setup.py) into fresh
  # venvs, offline, import and a run from each; setup.py reuses this tree's _sectio.
  add_test(NAME packaging.pip_install
           COMMAND ${SECTIO_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/packaging/pip_install.py
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(packaging.pip_install PROPERTIES LABELS packaging TIMEOUT 600
                       ENVIRONMENT "SECTIO_CMAKE=${CMAKE_COMMAND}")
endif()
