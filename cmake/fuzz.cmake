# cmake/fuzz.cmake: libFuzzer targets for the mesh, TIFF and MAT readers (tests/fuzz), built with clang
# when configured with -DUF_FUZZ=ON; scripts/fuzz-smoke.sh runs them (`make fuzz-smoke`).
# The io and mesh sources are compiled once more with coverage instrumentation into
# uf_mesh_fuzz so that libFuzzer sees inside the parsers; the rest links as usual.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "UF_FUZZ=ON needs clang (configure with CC=clang)")
endif()
set(UF_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
get_target_property(UF_IO_SOURCES uf_io SOURCES)
get_target_property(UF_MESH_SOURCES uf_mesh SOURCES)
add_library(uf_mesh_fuzz STATIC ${UF_IO_SOURCES} ${UF_MESH_SOURCES})
target_include_directories(uf_mesh_fuzz PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_mesh_fuzz PRIVATE ${UF_WARNINGS} ${UF_FUZZ_FLAGS})
target_link_libraries(uf_mesh_fuzz PUBLIC uf_volume uf_base PkgConfig::TIFF PkgConfig::MATIO PkgConfig::ZLIB ${MATH_LIBRARY})
foreach(fmt obj off ply)
  add_executable(fuzz_${fmt} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${fmt}.c)
  target_include_directories(fuzz_${fmt} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_${fmt} PRIVATE ${UF_WARNINGS} -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE uf_mesh_fuzz)
endforeach()
# the volume and record readers (what a user hands the next stages), through files
foreach(fmt tiff mat)
  add_executable(fuzz_${fmt} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${fmt}.c)
  target_include_directories(fuzz_${fmt} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_${fmt} PRIVATE ${UF_WARNINGS} -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE uf_mesh_fuzz)
endforeach()
add_custom_target(fuzz DEPENDS fuzz_obj fuzz_off fuzz_ply fuzz_tiff fuzz_mat)

# The workflow loader: engine sources instrumented the same way, on the engine tests'
# fake-stage registry (tests/engine/workflow_fixture.c).
get_target_property(UF_ENGINE_SOURCES uf_engine SOURCES)
add_library(uf_engine_fuzz STATIC ${UF_ENGINE_SOURCES})
target_include_directories(uf_engine_fuzz PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_engine_fuzz PRIVATE ${UF_WARNINGS} ${UF_FUZZ_FLAGS})
target_compile_definitions(uf_engine_fuzz PUBLIC UF_VERSION="${PROJECT_VERSION}")
target_link_libraries(uf_engine_fuzz PUBLIC uf_base PkgConfig::YAML PkgConfig::CJSON PkgConfig::CRYPTO ${MATH_LIBRARY})
add_executable(fuzz_workflow ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_workflow.c
  ${CMAKE_SOURCE_DIR}/tests/engine/workflow_fixture.c ${CMAKE_SOURCE_DIR}/tests/test.c)
target_include_directories(fuzz_workflow PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(fuzz_workflow PRIVATE ${UF_WARNINGS} -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_workflow PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_workflow PRIVATE uf_engine_fuzz)
add_dependencies(fuzz fuzz_workflow)
