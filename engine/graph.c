/* engine/graph.c: input references → checked edges, topological order, cycle report, and
 * the dot / Mermaid drawings.
 *
 * Ordering is Kahn's algorithm with a binary min-heap keyed by file index: O((V+E) log V),
 * and the order equals the file order wherever dependencies allow.  When the heap runs dry
 * early, every stage left has a predecessor that is also left, so walking first-left-
 * predecessors from the smallest one must revisit a stage: that walk, reversed, is a cycle.
 */
#include "engine/graph.h"

#include <stdlib.h>
#include <string.h>

#include "engine/spell.h"
#include "engine/wf_stage.h"

static const uf_port *find_port(const uf_port *p, const char *name) {
    for (; p && p->name; p++)
        if (strcmp(p->name, name) == 0) return p;
    return NULL;
}

static int unknown_stage(const uf_workflow *wf, const uf_wf_input *in, uf_error *err) {
    UF_ERR(err, UF_EINVAL, &in->loc, "unknown stage '%s'", in->from_stage);
    const char **ids = malloc((wf->n_stages + 1) * sizeof *ids);
    if (!ids) return UF_EINVAL;
    for (size_t i = 0; i < wf->n_stages; i++) ids[i] = wf->stages[i].id;
    uf_hint_closest(err, in->from_stage, ids, wf->n_stages, 0);
    free(ids);
    return UF_EINVAL;
}

static int no_output(const uf_stage *def, const uf_wf_input *in, uf_error *err) {
    UF_ERR(err, UF_EINVAL, &in->from_port_loc, "'%s' has no output '%s'", def->name, in->from_port);
    size_t n = 0;
    while (def->outputs && def->outputs[n].name) n++;
    const char **names = malloc((n + 1) * sizeof *names);
    if (!names) return UF_EINVAL;
    for (size_t i = 0; i < n; i++) names[i] = def->outputs[i].name;
    uf_hint_closest(err, in->from_port, names, n, 1);
    free(names);
    return UF_EINVAL;
}

static int check_edges(uf_workflow *wf, uf_error *err) {
    for (size_t s = 0; s < wf->n_stages; s++) {
        uf_wf_stage *st = &wf->stages[s];
        for (size_t k = 0; k < st->n_inputs; k++) {
            uf_wf_input *in = &st->inputs[k];
            long from = uf_workflow_find(wf, in->from_stage);
            if (from < 0) return unknown_stage(wf, in, err);
            in->from_index = (int)from;
            const uf_stage *pdef = wf->stages[from].def;
            const uf_port *out = find_port(pdef->outputs, in->from_port);
            if (!out) return no_output(pdef, in, err);
            const uf_port *want = find_port(st->def->inputs, in->port);
            if (want && strcmp(want->type, out->type) != 0)
                return UF_ERR(err, UF_EINVAL, &in->loc, "input '%s' of '%s' takes a %s, but '%s.%s' is a %s", in->port,
                              st->def->name, want->type, in->from_stage, in->from_port, out->type);
        }
        for (const uf_port *p = st->def->inputs; p && p->name; p++) {
            if (p->flags & UF_PORT_OPTIONAL) continue;
            size_t k = 0;
            while (k < st->n_inputs && strcmp(st->inputs[k].port, p->name) != 0) k++;
            if (k == st->n_inputs) {
                UF_ERR(err, UF_EINVAL, &st->loc, "stage '%s' needs input '%s' (a %s), which is not connected", st->id,
                       p->name, p->type);
                uf_error_hint(err, "add it under 'inputs:' as '%s: STAGE.PORT'", p->name);
                return UF_EINVAL;
            }
        }
    }
    return 0;
}

/* ---- order ----------------------------------------------------------------------------- */
static void heap_push(size_t *h, size_t *n, size_t v) {
    size_t i = (*n)++;
    for (; i > 0 && h[(i - 1) / 2] > v; i = (i - 1) / 2) h[i] = h[(i - 1) / 2];
    h[i] = v;
}

static size_t heap_pop(size_t *h, size_t *n) {
    size_t top = h[0], v = h[--(*n)], i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= *n) break;
        if (c + 1 < *n && h[c + 1] < h[c]) c++;
        if (h[c] >= v) break;
        h[i] = h[c], i = c;
    }
    if (*n) h[i] = v;
    return top;
}

/* Names the cycle through the stages with indeg > 0 left after Kahn. */
static int report_cycle(const uf_workflow *wf, const size_t *indeg, uf_error *err) {
    size_t n = wf->n_stages, start = 0;
    while (indeg[start] == 0) start++;
    long *seen = malloc(n * sizeof *seen); /* step at which the walk reached the stage */
    size_t *walk = malloc((n + 1) * sizeof *walk);
    if (!seen || !walk) {
        free(seen), free(walk);
        return UF_ERR(err, UF_EINVAL, &wf->stages[start].loc, "cycle through stage '%s'", wf->stages[start].id);
    }
    for (size_t i = 0; i < n; i++) seen[i] = -1;
    size_t len = 0, cur = start;
    while (seen[cur] < 0) { /* follow the first input whose producer is still left */
        seen[cur] = (long)len;
        walk[len++] = cur;
        const uf_wf_stage *st = &wf->stages[cur];
        size_t k = 0;
        while (indeg[st->inputs[k].from_index] == 0) k++;
        cur = (size_t)st->inputs[k].from_index;
    }
    /* walk[seen[cur]..len) goes consumer → producer; print it producer → consumer,
       starting from its smallest file index */
    size_t first = (size_t)seen[cur], m = len - first, low = 0;
    for (size_t i = 1; i < m; i++)
        if (walk[first + i] < walk[first + low]) low = i;
    char msg[480] = "cycle: ";
    size_t at = low;
    for (size_t i = 0; i <= m; i++) {
        strncat(msg, wf->stages[walk[first + at]].id, sizeof msg - strlen(msg) - 1);
        if (i < m) strncat(msg, " -> ", sizeof msg - strlen(msg) - 1);
        at = (at + m - 1) % m;
    }
    /* point at the reference that closes the cycle: in the first stage, the input from the last */
    const uf_wf_stage *head = &wf->stages[walk[first + low]];
    size_t last = walk[first + (low + 1) % m];
    const uf_loc *loc = &head->loc;
    for (size_t k = 0; k < head->n_inputs; k++)
        if ((size_t)head->inputs[k].from_index == last) {
            loc = &head->inputs[k].loc;
            break;
        }
    free(seen), free(walk);
    return UF_ERR(err, UF_EINVAL, loc, "%s", msg);
}

