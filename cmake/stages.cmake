# cmake/stages.cmake: the stage glue (stages/glue/), the stage files (stages/*.c), the registry
# with the embedded schemas, and every stage test (tests/stages/).
file(GLOB UF_SCHEMA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/schemas/*.json)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
          -DSCHEMA_DIR=${CMAKE_SOURCE_DIR}/schemas -P ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${UF_SCHEMA_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "embedding the schemas")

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
    # stage files, sorted:
    stages/apply_optimized_sphere_rotation_from_weights.c
    stages/area_distortion_flow_relax_sphere.c
    stages/attract_surface_mesh.c
    stages/compute_mean_curvature.c
    stages/compute_mean_curvature_from_binary.c
    stages/conformalized_mean_curvature_flow.c
    stages/curvature_weights.c
    stages/find_all_curvature_cutoff_index.c
    stages/get_colors.c
    stages/incremental_isotropic_remesh.c
    stages/iterative_tutte_spherical_map.c
    stages/marching_cubes_mesh_binary.c
    stages/mean_curvature_binary.c
    stages/measure_parameterization_distortion.c
    stages/measure_props_trimesh.c
    stages/optimize_sphere_rotation_from_weights.c
    stages/read_mesh.c
    stages/remove_nonshrinkwrap_triangles.c
    stages/savemat.c
    stages/select_cmcf_reference.c
    stages/select_genus0_reference.c
    stages/shrinkwrap_genus0_basic.c
    stages/synthetic_cell.c
    stages/transfer_mesh_measurements.c
    stages/uniform_distortion_flow_relax_sphere.c
    stages/uv_map_sphere_surface_parameterization.c
    stages/voxelize_image_mesh_pts.c
  DEPS uf_glue uf_shrinkwrap uf_sphere uf_curvature uf_isosurface uf_remesh uf_spatial uf_sparse uf_volume uf_io
       uf_plot uf_mesh uf_cgal uf_engine PkgConfig::TIFF PkgConfig::MATIO PkgConfig::CAIRO)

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
