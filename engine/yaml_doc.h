/* engine/yaml_doc.h: a YAML document as a tree of nodes with their line:col, and the arena
 * the tree lives in.
 *
 * libyaml hands out events; the workflow loader wants a tree it can merge (extends), walk
 * and point into when something is wrong.  uf_ydoc_parse builds that tree in one pass:
 * every node records where it starts (1-based), scalars keep their text and whether they
 * were plain (typed by the YAML 1.2 core schema) or quoted (always strings), mappings keep
 * their pairs in file order and are checked for duplicate keys, aliases point at the
 * anchored node.  Everything (nodes, strings, arrays) comes from one uf_arena and is freed
 * with it in one call.
 */
#ifndef UF_ENGINE_YAML_DOC_H
#define UF_ENGINE_YAML_DOC_H

#include <stddef.h>

#include "base/error.h"

/* ---- arena: bump allocator, freed as a whole ------------------------------------------ */
typedef struct uf_arena uf_arena;
uf_arena *uf_arena_new(void);            /* NULL when out of memory */
void uf_arena_free(uf_arena *a);         /* frees every block; accepts NULL */
/* Zeroed, 16-byte-aligned memory owned by the arena; NULL when out of memory. */
void *uf_arena_alloc(uf_arena *a, size_t n);
char *uf_arena_strndup(uf_arena *a, const char *s, size_t n);
char *uf_arena_strdup(uf_arena *a, const char *s);

/* ---- nodes ------------------------------------------------------------------------------- */
typedef enum uf_ynode_kind { UF_YSCALAR, UF_YMAP, UF_YSEQ } uf_ynode_kind;

/* The YAML 1.2 core-schema type of a scalar. */
typedef enum uf_scalar_type { UF_SNULL, UF_SBOOL, UF_SINT, UF_SFLOAT, UF_SSTR } uf_scalar_type;

typedef struct uf_ynode uf_ynode;
typedef struct uf_ypair {
    uf_ynode *key;   /* always a scalar */
    uf_ynode *value;
} uf_ypair;

struct uf_ynode { /* 56 bytes: a 5000-stage workflow has ~70k nodes */
    uf_loc loc;          /* start of the node; loc.file borrowed from the parse call */
    const char *origin;  /* "--set a.b=1" when the node came from an override (then loc.line
                            is 0), NULL for nodes read from a file */
    char *text;          /* scalars: NUL-terminated value (after YAML unescaping) */
    union {
        uf_ypair *pairs; /* mappings: n pairs in file order */
        uf_ynode **items;/* sequences: n items */
    };
    unsigned len;        /* scalars: bytes in text */
    unsigned n;
    unsigned char kind;  /* uf_ynode_kind */
    unsigned char plain; /* 1: plain scalar, typed by the core schema; 0: quoted string */
    unsigned char exact_cols; /* 1: written on one line exactly as `text` (+1 for a quote),
                                 so byte i of text sits at column loc.col + quoted + i */
    unsigned char tagged;     /* 1: an explicit !!str/!!int/... tag set `tag_type` */
    unsigned char tag_type;   /* uf_scalar_type */
    unsigned char substituted;/* set once ${var}s have been replaced (see engine/vars.h) */
};

/* Parses `len` bytes of YAML holding one document.  Nodes are allocated in `arena` and
 * their loc.file is `file` (borrowed: must outlive the tree); `origin`, when non-NULL, is
 * stored in every node instead of a location (for values given on the command line).
 * Returns the root node (an empty document gives a null scalar), or NULL with err set on a
 * syntax error (at libyaml's position), a duplicate key (at the second occurrence), a
 * non-scalar key, an unknown tag, or more than one document. */
uf_ynode *uf_ydoc_parse(const char *data, size_t len, const char *file, const char *origin,
                        uf_arena *arena, uf_error *err);

/* Type of a scalar node: its tag if any, else the core schema for plain scalars, else
 * string. */
uf_scalar_type uf_ynode_type(const uf_ynode *n);
/* Core-schema type of plain text (null, ~, true, 12, 0x1f, 1.0e-4, .inf, ...). */
uf_scalar_type uf_scalar_resolve(const char *text, size_t len);
/* Numeric value of an int/float scalar's text (0x.., 0o.., .inf, .nan handled). */
double uf_scalar_number(const char *text);

/* The value of key `key` in mapping `map`, or NULL (linear; for small mappings). */
uf_ynode *uf_ynode_get(const uf_ynode *map, const char *key);
/* "a mapping", "a sequence", "a string", "an integer", ... for messages. */
const char *uf_ynode_describe(const uf_ynode *n);

/* Deep merge: mappings merge key by key (overlay's value wins, merged recursively; keys
 * only in overlay are appended in overlay order); anything else is replaced by overlay.
 * New nodes come from `arena`; unchanged subtrees are shared.  NULL when out of memory. */
uf_ynode *uf_ynode_merge(const uf_ynode *base, const uf_ynode *overlay, uf_arena *arena);

/* Sets err (UF_EINVAL) for a problem with node `n`: at its location, or, for a node from
 * an override, with the context "in override '<origin>'".  Returns UF_EINVAL. */
int uf_ynode_fail(uf_error *err, const uf_ynode *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Same, pointing at byte `offset` of a scalar's text when its columns are exact. */
int uf_ynode_fail_at(uf_error *err, const uf_ynode *n, size_t offset, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
