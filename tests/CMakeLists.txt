find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest program per test folder (tests/<area>/test_*.cpp -> sectio_tests_<area>),
# so that areas build and fail independently. The worked examples (whole solves) can be left
# out of a build that never runs them (the sanitized build of scripts/run-hardening.sh).
option(SECTIO_BUILD_EXAMPLE_TESTS "Build tests/examples (whole nonlinear solves)" ON)
file(GLOB SECTIO_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${SECTIO_TEST_AREAS})
  if(NOT IS_DIRECTORY ${area_dir})
    continue()
  endif()
  get_filename_component(area ${area_dir} NAME)
  if(area STREQUAL "examples" AND NOT SECTIO_BUILD_EXAMPLE_TESTS)
    continue()
  endif()
  file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/test_*.cpp)
  if(NOT area_sources)
    continue()
  endif()
  set(target sectio_tests_${area})
  add_executable(${target} ${area_sources})
  target_link_libraries(${target} PRIVATE sectio_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    SECTIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SECTIO_BINARY="$<TARGET_FILE:sectio>")
  add_dependencies(${target} sectio)
  gtest_discover_tests(${target} TEST_PREFIX "${area}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endforeach()

# Python checks (real VTK reader, examples end to end) run with Debian's interpreter,
# named explicitly: the machine's default python3 may lack numpy and vtk.
set(SECTIO_PYTHON /usr/bin/python3)
file(GLOB SECTIO_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(py ${SECTIO_PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME py.${name}
           COMMAND ${SECTIO_PYTHON} ${py} $<TARGET_FILE:sectio> ${PROJECT_SOURCE_DIR})
  set_tests_properties(py.${name} PROPERTIES TIMEOUT 900)
endforeach()
