# uf_add_test(NAME SOURCES src... [LABELS l...]): one CTest executable per test file,
# linked against libufcore and the test support code (tests/test.h helpers, test stages).
function(uf_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PRIVATE uftestsupport ufcore)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    ENVIRONMENT "UF_SOURCE_DIR=${CMAKE_SOURCE_DIR};UF_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;UF_BINARY_DIR=${CMAKE_BINARY_DIR}")
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
