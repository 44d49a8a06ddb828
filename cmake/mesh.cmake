# cmake/mesh.cmake: the mesh type, mesh io and topology (stages/core/mesh*.c), their tests.
uf_add_library(uf_mesh
  SOURCES
    stages/core/artifact_mesh.c
    stages/core/mesh.c
    stages/core/mesh_clean.c
    stages/core/mesh_io.c
    stages/core/mesh_obj.c
    stages/core/mesh_off.c
    stages/core/mesh_ply.c
    stages/core/mesh_ply_header.c
    stages/core/mesh_repair.c
    stages/core/mesh_scan.c
    stages/core/mesh_topology.c
  DEPS uf_engine)

uf_add_test(mesh_io_test SOURCES tests/core/mesh_io_test.c LIBS uf_mesh)
uf_add_test(mesh_topology_test SOURCES tests/core/mesh_topology_test.c LIBS uf_mesh)
# the read_mesh and measure_props_trimesh stages (their files are in cmake/stages.cmake)
uf_add_test(read_mesh_test SOURCES tests/stages/read_mesh_test.c LIBS uf_stages uf_io uf_mesh uf_engine)
uf_add_test(measure_props_trimesh_test SOURCES tests/stages/measure_props_trimesh_test.c
            LIBS uf_stages uf_io uf_mesh uf_engine)