static int order(uf_workflow *wf, uf_error *err) {
    size_t n = wf->n_stages, ne = 0;
    for (size_t s = 0; s < n; s++) ne += wf->stages[s].n_inputs;
    size_t *indeg = calloc(n + 1, sizeof *indeg), *start = calloc(n + 2, sizeof *start);
    size_t *succ = malloc((ne + 1) * sizeof *succ), *heap = malloc((n + 1) * sizeof *heap);
    wf->order = uf_arena_alloc(wf->arena_, (n + 1) * sizeof *wf->order);
    int rc = 0;
    if (!indeg || !start || !succ || !heap || !wf->order) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        goto done;
    }
    /* successor lists in CSR form: succ[start[p] .. start[p+1]) are the consumers of p */
    for (size_t s = 0; s < n; s++)
        for (size_t k = 0; k < wf->stages[s].n_inputs; k++) start[wf->stages[s].inputs[k].from_index + 2]++;
    for (size_t p = 0; p < n; p++) start[p + 2] += start[p + 1];
    for (size_t s = 0; s < n; s++)
        for (size_t k = 0; k < wf->stages[s].n_inputs; k++) {
            succ[start[wf->stages[s].inputs[k].from_index + 1]++] = s;
            indeg[s]++;
        }
    size_t nh = 0, done_n = 0;
    for (size_t s = 0; s < n; s++)
        if (!indeg[s]) heap_push(heap, &nh, s);
    while (nh) {
        size_t s = heap_pop(heap, &nh);
        wf->order[done_n++] = s;
        for (size_t e = start[s]; e < start[s + 1]; e++)
            if (--indeg[succ[e]] == 0) heap_push(heap, &nh, succ[e]);
    }
    if (done_n < n) rc = report_cycle(wf, indeg, err);
done:
    free(indeg), free(start), free(succ), free(heap);
    return rc;
}

int uf_graph_build(uf_workflow *wf, uf_error *err) {
    int rc = check_edges(wf, err);
    return rc ? rc : order(wf, err);
}

/* ---- drawing --------------------------------------------------------------------------- */
/* Writes s with '"' and '\' escaped (dot) or as HTML entities (mermaid). */
static void put_escaped(FILE *out, const char *s, int mermaid) {
    for (; *s; s++) {
        if (*s == '"') fputs(mermaid ? "#quot;" : "\\\"", out);
        else if (*s == '\\' && !mermaid) fputs("\\\\", out);
        else fputc(*s, out);
    }
}

static void put_edge_label(FILE *out, const uf_wf_input *in, int mermaid) {
    put_escaped(out, in->from_port, mermaid);
    if (strcmp(in->from_port, in->port) != 0) {
        fputs(" → ", out);
        put_escaped(out, in->port, mermaid);
    }
}

int uf_dag_write(const uf_workflow *wf, const char *format, FILE *out, uf_error *err) {
    int mermaid = strcmp(format, "mermaid") == 0;
    if (!mermaid && strcmp(format, "dot") != 0)
        return UF_ERR(err, UF_EINVAL, NULL, "unknown dag format '%s': expected 'dot' or 'mermaid'", format);
    if (mermaid) {
        fputs("flowchart LR\n", out);
        for (size_t s = 0; s < wf->n_stages; s++) {
            fprintf(out, "  s%zu[\"", s);
            put_escaped(out, wf->stages[s].id, 1);
            fputs("<br/>(", out);
            put_escaped(out, wf->stages[s].run, 1);
            fputs(")\"]\n", out);
        }
    } else {
        fputs("digraph \"", out);
        put_escaped(out, wf->name, 0);
        fputs("\" {\n  rankdir=LR;\n  node [shape=box];\n", out);
        for (size_t s = 0; s < wf->n_stages; s++) {
            fputs("  \"", out);
            put_escaped(out, wf->stages[s].id, 0);
            fputs("\" [label=\"", out);
            put_escaped(out, wf->stages[s].id, 0);
            fputs("\\n(", out);
            put_escaped(out, wf->stages[s].run, 0);
            fputs(")\"];\n", out);
        }
    }
    for (size_t s = 0; s < wf->n_stages; s++)
        for (size_t k = 0; k < wf->stages[s].n_inputs; k++) {
            const uf_wf_input *in = &wf->stages[s].inputs[k];
            if (mermaid) {
                fprintf(out, "  s%d -->|\"", in->from_index);
                put_edge_label(out, in, 1);
                fprintf(out, "\"| s%zu\n", s);
            } else {
                fputs("  \"", out);
                put_escaped(out, in->from_stage, 0);
                fputs("\" -> \"", out);
                put_escaped(out, wf->stages[s].id, 0);
                fputs("\" [label=\"", out);
                put_edge_label(out, in, 0);
                fputs("\"];\n", out);
            }
        }
    if (!mermaid) fputs("}\n", out);
    if (ferror(out)) return UF_ERR(err, UF_EIO, NULL, "cannot write the dag");
    return 0;
}
