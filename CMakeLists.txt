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
enable_testing()
add_compile_options(-fno-semantic-interposition)
set(UF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(UF_WERROR)
  list(APPEND UF_WARNINGS -Werror)
endif()
if(UF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies: each looked up once, here (scripts/install-deps.sh installs what is missing)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP COMPONENTS C)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CRYPTO REQUIRED IMPORTED_TARGET libcrypto)
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(ZIP REQUIRED IMPORTED_TARGET libzip)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(LAPACK_LIBRARY lapack REQUIRED)
find_library(MATH_LIBRARY m)
set(UF_SUITESPARSE ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# The kernels' floating point, set once: -O3, and no contraction into FMA, so that results do
# not depend on the CPU the build runs on (the colormap tables must equal matplotlib's bit for
# bit, the fields and flows u-Unwrap3D's).  OpenMP loops give the same bits for any thread
# count (each output element by one thread, ordered reductions).
set(UF_KERNEL_FLAGS -O3 -ffp-contract=off)

# ---- libraries, bottom up (each links only what is below it):
#   uf_base       base/: the error value and the canonical number spelling
#   uf_engine     engine/: the workflow engine, knows nothing of geometry      -> uf_base, libyaml, cJSON, libcrypto
#   uf_cgal       stages/cgal/: the only C++, a plain-C shim                    -> uf_base, CGAL
#   uf_<area>     stages/core/<area>/: pure kernels (cmake/core.cmake)          -> uf_base, other areas
#                 (stages/core/base is uf_corebase: the helpers the areas share; it also links LAPACK)
#   uf_glue       stages/glue/: artifacts and what stages share                 -> kernels, uf_engine
#   uf_stages     stages/*.c, the generated stage table, the embedded schemas   -> uf_glue
#   uf_report     report/: the report's figures (cairo) and the zip writer      -> uf_io, uf_engine, libzip
include(cmake/functions.cmake)
include(cmake/tests.cmake)
include(cmake/engine.cmake)
include(cmake/cgal.cmake)
include(cmake/core.cmake)
include(cmake/stages.cmake)
include(cmake/report.cmake)

# The executable: the engine and the stage tables; the stages' code is the module
# libunwrapflow_stages.so beside it, loaded when a stage runs (stages/lazy.h).  The tables
# are generated from the module's own registry by uf_registry_gen.
add_library(unwrapflow_stages MODULE stages/module.c)
target_compile_options(unwrapflow_stages PRIVATE ${UF_WARNINGS})
target_link_libraries(unwrapflow_stages PRIVATE uf_stages uf_report uf_engine)
add_executable(uf_registry_gen stages/registry_gen.c stages/c_literal.c stages/module.c)
target_compile_options(uf_registry_gen PRIVATE ${UF_WARNINGS})
target_link_libraries(uf_registry_gen PRIVATE uf_stages uf_report uf_engine)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
  COMMAND uf_registry_gen ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
  DEPENDS uf_registry_gen
  COMMENT "generating the executable's stage tables")
# one target owns the generated file: the executable and lazy_test both compile it, and without
# an order between them each ran the generator, at the same time in a parallel build
add_custom_target(uf_registry_lazy DEPENDS ${CMAKE_BINARY_DIR}/gen/registry_lazy.c)
add_executable(unwrapflow engine/main.c stages/lazy.c ${CMAKE_BINARY_DIR}/gen/registry_lazy.c
                          ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c)
target_compile_options(unwrapflow PRIVATE ${UF_WARNINGS})
target_include_directories(unwrapflow PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(unwrapflow PRIVATE uf_engine ${CMAKE_DL_LIBS})
add_dependencies(unwrapflow unwrapflow_stages uf_registry_lazy)
# installed: bin/unwrapflow and lib/unwrapflow/libunwrapflow_stages.so, where the executable
# looks for its module (stages/lazy.c; the schemas are embedded); and share/unwrapflow/ with
# the example workflows, the bundled data they read (workflows/*.yaml name ../data/...), the
# docs and the README, where the executable finds them (../share/unwrapflow beside bin/;
# `unwrapflow --version` says where)
install(TARGETS unwrapflow RUNTIME DESTINATION bin)
install(TARGETS unwrapflow_stages LIBRARY DESTINATION lib/unwrapflow)
install(DIRECTORY workflows data docs DESTINATION share/unwrapflow)
install(FILES README.md LICENSE DESTINATION share/unwrapflow)

include(cmake/e2e.cmake)
include(cmake/bench.cmake)
if(UF_FUZZ)
  include(cmake/fuzz.cmake)
endif()
