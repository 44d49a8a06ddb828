/* tests/engine/workflow_fixture.h: a registry of fake stages and helpers to load workflow
 * text from a temporary folder, shared by the workflow, schema and graph tests.
 *
 * Fake stages (never run; sorted by name):
 *   conformalized_mean_curvature_flow  mesh:mesh → mesh:mesh, record:record
 *       max_iter integer 50 [1, 1000]; delta number 1e-4 (> 0); conformalize boolean true;
 *       solver string "cholmod" in {pardiso, cholmod}; sigma number|null null;
 *       shape array of integer ≥ 0, default [1, 2, 3]
 *   measure_props_trimesh              mesh:mesh, volume:volume (optional) → props:record
 *   read_mesh                          → mesh:mesh;  meshfile input-file (required),
 *                                                    keep_largest_only boolean true
 *   smooth_volume                      volume:volume → volume:volume; sigma number 1 (≥ 0)
 *   voxelize_image_mesh_pts            mesh:mesh → binary:volume;  pad integer 25 (≥ 0)
 */
#ifndef UF_TESTS_ENGINE_WORKFLOW_FIXTURE_H
#define UF_TESTS_ENGINE_WORKFLOW_FIXTURE_H

#include "engine/registry.h"
#include "engine/workflow.h"

void wf_test_registry(uf_registry *out);

/* A fresh temporary folder (caller frees; removed by wf_cleanup). */
char *wf_tmpdir(void);
/* Writes text to dir/name (creating sub-folders); returns the path (caller frees). */
char *wf_write(const char *dir, const char *name, const char *text);
/* Removes every folder wf_tmpdir made. */
void wf_cleanup(void);

/* Writes `yaml` to a fresh folder as wf.yaml (plus a mesh file `cell.obj` next to it) and
 * loads it; *path gets the file's path (caller frees) when non-NULL. */
uf_workflow *wf_load_text(const char *yaml, const uf_load_opts *opts, uf_error *err, char **path);

/* Checks that loading `yaml` fails with exactly `expected` from uf_error_format, where
 * every "{F}" in `expected` stands for the workflow file's path and "{D}" for its folder. */
void wf_expect_error_(const char *file, int line, const char *yaml, const uf_load_opts *opts,
                      const char *expected);
#define WF_EXPECT_ERROR(yaml, opts, expected) wf_expect_error_(__FILE__, __LINE__, (yaml), (opts), (expected))

/* `expected` with every "{F}" replaced by `path`, "{D}" by its folder (caller frees). */
char *wf_subst_path(const char *expected, const char *path);

#endif
