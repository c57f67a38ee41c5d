# One GoogleTest executable for the whole core, run by ctest.
file(GLOB_RECURSE IMPASTO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(impasto_tests ${IMPASTO_TEST_SOURCES})
target_link_libraries(impasto_tests PRIVATE impasto_core GTest::gtest_main impasto_oiio)
include(GoogleTest)
gtest_discover_tests(impasto_tests DISCOVERY_TIMEOUT 60)
