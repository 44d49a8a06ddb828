# cmake/stages.cmake: the stage glue (stages/glue/), the stage files (stages/*.c), the registry
# with the stage table and the embedded schemas, and every stage test (tests/stages/).
#
# A stage is its schema: schemas/<name>.json gives its version, summary, ports and parameters,
# and brings in stages/<name>.c and tests/stages/<name>_test.c; nothing here names a stage
# (docs/adding-a-stage.md).
file(GLOB UF_SCHEMA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/schemas/*.json)
list(SORT UF_SCHEMA_FILES)
set(UF_STAGE_SOURCES "")
foreach(f ${UF_SCHEMA_FILES})
  get_filename_component(name ${f} NAME_WE)
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/stages/${name}.c)
    message(FATAL_ERROR "schemas/${name}.json has no stage file stages/${name}.c (docs/adding-a-stage.md)")
  endif()
  list(APPEND UF_STAGE_SOURCES ${CMAKE_SOURCE_DIR}/stages/${name}.c)
endforeach()

add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
          -DSCHEMA_DIR=${CMAKE_SOURCE_DIR}/schemas -P ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${UF_SCHEMA_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "embedding the schemas")

# the stage table, the port arrays and stages/stages.h, from the schemas (stages/table_gen.c)
add_executable(uf_table_gen stages/table_gen.c stages/c_literal.c)
target_include_directories(uf_table_gen PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(uf_table_gen PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_table_gen PRIVATE uf_base PkgConfig::CJSON)
set(UF_GEN_INCLUDE ${CMAKE_BINARY_DIR}/gen/include)
add_custom_command(
  OUTPUT ${UF_GEN_INCLUDE}/stages/stages.h ${CMAKE_BINARY_DIR}/gen/stage_table.c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${UF_GEN_INCLUDE}/stages
  COMMAND uf_table_gen ${UF_GEN_INCLUDE}/stages/stages.h ${CMAKE_BINARY_DIR}/gen/stage_table.c ${UF_SCHEMA_FILES}
  DEPENDS uf_table_gen ${UF_SCHEMA_FILES}
  COMMENT "generating the stage table from the schemas")

# what stages share: the artifacts and their publish converters, the parameters and outputs
# that several stages have in common
file(GLOB UF_GLUE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stages/glue/*.c)
uf_add_library(uf_glue
  SOURCES ${UF_GLUE_SOURCES}
  DEPS uf_shrinkwrap uf_sphere uf_curvature uf_volume uf_io uf_plot uf_mesh uf_engine
       PkgConfig::CJSON PkgConfig::PNG PkgConfig::TIFF)

uf_add_library(uf_stages
  SOURCES
    stages/registry.c
    stages/versions.c
    ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
    ${CMAKE_BINARY_DIR}/gen/stage_table.c
    ${UF_GEN_INCLUDE}/stages/stages.h
    ${UF_STAGE_SOURCES}
  DEPS uf_glue uf_topography uf_shrinkwrap uf_sphere uf_curvature uf_isosurface uf_remesh uf_spatial uf_sparse uf_volume uf_io
       uf_plot uf_mesh uf_cgal uf_engine PkgConfig::TIFF PkgConfig::MATIO PkgConfig::CAIRO PkgConfig::ZIP)
target_include_directories(uf_stages PUBLIC ${UF_GEN_INCLUDE})

# ---- stage tests: one per tests/stages/*_test.c, on the in-process harness ----
add_library(uf_stage_harness STATIC tests/stages/stage_harness.c)
target_include_directories(uf_stage_harness PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_stage_harness PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_stage_harness PUBLIC uf_stages uf_engine)
file(GLOB UF_STAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/stages/*_test.c
                                           ${CMAKE_SOURCE_DIR}/tests/stages/glue/*_test.c)
list(FILTER UF_STAGE_TESTS EXCLUDE REGEX "/lazy_test\\.c$")
foreach(t ${UF_STAGE_TESTS})
  get_filename_component(name ${t} NAME_WE)
  uf_add_test(${name} SOURCES ${t} LIBS uf_stage_harness PkgConfig::MATIO PkgConfig::PNG)
endforeach()
# the OpenMP version the kernels are built for, for --version and the provenance
if(OpenMP_C_FOUND)
  set_source_files_properties(stages/versions.c PROPERTIES COMPILE_DEFINITIONS "UF_OPENMP_VERSION=\"${OpenMP_C_VERSION}\"")
endif()
