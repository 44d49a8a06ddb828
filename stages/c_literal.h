/* stages/c_literal.h: text as a C string literal, for the build tools that write C source
 * (table_gen.c, registry_gen.c). */
#ifndef UF_STAGES_C_LITERAL_H
#define UF_STAGES_C_LITERAL_H

#include <stdio.h>

/* Writes s to f as a C string literal, or NULL when s is NULL.  Bytes outside printable
 * ASCII, and '?' (no trigraphs), are written as octal escapes, so the literal's bytes are
 * s's bytes whatever the compiler's source character set. */
void c_literal(FILE *f, const char *s);

#endif
