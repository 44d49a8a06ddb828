/* tests/engine/hash_test.c: SHA-256 vectors, file hashing, hex, canonical JSON.
 *
 * SHA-256 is checked against the FIPS 180-2 vectors and, for files larger than the read
 * buffer, against coreutils' sha256sum (an independent implementation) when present.
 * Canonical JSON is checked for key order, number forms and escapes by construction, against
 * Python's json module (sort_keys, no spaces) on documents without fractional numbers, for
 * round-trip of random doubles, and under a comma-decimal locale (generated with localedef
 * into the build folder when the system has none; skipped when that fails too).
 */
#include <cjson/cJSON.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/hash.h"
#include "tests/test.h"

static void hex_of_bytes(const char *s, size_t n, char out[65]) {
    uf_hash h;
    uf_hash_bytes(s, n, &h);
    uf_hash_hex(&h, out);
}

static void sha256_should_match_the_fips_vectors(void) {
    char hex[65];
    hex_of_bytes("", 0, hex);
    CHECK_STR(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    hex_of_bytes("abc", 3, hex);
    CHECK_STR(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    const char *two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    hex_of_bytes(two, strlen(two), hex);
    CHECK_STR(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    char *million = malloc(1000000);
    memset(million, 'a', 1000000);
    hex_of_bytes(million, 1000000, hex);
    CHECK_STR(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    free(million);
}

/* Writes n pseudo-random bytes (xorshift, seeded) to path and returns them. */
static unsigned char *write_random_file(const char *path, size_t n, uint64_t seed) {
    unsigned char *b = malloc(n ? n : 1);
    for (size_t i = 0; i < n; i++) {
        seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
        b[i] = (unsigned char)(seed >> 24);
    }
    FILE *f = fopen(path, "wb");
    fwrite(b, 1, n, f);
    fclose(f);
    return b;
}

static void hashing_a_file_should_equal_hashing_its_bytes_across_buffer_boundaries(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/f.bin", dir);
    const size_t sizes[] = {0, 1, 63, 64, 65, (1u << 20) - 1, 1u << 20, (1u << 20) + 1, 3u * (1u << 20) + 17};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        unsigned char *b = write_random_file(path, sizes[i], 88172645463325252ull + i);
        uf_hash a, f;
        uf_error err = {0};
        uf_hash_bytes(b, sizes[i], &a);
        CHECK_OK(uf_hash_file(path, &f, &err), &err);
        CHECK(uf_hash_equal(&a, &f));
        free(b);
    }
    /* an independent implementation on the largest file */
    if (access("/usr/bin/sha256sum", X_OK) == 0) {
        char cmd[4400], line[200] = "", hex[65];
        uf_hash f;
        uf_error err = {0};
        CHECK_OK(uf_hash_file(path, &f, &err), &err);
        uf_hash_hex(&f, hex);
        snprintf(cmd, sizeof cmd, "/usr/bin/sha256sum '%s'", path);
        FILE *p = popen(cmd, "r");
        if (p && fgets(line, sizeof line, p)) line[64] = '\0';
        if (p) pclose(p);
        CHECK_STR(line, hex);
    } else {
        uf_test_skip("sha256sum not installed: no cross-check of uf_hash_file");
    }
    unlink(path);
    rmdir(dir);
    free(dir);
}

static void hashing_a_missing_file_should_name_it(void) {
    uf_hash h;
    uf_error err = {0};
    CHECK_INT(uf_hash_file("/nonexistent/unwrapflow-x.bin", &h, &err), UF_EIO);
    CHECK(strstr(err.msg, "'/nonexistent/unwrapflow-x.bin'") != NULL);
}

static void hex_should_round_trip_and_reject_malformed_text(void) {
    uint64_t s = 12345;
    for (int k = 0; k < 100; k++) {
        uf_hash h, back;
        char hex[65];
        for (int i = 0; i < 32; i++) { s = s * 6364136223846793005ull + 1442695040888963407ull; h.b[i] = (unsigned char)(s >> 56); }
        uf_hash_hex(&h, hex);
        CHECK_INT(strlen(hex), 64);
        CHECK(strspn(hex, "0123456789abcdef") == 64);
        CHECK_INT(uf_hash_from_hex(hex, &back), 0);
        CHECK(uf_hash_equal(&h, &back));
    }
    uf_hash h;
    CHECK_INT(uf_hash_from_hex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD", &h), 0);
    char hex[65];
    uf_hash_hex(&h, hex);
    CHECK_STR(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK_INT(uf_hash_from_hex("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015a", &h), UF_EINVAL);
    CHECK_INT(uf_hash_from_hex("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad0", &h), UF_EINVAL);
    CHECK_INT(uf_hash_from_hex("ga7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad", &h), UF_EINVAL);
    CHECK_INT(uf_hash_from_hex("", &h), UF_EINVAL);
    CHECK_INT(uf_hash_from_hex(NULL, &h), UF_EINVAL);
}

static char *canon_of(const char *json) {
    cJSON *v = cJSON_Parse(json);
    if (!v) return strdup("(parse error)");
    char *s = uf_json_canonical(v);
    cJSON_Delete(v);
    return s;
}

#define CHECK_CANON(in, out) do { char *s_ = canon_of(in); CHECK_STR(s_, out); free(s_); } while (0)

static void canonical_json_should_sort_keys_bytewise_and_drop_whitespace(void) {
    CHECK_CANON("{ \"b\" : 1, \"a\" : { \"d\" : [ 1 , 2 ], \"c\" : \"x\" } }", "{\"a\":{\"c\":\"x\",\"d\":[1,2]},\"b\":1}");
    /* bytewise: 'B' 0x42 < '_' 0x5f < 'a' 0x61 < 'ab' < 'é' 0xc3 */
    CHECK_CANON("{\"\xc3\xa9\":0,\"ab\":0,\"a\":0,\"_\":0,\"B\":0}", "{\"B\":0,\"_\":0,\"a\":0,\"ab\":0,\"\xc3\xa9\":0}");
    CHECK_CANON("[]", "[]");
    CHECK_CANON("{}", "{}");
    CHECK_CANON("[true,false,null,{}]", "[true,false,null,{}]");
}

static void canonical_json_should_write_numbers_in_one_form(void) {
    CHECK_CANON("[1, 1.0, 1e0, -0.0, 100, 1e2, -7]", "[1,1,1,0,100,100,-7]");
    CHECK_CANON("[9007199254740991, -9007199254740991]", "[9007199254740991,-9007199254740991]");
    /* from 2^53 on: the shortest round-trip form, which may still look like an integer */
    CHECK_CANON("[9007199254740992, 1e17, 1152921504606846976]", "[9007199254740992,1e17,1.152921504606847e18]");
    CHECK_CANON("[0.1, 0.5, 1e-5, 1.5e-7, 2.5e300, 1e100]", "[0.1,0.5,1e-5,1.5e-7,2.5e300,1e100]");
    CHECK_CANON("[1.0000000000000002, 0.30000000000000004]", "[1.0000000000000002,0.30000000000000004]");
    CHECK_CANON("[0.3333333333333333]", "[0.3333333333333333]");
    char buf[64];
    CHECK_INT(uf_json_number(NAN, buf, sizeof buf), 0);
    CHECK_STR(buf, "null");
    CHECK_INT(uf_json_number(-INFINITY, buf, sizeof buf), 0);
    CHECK_INT(uf_json_number(0.25, buf, sizeof buf), 4);
    CHECK_STR(buf, "0.25");
}

/* Random bit patterns: the canonical text reads back to the same double, uses the fewest of
 * 15/16/17 digits, and has no '+', ',' or spaces. */
/* The spelling uf_json_number promises, computed the slow way: the fewest of 15, 16, 17
 * significant digits of %g that read back, the exponent without '+' or leading zeros. */
static void reference_number(double v, char *out, size_t n) {
    char buf[64];
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (strtod(buf, NULL) == v) break;
    }
    size_t k = 0;
    for (const char *p = buf; *p && k + 1 < n; p++) {
        if (*p == '+') continue;
        if (*p == '0' && k > 0 && (out[k - 1] == 'e' || (out[k - 1] == '-' && k > 1 && out[k - 2] == 'e')) && p[1])
            continue;
        out[k++] = *p;
    }
    out[k] = '\0';
}

static void short_decimals_should_print_as_printf_would(void) {
    uint64_t s = 0x2545F4914F6CDD1Dull;
    int checked = 0;
    for (int i = 0; i < 60000; i++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double v;
        if (i % 2 == 0) { /* m / 10^k: the decimals people write (0.5, 1e-4, 0.006287) */
            long long m = (long long)(s >> 11) % (i % 4 == 0 ? 1000 : 1000000000000000LL);
            int k = (int)((s >> 3) % 24);
            v = (double)m / pow(10, k) * (s & 1 ? -1 : 1);
        } else {
            memcpy(&v, &s, sizeof v);
            if (i % 3 == 0) v = ldexp((double)(s >> 11) / 9007199254740992.0, (int)(s % 60) - 30);
        }
        if (!isfinite(v) || v == floor(v)) continue;
        char got[64], want[64];
        uf_json_number(v, got, sizeof got);
        reference_number(v, want, sizeof want);
        if (strcmp(got, want) != 0) {
            CHECK_STR(got, want);
            fprintf(stderr, "  for %.17g\n", v);
            break;
        }
        checked++;
    }
    CHECK(checked > 30000);
}

static void canonical_numbers_should_round_trip_with_fewest_digits(void) {
    uint64_t s = 0x9E3779B97F4A7C15ull;
    int checked = 0;
    for (int k = 0; k < 20000; k++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double v;
        memcpy(&v, &s, sizeof v);
        if (!isfinite(v)) continue;
        if (k % 3 == 0) v = ldexp((double)(s >> 11) / 9007199254740992.0, (int)(s % 60) - 30); /* everyday magnitudes */
        char buf[64], shorter[400];
        uf_json_number(v, buf, sizeof buf);
        if (strtod(buf, NULL) != v) { CHECK(strtod(buf, NULL) == v); fprintf(stderr, "  %s\n", buf); break; }
        CHECK(strpbrk(buf, "+, ") == NULL);
        int digits = 0, leading = 1; /* significant digits: leading zeros do not count */
        for (const char *p = buf; *p && *p != 'e'; p++) {
            if (*p < '0' || *p > '9') continue;
            if (*p == '0' && leading) continue;
            leading = 0;
            digits++;
        }
        if (digits > 15 && strchr(buf, '.')) {
            snprintf(shorter, sizeof shorter, "%.*g", digits - 1, v);
            if (strtod(shorter, NULL) == v) {
                CHECK(strtod(shorter, NULL) != v);
                fprintf(stderr, "  %s has a shorter form %s\n", buf, shorter);
                break;
            }
        }
        checked++;
    }
    CHECK(checked > 10000);
}

static void canonical_strings_should_use_minimal_escapes(void) {
    cJSON *v = cJSON_CreateString("a\"b\\c/\n\t\x01\x1f\x7f\xc3\xa9");
    char *s = uf_json_canonical(v);
    CHECK_STR(s, "\"a\\\"b\\\\c/\\n\\t\\u0001\\u001f\x7f\xc3\xa9\"");
    free(s);
    cJSON_Delete(v);
}

static void equal_values_should_hash_equal_and_different_values_differently(void) {
    cJSON *a = cJSON_Parse("{\"stage\":\"cmcf\",\"params\":{\"delta\":0.0001,\"max_iter\":50}}");
    cJSON *b = cJSON_Parse("{\"params\":{\"max_iter\":50.0,\"delta\":1e-4},\"stage\":\"cmcf\"}");
    cJSON *c = cJSON_Parse("{\"params\":{\"max_iter\":50,\"delta\":5e-4},\"stage\":\"cmcf\"}");
    uf_hash ha, hb, hc;
    uf_error err = {0};
    CHECK_OK(uf_hash_json(a, &ha, &err), &err);
    CHECK_OK(uf_hash_json(b, &hb, &err), &err);
    CHECK_OK(uf_hash_json(c, &hc, &err), &err);
    CHECK(uf_hash_equal(&ha, &hb));
    CHECK(!uf_hash_equal(&ha, &hc));
    /* and the hash is SHA-256 of the canonical text */
    char *text = uf_json_canonical(a), hex1[65], hex2[65];
    uf_hash hx;
    uf_hash_bytes(text, strlen(text), &hx);
    uf_hash_hex(&hx, hex1);
    uf_hash_hex(&ha, hex2);
    CHECK_STR(hex1, hex2);
    free(text);
    cJSON_Delete(a);
    cJSON_Delete(b);
    cJSON_Delete(c);
}

static void hashing_should_refuse_nan_and_duplicate_keys_naming_the_path(void) {
    cJSON *v = cJSON_Parse("{\"params\":{\"w\":[1,2]}}");
    cJSON *w = cJSON_GetObjectItem(cJSON_GetObjectItem(v, "params"), "w");
    cJSON_ReplaceItemInArray(w, 1, cJSON_CreateNumber(NAN));
    char *s = uf_json_canonical(v);
    CHECK_STR(s, "{\"params\":{\"w\":[1,null]}}");
    free(s);
    uf_hash h;
    uf_error err = {0};
    CHECK_INT(uf_hash_json(v, &h, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'params.w[1]'") != NULL);
    cJSON_Delete(v);

    v = cJSON_Parse("{\"a\":1,\"a\":2}");
    s = uf_json_canonical(v);
    CHECK_STR(s, "{\"a\":1,\"a\":2}");
    free(s);
    uf_error_clear(&err);
    CHECK(uf_json_canonical_strict(v, &err) == NULL);
    CHECK_INT(err.code, UF_EINVAL);
    CHECK(strstr(err.msg, "'a'") != NULL);
    cJSON_Delete(v);
}

/* Python's json with sort_keys and compact separators is canonical too for documents
 * without fractional numbers (it writes floats as repr, e.g. 1e-05), so they must agree. */
static void canonical_json_should_agree_with_python_on_integer_documents(void) {
    if (access("/usr/bin/python3", X_OK) != 0) { uf_test_skip("/usr/bin/python3 absent"); return; }
    const char *doc = "{\"z\":[3,-4,{\"y\":null,\"x\":true}],\"\xc3\xa9t\xc3\xa9\":\"tab\\there \\\"q\\\" \\\\ \\u0002\","
                      "\"A\":{\"b\":{\"c\":{}}},\"n\":123456789012345,\"e\":[],\"k\\n\":\"\xe2\x82\xac\"}";
    char *dir = uf_test_tmpdir(), path[4200], cmd[8600], out[4096] = "";
    snprintf(path, sizeof path, "%s/doc.json", dir);
    FILE *f = fopen(path, "wb");
    fputs(doc, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 -c \"import json,sys;sys.stdout.write(json.dumps(json.load(open('%s',"
             "encoding='utf-8')),sort_keys=True,separators=(',',':'),ensure_ascii=False))\"", path);
    FILE *p = popen(cmd, "r");
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = '\0';
    if (p) pclose(p);
    char *ours = canon_of(doc);
    CHECK_STR(ours, out);
    free(ours);
    unlink(path);
    rmdir(dir);
    free(dir);
}

/* Switches LC_NUMERIC to a locale with a decimal comma; returns 1 on success. */
static int use_comma_locale(void) {
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (setlocale(LC_NUMERIC, names[i])) return 1;
    /* none installed: build one into the build folder once (about 2 s) */
    const char *bin = getenv("UF_BINARY_DIR");
    if (!bin || access("/usr/bin/localedef", X_OK) != 0) return 0;
    char dir[4096], cmd[12600];
    snprintf(dir, sizeof dir, "%s/test-locales", bin);
    snprintf(cmd, sizeof cmd, "test -d '%s/de_DE.UTF-8' || { mkdir -p '%s' && /usr/bin/localedef -i de_DE -f UTF-8 "
             "'%s/de_DE.UTF-8' >/dev/null 2>&1; }", dir, dir, dir);
    if (system(cmd) != 0) return 0;
    setenv("LOCPATH", dir, 1);
    return setlocale(LC_NUMERIC, "de_DE.UTF-8") != NULL;
}

static void canonical_json_should_not_depend_on_the_locale(void) {
    const char *doc = "{\"d\":[0.5,1e-5,1.0000000000000002,-2.5e300,3],\"s\":\"1,5\"}";
    char *before = canon_of(doc);
    if (!use_comma_locale()) { uf_test_skip("no comma-decimal locale available"); free(before); return; }
    char probe[32];
    snprintf(probe, sizeof probe, "%.1f", 1.5);
    CHECK_STR(probe, "1,5"); /* the locale really is active */
    char *after = canon_of(doc);
    CHECK_STR(after, before);
    CHECK_STR(after, "{\"d\":[0.5,1e-5,1.0000000000000002,-2.5e300,3],\"s\":\"1,5\"}");
    setlocale(LC_NUMERIC, "C");
    free(before);
    free(after);
}

int main(void) {
    UF_RUN(sha256_should_match_the_fips_vectors);
    UF_RUN(hashing_a_file_should_equal_hashing_its_bytes_across_buffer_boundaries);
    UF_RUN(hashing_a_missing_file_should_name_it);
    UF_RUN(hex_should_round_trip_and_reject_malformed_text);
    UF_RUN(canonical_json_should_sort_keys_bytewise_and_drop_whitespace);
    UF_RUN(canonical_json_should_write_numbers_in_one_form);
    UF_RUN(canonical_numbers_should_round_trip_with_fewest_digits);
    UF_RUN(short_decimals_should_print_as_printf_would);
    UF_RUN(canonical_strings_should_use_minimal_escapes);
    UF_RUN(equal_values_should_hash_equal_and_different_values_differently);
    UF_RUN(hashing_should_refuse_nan_and_duplicate_keys_naming_the_path);
    UF_RUN(canonical_json_should_agree_with_python_on_integer_documents);
    UF_RUN(canonical_json_should_not_depend_on_the_locale);
    return uf_test_done();
}
