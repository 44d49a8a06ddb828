# unwrapflow: the u-Unwrap3D cell-surface pipeline as a declarative, cached workflow engine.
cmake_minimum_required(VERSION 3.25)
project(unwrapflow VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(UF_WERROR "treat warnings as errors (CI)" OFF)
option(UF_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UF_FUZZ "build the libFuzzer targets under tests/fuzz (needs clang)" OFF)

add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
# Symbols bound once at start-up: a stage runs in a fork of the engine, and with lazy binding
# every child resolved (and copied the page of) each library function it called first, about
# 1.4 ms of the engine's overhead per executed stage (bench/engine_bench.c).
add_link_options(LINKER:-z,now)
# Position-independent throughout: the stages' objects also make up the module the executable
# loads on demand (stages/lazy.h).  No semantic interposition, so calls within a library are
# still inlined as in a non-PIC build.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
set(UF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(UF_WERROR)
  list(APPEND UF_WARNINGS -Werror)
endif()
if(UF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian packages; scripts/install-deps.sh installs what is missing) ----
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CRYPTO REQUIRED IMPORTED_TARGET libcrypto)
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(MATH_LIBRARY m)

# ---- libraries: each area defines its own in cmake/<area>.cmake, so that a broken file in
# one area does not stop another from building and testing.  Dependencies are acyclic:
#   uf_engine  engine/ (knows nothing of geometry)
#   uf_mesh    stages/core mesh type, mesh io, topology           -> uf_engine
#   uf_io      stages/core record, MAT, TIFF, colormaps           -> uf_engine
#   uf_volume  stages/core volume kernels (EDT, filters, morph.)  -> uf_engine
#   uf_mc      stages/core marching cubes                         -> uf_volume uf_mesh
#   uf_stages  artifacts, stages/*.c, registry, embedded schemas  -> all of the above
include(cmake/functions.cmake)
include(cmake/engine.cmake)
include(cmake/mesh.cmake)
include(cmake/io.cmake)
include(cmake/volume.cmake)
include(cmake/marching_cubes.cmake)
include(cmake/cmcf.cmake)
include(cmake/binary.cmake)
include(cmake/cgal.cmake)
include(cmake/shrinkwrap.cmake)
include(cmake/sphere.cmake)
include(cmake/uv.cmake)
include(cmake/stages.cmake)

# The executable: the engine and the stage tables; the stages' code is the module
# libunwrapflow_stages.so beside it, loaded when a stage runs (stages/lazy.h).  The tables
# are generated from the module's own registry by uf_registry_gen.
add_library(unwrapflow_stages MODULE stages/module.c)
target_compile_options(unwrapflow_stages PRIVATE ${UF_WARNINGS})
target_link_libraries(unwrapflow_stages PRIVATE uf_stages uf_engine)
add_executable(uf_registry_gen stages/registry_gen.c stages/module.c)
target_compile_options(uf_registry_gen PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_registry_gen PRIVATE uf_stages uf_engine)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
  COMMAND uf_registry_gen ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
  DEPENDS uf_registry_gen
  COMMENT "generating the executable's stage tables")
add_executable(unwrapflow engine/main.c stages/lazy.c ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
                          ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c)
target_compile_options(unwrapflow PRIVATE ${UF_WARNINGS})
target_include_directories(unwrapflow PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(unwrapflow PRIVATE uf_engine ${CMAKE_DL_LIBS})
add_dependencies(unwrapflow unwrapflow_stages)
# installed: bin/unwrapflow and lib/unwrapflow/libunwrapflow_stages.so, where the executable
# looks for its module (stages/lazy.c); the schemas are embedded, so nothing else is needed
install(TARGETS unwrapflow RUNTIME DESTINATION bin)
install(TARGETS unwrapflow_stages LIBRARY DESTINATION lib/unwrapflow)

enable_testing()
include(cmake/tests.cmake)
if(UF_FUZZ)
  include(cmake/fuzz.cmake)
endif()
