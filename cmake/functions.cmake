# uf_add_library(NAME SOURCES src... [DEPS lib...]): one area's static library.
function(uf_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT L_SOURCES)  # an area not written yet: an interface library, so others still link
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(${name} INTERFACE ${L_DEPS} ${MATH_LIBRARY})
    return()
  endif()
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PUBLIC ${L_DEPS} ${MATH_LIBRARY})
endfunction()

# uf_add_test(NAME SOURCES src... [LIBS lib...] [LABELS l...]): one CTest executable per
# test file, linked with tests/test.c and the named libraries.  Label `slow` for tests over
# a few seconds, `nosan` for tests too slow under the sanitizers.
function(uf_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${CMAKE_SOURCE_DIR}/tests/test.c)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    ENVIRONMENT "UF_SOURCE_DIR=${CMAKE_SOURCE_DIR};UF_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;UF_BINARY_DIR=${CMAKE_BINARY_DIR};LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
