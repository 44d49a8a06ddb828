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
    stages/versions.c
    ${CMAKE_BINARY_DIR}/gen/schemas_embedded.c
    stages/core/binary_curvature_io.c
    stages/core/distortion_flow_stage.c
    stages/core/uv_map_stage.c
    stages/core/shrinkwrap_stage.c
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
  DEPS PkgConfig::TIFF PkgConfig::MATIO PkgConfig::CAIRO uf_shrinkwrap uf_punchout uf_contour uf_uv uf_geom uf_cgal uf_sphere uf_cmcf uf_binary uf_mc uf_volume uf_io uf_mesh uf_engine
       ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# ---- stage tests ----
uf_add_test(registry_test SOURCES tests/stages/registry_test.c LIBS uf_stages uf_engine)
uf_add_test(voxelize_image_mesh_pts_test
  SOURCES tests/stages/voxelize_image_mesh_pts_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(compute_mean_curvature_from_binary_test
  SOURCES tests/stages/compute_mean_curvature_from_binary_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(mean_curvature_binary_test
  SOURCES tests/stages/mean_curvature_binary_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(savemat_test SOURCES tests/stages/savemat_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(synthetic_cell_test
  SOURCES tests/stages/synthetic_cell_test.c LIBS uf_stages uf_engine)
uf_add_test(get_colors_test SOURCES tests/stages/get_colors_test.c LIBS uf_stages uf_engine)
uf_add_test(remove_nonshrinkwrap_triangles_test
  SOURCES tests/stages/remove_nonshrinkwrap_triangles_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
uf_add_test(shrinkwrap_genus0_basic_test
  SOURCES tests/stages/shrinkwrap_genus0_basic_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine
  LABELS slow)
uf_add_test(attract_surface_mesh_test
  SOURCES tests/stages/attract_surface_mesh_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine
  LABELS slow)
uf_add_test(select_genus0_reference_test
  SOURCES tests/stages/select_genus0_reference_test.c tests/stages/stage_harness.c LIBS uf_stages uf_engine)
