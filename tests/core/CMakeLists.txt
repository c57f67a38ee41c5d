# One GoogleTest executable for the whole core, run by ctest.
file(GLOB_RECURSE IMPASTO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(impasto_tests ${IMPASTO_TEST_SOURCES})
target_link_libraries(impasto_tests PRIVATE impasto_core GTest::gtest_main impasto_oiio)

# One ctest entry per test suite (the Type of TEST(Type, Property)), not per test: each process
# start costs about 0.4 s (0.7 s under the sanitizers) in shared-library loading, which for
# ~100 tests would dominate the run. The suites are read from the sources at configure time,
# and editing a test source reconfigures.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${IMPASTO_TEST_SOURCES})
set(IMPASTO_TEST_SUITES "")
foreach(source ${IMPASTO_TEST_SOURCES})
  file(STRINGS ${source} lines REGEX "^TEST\\(")
  foreach(line ${lines})
    string(REGEX REPLACE "^TEST\\(([A-Za-z0-9_]+),.*" "\\1" suite "${line}")
    list(APPEND IMPASTO_TEST_SUITES ${suite})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES IMPASTO_TEST_SUITES)
list(SORT IMPASTO_TEST_SUITES)
foreach(suite ${IMPASTO_TEST_SUITES})
  add_test(NAME ${suite} COMMAND impasto_tests --gtest_filter=${suite}.*)
  set_tests_properties(${suite} PROPERTIES TIMEOUT 120)
endforeach()
# Every TEST must belong to a listed suite: a run of the whole executable counts them.
add_test(NAME AllTestsRegistered
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:impasto_tests>
                 "-DSUITES=${IMPASTO_TEST_SUITES}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_suites.cmake)
