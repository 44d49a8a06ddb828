/* engine/wf_metadata.c: the `metadata:` block of a workflow file (see wf_metadata.h). */
#include "engine/wf_metadata.h"

#include <ctype.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/wf_stage.h"

static const char *const kKeys[] = {"license", "version", "url",          "keywords",
                                    "authors", "agent",   "date_created", "publisher"};
static const char *const kPersonKeys[] = {"name", "orcid", "affiliation", "email"};
enum { N_KEYS = sizeof kKeys / sizeof kKeys[0], N_PERSON_KEYS = sizeof kPersonKeys / sizeof kPersonKeys[0] };

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

static int is_null(const uf_ynode *n) { return n->kind == UF_YSCALAR && uf_ynode_type(n) == UF_SNULL; }

/* A scalar that is not null, as text; `what` names it in the message. */
static int text_of(const uf_ynode *n, const char *what, const char **out, uf_error *err) {
    if (n->kind != UF_YSCALAR || is_null(n) || !n->text[0])
        return uf_ynode_fail(err, n, "expected a string for '%s', got %s", what, uf_ynode_describe(n));
    *out = n->text;
    return 0;
}

/* The keys of mapping n must be among cands; `where` names the mapping. */
static int check_keys(const uf_ynode *n, const char *where, const char *const *cands, size_t nc, uf_error *err) {
    if (n->kind != UF_YMAP) return uf_ynode_fail(err, n, "expected a mapping for '%s', got %s", where, uf_ynode_describe(n));
    for (size_t i = 0; i < n->n; i++) {
        const uf_ynode *k = n->pairs[i].key;
        size_t j = 0;
        while (j < nc && strcmp(cands[j], k->text) != 0) j++;
        if (j < nc) continue;
        uf_ynode_fail(err, k, "unknown key '%s' in '%s'", k->text, where);
        return uf_hint_closest(err, k->text, cands, nc, 1);
    }
    return 0;
}

/* 16 characters 0000-0000-0000-000X whose last is the ISO 7064 MOD 11-2 check of the 15
 * digits before it (https://support.orcid.org/hc/articles/360006897674). */
static int orcid_ok(const char *s) {
    if (strlen(s) != 19) return 0;
    int total = 0;
    for (int i = 0, d = 0; i < 19; i++) {
        if (i % 5 == 4) {
            if (s[i] != '-') return 0;
            continue;
        }
        if (d++ == 15) {
            int check = (12 - total % 11) % 11;
            return check == 10 ? s[i] == 'X' : s[i] == '0' + check;
        }
        if (!isdigit((unsigned char)s[i])) return 0;
        total = (total + (s[i] - '0')) * 2;
    }
    return 0;
}

static int person(const uf_ynode *n, const char *where, cJSON **out, uf_error *err) {
    int rc = check_keys(n, where, kPersonKeys, N_PERSON_KEYS, err);
    if (rc) return rc;
    const uf_ynode *name = uf_ynode_get(n, "name");
    if (!name) return uf_ynode_fail(err, n, "missing 'name' in '%s'", where);
    cJSON *p = cJSON_CreateObject();
    if (!p) return oom(err);
    for (size_t k = 0; k < N_PERSON_KEYS && !rc; k++) {
        const uf_ynode *v = uf_ynode_get(n, kPersonKeys[k]);
        const char *t;
        if (!v) continue;
        if ((rc = text_of(v, kPersonKeys[k], &t, err))) break;
        if (k == 1) { /* orcid */
            static const char kPrefix[] = "https://orcid.org/";
            if (strncmp(t, kPrefix, sizeof kPrefix - 1) == 0) t += sizeof kPrefix - 1;
            if (!orcid_ok(t)) {
                rc = uf_ynode_fail(err, v, "expected an ORCID iD like '0000-0002-1825-0097' for 'orcid', got '%s'", v->text);
                break;
            }
        }
        if (!cJSON_AddStringToObject(p, kPersonKeys[k], t)) rc = oom(err);
    }
    if (rc) { cJSON_Delete(p); return rc; }
    *out = p;
    return 0;
}

/* license: an SPDX identifier (letters, digits, '.', '-', '+') or an http(s) URL. */
static int url_ok(const char *s) { return (!strncmp(s, "https://", 8) || !strncmp(s, "http://", 7)) && !strpbrk(s, " \t\"<>"); }

static int spdx_ok(const char *s) {
    for (const char *p = s; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '.' && *p != '-' && *p != '+') return 0;
    return 1;
}

