# cmake/stages.cmake: artifacts, the stage files (stages/*.c), the registry with the
# embedded schemas, and the stage tests.
file(GLOB UF_SCHEMA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/schemas/*.json)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
          -DSCHEMA_DIR=${CMAKE_SOURCE_DIR}/schemas -P ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${UF_SCHEMA_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "embedding the schemas")

uf_add_library(uf_stages
  SOURCES
    stages/core/artifact.c
    stages/registry.c
    ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
    # stage files, sorted:
  DEPS uf_mc uf_volume uf_io uf_mesh uf_engine
       ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# ---- stage tests ----
uf_add_test(registry_test SOURCES tests/stages/registry_test.c LIBS uf_stages uf_engine)
