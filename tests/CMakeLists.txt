# One executable per *_test.cpp, mirroring the source tree. Tests under
# validation/ run paper-sized scenarios and carry the ctest label `validation`.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE LDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${LDEM_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REGEX REPLACE "\\.cpp$" "" name ${rel})
  string(REPLACE "/" "_" name ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ldem_core GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LDEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(rel MATCHES "^validation/")
    gtest_discover_tests(${name} PROPERTIES LABELS validation DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
