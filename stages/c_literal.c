/* stages/c_literal.c: text as a C string literal (see c_literal.h). */
#include "stages/c_literal.h"

void c_literal(FILE *f, const char *s) {
    if (!s) { fputs("NULL", f); return; }
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c >= 0x20 && *c < 0x7f && *c != '?') fputc(*c, f);
        else fprintf(f, "\\%03o", *c);
    }
    fputc('"', f);
}
