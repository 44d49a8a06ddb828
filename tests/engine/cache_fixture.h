/* tests/engine/cache_fixture.h: helpers shared by the cache tests.  Test-only code. */
#ifndef UF_TESTS_ENGINE_CACHE_FIXTURE_H
#define UF_TESTS_ENGINE_CACHE_FIXTURE_H

#include <stddef.h>

#include "engine/cache.h"

/* A new cache in a fresh temporary folder (*dir_out, caller frees via cleanup). */
uf_cache *open_fresh(char **dir_out);
/* Closes c and removes dir with everything in it; frees dir. */
void cleanup(uf_cache *c, char *dir);
/* Puts n bytes as an object through a tmp path. */
int put_bytes(uf_cache *c, const void *data, size_t n, uf_hash *h, uf_error *err);
/* SHA-256 of a string, as a test key. */
void key_of(const char *s, uf_hash *h);
/* Sets a path's atime and mtime age_s seconds into the past. */
void set_mtime(const char *path, double age_s);
/* Entries of a folder other than "." and "..". */
int count_entries(const char *dir);
/* Files being written in a cache's tmp/ folder `tmp`: its entries and those of the handles'
 * private folders (tmp/run-*), not counting those folders and their locks. */
int count_tmp_files(const char *tmp);
/* Re-hashes every object (must match its name) and parses every action (must parse);
 * failures count as test failures; *objects and *actions get the numbers seen. */
void check_integrity(uf_cache *c, int *objects, int *actions);
/* Writes s to path and ages it age_s seconds. */
void write_text(const char *path, const char *s, double age_s);

#endif
