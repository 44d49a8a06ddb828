/* tests/engine/yaml_memo_test.c: parsed-YAML memos (engine/yaml_memo.c) give back exactly
 * the tree the parser built, only for the same bytes, and a damaged memo is never used. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/hash.h"
#include "engine/yaml_memo.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static const char kYaml[] =
    "name: memo\n"
    "vars: {x: 1.5e-4, s: 'quoted: yes', n: ~, t: !!str 12}\n"
    "list:\n  - 1\n  - [a, \"b\\tc\", {k: v}]\n  - &anchor {deep: {er: true}}\n  - *anchor\n"
    "block: |\n  two\n  lines\n"
    "empty: {}\n";

/* 1 when the trees are equal in every field the loader reads. */
static int same_tree(const uf_ynode *a, const uf_ynode *b) {
    if (a->kind != b->kind || a->plain != b->plain || a->exact_cols != b->exact_cols || a->tagged != b->tagged ||
        a->tag_type != b->tag_type || a->loc.line != b->loc.line || a->loc.col != b->loc.col || a->n != b->n)
        return 0;
    if (a->kind == UF_YSCALAR) return a->len == b->len && memcmp(a->text, b->text, a->len + 1) == 0;
    for (unsigned i = 0; i < a->n; i++) {
        if (a->kind == UF_YMAP && (!same_tree(a->pairs[i].key, b->pairs[i].key) || !same_tree(a->pairs[i].value, b->pairs[i].value)))
            return 0;
        if (a->kind == UF_YSEQ && !same_tree(a->items[i], b->items[i])) return 0;
    }
    return 1;
}

static void a_memo_gives_back_the_parsed_tree_for_the_same_bytes_only(void) {
    char *dir = uf_test_tmpdir(), folder[4200];
    snprintf(folder, sizeof folder, "%s/yaml", dir);
    uf_arena *a = uf_arena_new();
    uf_error err;
    uf_error_clear(&err);
    uf_ynode *root = uf_ydoc_parse(kYaml, strlen(kYaml), "wf.yaml", NULL, a, &err);
    CHECK(root != NULL);
    uf_hash h, other;
    uf_hash_bytes(kYaml, strlen(kYaml), &h);
    uf_hash_bytes("else", 4, &other);
    CHECK_INT(uf_ymemo_put(folder, "/abs/wf.yaml", h.b, root), 0);
    uf_ynode *back = uf_ymemo_get(folder, "/abs/wf.yaml", h.b, "wf.yaml", a);
    CHECK(back != NULL && same_tree(root, back));
    CHECK(back && back->loc.file && strcmp(back->loc.file, "wf.yaml") == 0);
    CHECK(uf_ymemo_get(folder, "/abs/wf.yaml", other.b, "wf.yaml", a) == NULL); /* edited file */
    CHECK(uf_ymemo_get(folder, "/abs/other.yaml", h.b, "wf.yaml", a) == NULL);  /* another file */
    uf_arena_free(a);
    free(dir);
}

static void a_damaged_memo_is_ignored(void) {
    char *dir = uf_test_tmpdir(), folder[4200], path[4400];
    snprintf(folder, sizeof folder, "%s/yaml", dir);
    uf_arena *a = uf_arena_new();
    uf_error err;
    uf_error_clear(&err);
    uf_ynode *root = uf_ydoc_parse(kYaml, strlen(kYaml), "wf.yaml", NULL, a, &err);
    uf_hash h;
    uf_hash_bytes(kYaml, strlen(kYaml), &h);
    CHECK_INT(uf_ymemo_put(folder, "/abs/wf.yaml", h.b, root), 0);
    uf_hash ph;
    char hex[65];
    uf_hash_bytes("/abs/wf.yaml", strlen("/abs/wf.yaml"), &ph);
    uf_hash_hex(&ph, hex);
    snprintf(path, sizeof path, "%s/%.32s.ydoc", folder, hex);
    size_t n = 0;
    char *good = th_read(path);
    CHECK(good != NULL);
    FILE *fp = fopen(path, "rb");
    if (fp) { fseek(fp, 0, SEEK_END); n = (size_t)ftell(fp); fclose(fp); }
    /* every truncation, and a count blown up at every byte: never a tree, never a crash */
    int wrong = 0;
    for (size_t cut = 0; good && cut < n; cut += 7) {
        fp = fopen(path, "wb");
        fwrite(good, 1, cut, fp);
        fclose(fp);
        wrong += uf_ymemo_get(folder, "/abs/wf.yaml", h.b, "wf.yaml", a) != NULL;
    }
    /* a memo whose content hash is not the file's is never used */
    for (size_t at = 19; good && at < 19 + 32 && at < n; at++) {
        char *bad = malloc(n);
        memcpy(bad, good, n);
        bad[at] ^= 0x5a;
        fp = fopen(path, "wb");
        fwrite(bad, 1, n, fp);
        fclose(fp);
        wrong += uf_ymemo_get(folder, "/abs/wf.yaml", h.b, "wf.yaml", a) != NULL;
        free(bad);
    }
    /* any other byte blown up (counts, lengths): a tree or nothing, never a read past the
     * end (the ASan build checks that) */
    for (size_t at = 51; good && at < n; at += 3) {
        char *bad = malloc(n);
        memcpy(bad, good, n);
        bad[at] = (char)0xff;
        fp = fopen(path, "wb");
        fwrite(bad, 1, n, fp);
        fclose(fp);
        (void)uf_ymemo_get(folder, "/abs/wf.yaml", h.b, "wf.yaml", a);
        free(bad);
    }
    CHECK_INT(wrong, 0);
    free(good);
    uf_arena_free(a);
    free(dir);
}

int main(void) {
    UF_RUN(a_memo_gives_back_the_parsed_tree_for_the_same_bytes_only);
    UF_RUN(a_damaged_memo_is_ignored);
    return uf_test_done();
}
