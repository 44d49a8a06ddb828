# Test support: the assert header's runner and the engine's test-only stages.
add_library(uftestsupport STATIC tests/test.c ${UF_TEST_SUPPORT})
target_include_directories(uftestsupport PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uftestsupport PRIVATE ${UF_WARNINGS})
target_link_libraries(uftestsupport PUBLIC ufcore)