/* An ISO 8601 calendar date YYYY-MM-DD with a month 01-12 and a day the month has. */
static int date_ok(const char *s) {
    if (strlen(s) != 10 || s[4] != '-' || s[7] != '-') return 0;
    for (int i = 0; i < 10; i++)
        if (i != 4 && i != 7 && !isdigit((unsigned char)s[i])) return 0;
    int y = (s[0] - '0') * 1000 + (s[1] - '0') * 100 + (s[2] - '0') * 10 + (s[3] - '0');
    int m = (s[5] - '0') * 10 + (s[6] - '0'), d = (s[8] - '0') * 10 + (s[9] - '0');
    static const int kDays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (m < 1 || m > 12 || d < 1 || d > kDays[m - 1]) return 0;
    return !(m == 2 && d == 29 && !((y % 4 == 0 && y % 100 != 0) || y % 400 == 0));
}

static int one_key(const uf_ynode *v, size_t k, cJSON *md, uf_error *err) {
    const char *t;
    int rc;
    switch (k) {
    case 0: /* license */
        if ((rc = text_of(v, "license", &t, err))) return rc;
        if (!url_ok(t) && !spdx_ok(t))
            return uf_ynode_fail(err, v, "expected an SPDX licence identifier (e.g. 'CC-BY-4.0') or a URL for 'license', got '%s'", t);
        return cJSON_AddStringToObject(md, "license", t) ? 0 : oom(err);
    case 1: /* version: a string or a number, kept as written */
        if (v->kind != UF_YSCALAR || is_null(v) || uf_ynode_type(v) == UF_SBOOL || !v->text[0])
            return uf_ynode_fail(err, v, "expected a string or a number for 'version', got %s", uf_ynode_describe(v));
        return cJSON_AddStringToObject(md, "version", v->text) ? 0 : oom(err);
    case 2: /* url */
        if ((rc = text_of(v, "url", &t, err))) return rc;
        if (!url_ok(t)) return uf_ynode_fail(err, v, "expected an http(s) URL for 'url', got '%s'", t);
        return cJSON_AddStringToObject(md, "url", t) ? 0 : oom(err);
    case 3: { /* keywords */
        if (v->kind != UF_YSEQ) return uf_ynode_fail(err, v, "expected a list of strings for 'keywords', got %s", uf_ynode_describe(v));
        cJSON *a = cJSON_AddArrayToObject(md, "keywords");
        if (!a) return oom(err);
        for (size_t i = 0; i < v->n; i++) {
            if ((rc = text_of(v->items[i], "keywords", &t, err))) return rc;
            if (!cJSON_AddItemToArray(a, cJSON_CreateString(t))) return oom(err);
        }
        return 0;
    }
    case 4: { /* authors */
        if (v->kind != UF_YSEQ) return uf_ynode_fail(err, v, "expected a list of people for 'authors', got %s", uf_ynode_describe(v));
        cJSON *a = cJSON_AddArrayToObject(md, "authors");
        if (!a) return oom(err);
        for (size_t i = 0; i < v->n; i++) {
            cJSON *p = NULL;
            if ((rc = person(v->items[i], "authors", &p, err))) return rc;
            if (!cJSON_AddItemToArray(a, p)) { cJSON_Delete(p); return oom(err); }
        }
        return 0;
    }
    case 6: /* date_created: YYYY-MM-DD */
        if ((rc = text_of(v, "date_created", &t, err))) return rc;
        if (!date_ok(t))
            return uf_ynode_fail(err, v, "expected a date like '2026-12-22' for 'date_created', got '%s'", t);
        return cJSON_AddStringToObject(md, "date_created", t) ? 0 : oom(err);
    default: { /* agent, publisher: a person */
        cJSON *p = NULL;
        if ((rc = person(v, kKeys[k], &p, err))) return rc;
        if (!cJSON_AddItemToObject(md, kKeys[k], p)) {
            cJSON_Delete(p);
            return oom(err);
        }
        return 0;
    }
    }
}

int uf_wf_metadata_build(const uf_ynode *node, cJSON **out, uf_error *err) {
    *out = NULL;
    int rc = node && !is_null(node) ? check_keys(node, "metadata", kKeys, N_KEYS, err) : 0;
    if (rc) return rc;
    cJSON *md = cJSON_CreateObject();
    if (!md) return oom(err);
    for (size_t k = 0; k < N_KEYS && !rc && node && !is_null(node); k++) {
        const uf_ynode *v = uf_ynode_get(node, kKeys[k]);
        if (v && !is_null(v)) rc = one_key(v, k, md, err);
    }
    if (rc) { cJSON_Delete(md); return rc; }
    *out = md;
    return 0;
}
