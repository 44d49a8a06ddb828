/* engine/graph.h: the dependency graph of a loaded workflow — references checked, cycles
 * named, a topological order — and its drawing for `unwrapflow dag`.
 *
 * The graph is implicit in uf_workflow: each uf_wf_input is an edge from stage from_index
 * (its output from_port) to the stage that lists it.  uf_graph_build is the step of
 * uf_workflow_load that resolves and checks those edges and fills wf->order; it is exposed
 * for tests and for tools that assemble a uf_workflow themselves.
 */
#ifndef UF_ENGINE_GRAPH_H
#define UF_ENGINE_GRAPH_H

#include <stdio.h>

#include "base/error.h"
#include "engine/workflow.h"

/* Resolves every input's from_index (through uf_workflow_find) and checks, in file order:
 * the producer stage exists, the port exists on the consumer's inputs and the producer's
 * outputs, the artifact types match, every required input is connected; then orders the
 * stages (Kahn's algorithm taking the smallest file index first, so the order is the file
 * order wherever the graph allows) into wf->order (allocated here, owned by wf).  A cycle
 * is an error naming it, "cycle: a -> b -> a", at the reference that closes it. */
int uf_graph_build(uf_workflow *wf, uf_error *err);

/* Writes the graph as Graphviz dot ("dot") or a Mermaid flowchart ("mermaid"): one node per
 * stage in file order labelled "id\n(run)", one edge per input in file order labelled with
 * the ports ("mesh", or "out → in" when they differ).  Same workflow, same bytes.
 * UF_EINVAL for another format, UF_EIO when writing fails. */
int uf_dag_write(const uf_workflow *wf, const char *format, FILE *out, uf_error *err);

#endif
