# cmake/functions.cmake: the helpers every area uses.
#
# uf_add_library(NAME SOURCES src... [DEPS lib...] [KERNEL]): one static library.  KERNEL
# libraries (stages/core/<area>, stages/cgal) get UF_KERNEL_FLAGS and OpenMP, and may link
# only uf_base, other kernel libraries and third-party libraries (tests/tools/check_layout.cmake
# checks that no kernel includes an engine header).
function(uf_add_library name)
  cmake_parse_arguments(L "KERNEL" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PUBLIC ${L_DEPS} ${MATH_LIBRARY})
  if(L_KERNEL)
    target_compile_options(${name} PRIVATE ${UF_KERNEL_FLAGS})
    if(OpenMP_C_FOUND)
      target_link_libraries(${name} PUBLIC OpenMP::OpenMP_C)
    endif()
  endif()
endfunction()

# uf_add_area(AREA [LIBRARY name] [DEPS lib...] [TEST_LIBS lib...]): the kernel library
# uf_<AREA> (or LIBRARY, where uf_<AREA> is taken) from every stages/core/<AREA>/*.c, and one
# test per tests/core/<AREA>/*_test.c (the test's name is its file's stem), linked with the
# library, TEST_LIBS and the test kit.
function(uf_add_area area)
  cmake_parse_arguments(A "" "LIBRARY" "DEPS;TEST_LIBS" ${ARGN})
  if(NOT A_LIBRARY)
    set(A_LIBRARY uf_${area})
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/core/${area}/*.c)
  uf_add_library(${A_LIBRARY} KERNEL SOURCES ${srcs} DEPS ${A_DEPS})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/core/${area}/*_test.c)
  foreach(t ${tests})
    get_filename_component(name ${t} NAME_WE)
    uf_add_test(${name} SOURCES ${t} LIBS ${A_LIBRARY} ${A_TEST_LIBS})
  endforeach()
endfunction()

# uf_add_test(NAME SOURCES src... [LIBS lib...]): one CTest executable per test file, linked
# with the test kit (tests/test.c, tests/core/pycheck.c) and the named libraries.  Tests named
# in UF_SLOW_TESTS (over a few seconds) are labelled `slow`, those in UF_NOSAN_TESTS (too slow
# or meaningless under the sanitizers) `nosan`.
function(uf_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${UF_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} uf_testkit ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    ENVIRONMENT "UF_SOURCE_DIR=${CMAKE_SOURCE_DIR};UF_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;UF_BINARY_DIR=${CMAKE_BINARY_DIR};LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
  set(labels "")
  if(name IN_LIST UF_SLOW_TESTS)
    list(APPEND labels slow)
  endif()
  if(name IN_LIST UF_NOSAN_TESTS)
    list(APPEND labels nosan)
  endif()
  if(labels)
    set_tests_properties(${name} PROPERTIES LABELS "${labels}")
  endif()
endfunction()
