# cmake/report.cmake: the report kit (report/) — the figures of a run drawn with cairo from
# its result files, and the zip writer of export-crate (libzip).  Linked into the stages'
# module, so the executable loads cairo, matio and libzip only for a report or an export
# (stages/lazy.h); the HTML, the crate and cite are the engine's (engine/report.c,
# engine/crate.c, engine/cite.c) and know nothing of geometry.
file(GLOB UF_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/report/*.c)
uf_add_library(uf_report SOURCES ${UF_REPORT_SOURCES}
  DEPS uf_io uf_engine PkgConfig::CAIRO PkgConfig::ZIP PkgConfig::CJSON)
