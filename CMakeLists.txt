cmake_minimum_required(VERSION 3.20)
project(hywave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HYWAVE_BUILD_TESTS "Build the test suite" ON)
option(HYWAVE_BUILD_BENCH "Build the benchmarks" OFF)
option(HYWAVE_BUILD_FUZZ "Build the libFuzzer harnesses of the case loader (clang only)" OFF)
# Sanitizers for the whole build, e.g. -DHYWAVE_SANITIZE=address,undefined (make sanitize).
set(HYWAVE_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list applied to every target")

if(HYWAVE_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HYWAVE_BUILD_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++)")
endif()
if(HYWAVE_BUILD_FUZZ AND NOT HYWAVE_SANITIZE)
  set(HYWAVE_SANITIZE "address,undefined")
endif()
if(HYWAVE_SANITIZE)
  # Every object is instrumented, so that a finding anywhere in the library is reported; UB is
  # fatal (no recovery), so a test or fuzz input that triggers it fails.
  add_compile_options(-fsanitize=${HYWAVE_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HYWAVE_SANITIZE})
endif()
if(HYWAVE_BUILD_FUZZ)
  # Coverage feedback for libFuzzer in the library; the harnesses link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)  # compressed VTU frames

# The library is the product: every physical module lives in hywave_core.
file(GLOB_RECURSE HYWAVE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/hywave/*.cpp)
add_library(hywave_core ${HYWAVE_CORE_SOURCES})
add_library(hywave::core ALIAS hywave_core)
target_include_directories(hywave_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(hywave_core PUBLIC HYWAVE_VERSION="${PROJECT_VERSION}")
target_link_libraries(hywave_core PUBLIC Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX PRIVATE yaml-cpp
                      ZLIB::ZLIB)
target_compile_options(hywave_core PRIVATE -Wall -Wextra -Wpedantic)
# IEEE results unchanged (no -ffast-math): sqrt need not set errno and floating-point operations
# are taken not to trap, which lets the compiler vectorise the neighbour loops' square roots and
# divisions (mps/operators.hpp, for_each_within).
target_compile_options(hywave_core PRIVATE -fno-math-errno -fno-trapping-math)

# hypre (Debian's libhypre-dev, MPI-based) for the algebraic multigrid pressure preconditioner.
# Optional: without it the *_amg pressure solvers are refused with a message.
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY HYPRE)
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_CXX_FOUND)
  message(STATUS "hypre: ${HYPRE_LIBRARY} (AMG pressure solvers enabled)")
  target_include_directories(hywave_core SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_compile_definitions(hywave_core PRIVATE HYWAVE_HAVE_HYPRE OMPI_SKIP_MPICXX)
  target_link_libraries(hywave_core PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX)
else()
  message(WARNING "hypre or MPI not found: the AMG pressure solvers are disabled "
                  "(apt-get install libhypre-dev libopenmpi-dev)")
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(hywave_core PRIVATE -O3)
endif()

add_executable(hywave app/main.cpp)
target_link_libraries(hywave PRIVATE hywave::core CLI11::CLI11)
target_compile_options(hywave PRIVATE -Wall -Wextra)
# hywave render / plot run the repository's scripts (system Python with numpy and matplotlib).
target_compile_definitions(hywave PRIVATE HYWAVE_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")

add_subdirectory(tools)

if(HYWAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HYWAVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HYWAVE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
