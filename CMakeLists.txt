cmake_minimum_required(VERSION 3.25)
project(sectio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SECTIO_BUILD_TESTS "Build the test suite" ON)
option(SECTIO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
# zlib (Debian: zlib1g-dev): the compressed VTU encoding (io/result_writer, vtkZLibDataCompressor)
find_package(ZLIB REQUIRED)

# SuiteSparse UMFPACK (Debian: libsuitesparse-dev) behind Eigen's UmfPackSupport: the
# "umfpack" linear solver. Required: it is the direct solver for nonsymmetric tangents.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSE_AMD_LIBRARY amd REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

# PETSc (Debian: petsc-dev, with Open MPI) for the "petsc" linear solver: serial KSP here,
# distributed solves (solve/distributed). Optional: off, or not found, leaves it out.
pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
if(PETSC_FOUND)
  set(SECTIO_PETSC_DEFAULT ON)
else()
  set(SECTIO_PETSC_DEFAULT OFF)
endif()
option(SECTIO_WITH_PETSC "Build the PETSc linear solver (needs petsc-dev and MPI)"
       ${SECTIO_PETSC_DEFAULT})
if(SECTIO_WITH_PETSC)
  if(NOT PETSC_FOUND)
    message(FATAL_ERROR "SECTIO_WITH_PETSC=ON but pkg-config finds no PETSc (apt install petsc-dev)")
  endif()
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only (PETSc's headers include mpi.h)
  find_package(MPI REQUIRED COMPONENTS CXX)
  message(STATUS "PETSc ${PETSC_VERSION}: linear_solver petsc enabled")
endif()

# The library: every .cpp below src/ except the command-line entry point. Folders are in
# dependency order (so3 < section < potential < beam < interaction < model < solve < io <
# app); a lower folder never includes a higher one.
file(GLOB_RECURSE SECTIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER SECTIO_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")
add_library(sectio_core ${SECTIO_SOURCES})
# The version only where it is read, so that a new version recompiles one file.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/io/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SECTIO_VERSION=\"${PROJECT_VERSION}\"")
target_include_directories(sectio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sectio_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                         CLI11::CLI11 Threads::Threads
                                         OpenMP::OpenMP_CXX)
target_link_libraries(sectio_core PRIVATE ZLIB::ZLIB)
target_compile_options(sectio_core PUBLIC -Wall -Wextra)
target_include_directories(sectio_core SYSTEM PUBLIC ${UMFPACK_INCLUDE_DIR})
target_link_libraries(sectio_core PUBLIC ${UMFPACK_LIBRARY} ${SUITESPARSE_AMD_LIBRARY}
                                         ${SUITESPARSE_CONFIG_LIBRARY})
if(SECTIO_WITH_PETSC)
  target_compile_definitions(sectio_core PUBLIC SECTIO_HAVE_PETSC)
  target_link_libraries(sectio_core PUBLIC PkgConfig::PETSC MPI::MPI_CXX)
endif()
set_target_properties(sectio_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(sectio src/app/main.cpp)
target_link_libraries(sectio PRIVATE sectio_core)
include(cmake/install_tools.cmake)  # sectio plot: python/tools scripts, install rules

if(SECTIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SECTIO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(python)  # the Python module; option SECTIO_BUILD_PYTHON is in python/CMakeLists.txt
