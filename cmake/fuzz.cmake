# cmake/fuzz.cmake: libFuzzer targets (clang, -DUF_FUZZ=ON)
