find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test tier; ctest labels select them (ctest -L unit, -L verification, ...).
# An extra argument is one more environment setting of the tier's tests, "NAME=set:VALUE"
# (ENVIRONMENT_MODIFICATION: gtest_discover_tests splits a list given to ENVIRONMENT).
function(hywave_test_tier tier timeout)
  file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*.cpp)
  if(NOT SOURCES)
    return()
  endif()
  set(extra_env)
  if(ARGN)
    set(extra_env ENVIRONMENT_MODIFICATION ${ARGN})
  endif()
  add_executable(hywave_${tier}_tests ${SOURCES})
  target_link_libraries(hywave_${tier}_tests PRIVATE hywave::core GTest::gtest_main ZLIB::ZLIB)
  target_include_directories(hywave_${tier}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(hywave_${tier}_tests PRIVATE
    HYWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HYWAVE_CLI="$<TARGET_FILE:hywave>")
  gtest_discover_tests(hywave_${tier}_tests
    PROPERTIES LABELS ${tier} TIMEOUT ${timeout} ENVIRONMENT OMP_NUM_THREADS=1 ${extra_env}
    DISCOVERY_TIMEOUT 60)
endfunction()

hywave_test_tier(unit 120)
hywave_test_tier(verification 900)
# The regression tier's 2-thread restart test shares its cores with the rest of a parallel
# ctest; OpenMP threads that spin while they wait made it six times slower there.
hywave_test_tier(regression 900 OMP_WAIT_POLICY=set:passive)

# The analysis scripts' own tests (system Python with numpy, as the scripts use).
find_program(HYWAVE_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(HYWAVE_SYSTEM_PYTHON)
  add_test(NAME Scripts.WavesGodaSuzuki
           COMMAND ${HYWAVE_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/test_waves.py)
  set_tests_properties(Scripts.WavesGodaSuzuki PROPERTIES LABELS unit TIMEOUT 60)
  add_test(NAME Scripts.InterfaceDiagnostics
           COMMAND ${HYWAVE_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/test_interface_diagnostics.py)
  set_tests_properties(Scripts.InterfaceDiagnostics PROPERTIES LABELS unit TIMEOUT 60)
  # hywave_io reads the frames the CLI writes, raw and zlib-compressed alike.
  add_test(NAME Scripts.HywaveIoReadsFrames
           COMMAND ${HYWAVE_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/test_hywave_io.py
                   $<TARGET_FILE:hywave>)
  set_tests_properties(Scripts.HywaveIoReadsFrames PROPERTIES LABELS regression TIMEOUT 120)
endif()
