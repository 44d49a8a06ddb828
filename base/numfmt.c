/* base/numfmt.c: the canonical, locale-independent spelling of a double (see numfmt.h).
 *
 * Locale independence: printf's %g writes the locale's decimal point, so the digits are
 * produced by snprintf and strtod (which agree with each other in any locale) and the
 * decimal-point bytes are then replaced by '.', without asking the locale anything and
 * without touching it (no setlocale/uselocale). */
#include "base/numfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* Rewrites snprintf's "%.Ng" output in place to the canonical spelling: the locale's
 * decimal-point bytes (whatever is not a digit, sign or 'e') become '.', and the exponent
 * loses its '+' and leading zeros.  Returns the new length. */
static size_t canonical_spelling(char *s) {
    char tmp[64];
    size_t n = 0;
    const char *p = s;
    while (*p && *p != 'e' && n + 1 < sizeof tmp) {
        if ((*p >= '0' && *p <= '9') || *p == '-') tmp[n++] = *p++;
        else {
            tmp[n++] = '.';
            while (*p && !(*p >= '0' && *p <= '9') && *p != 'e') p++;
        }
    }
    if (*p == 'e' && n + 8 < sizeof tmp) {
        tmp[n++] = 'e';
        p++;
        if (*p == '+') p++;
        else if (*p == '-') tmp[n++] = *p++;
        while (*p == '0' && p[1]) p++;
        while (*p && n + 1 < sizeof tmp) tmp[n++] = *p++;
    }
    tmp[n] = '\0';
    memcpy(s, tmp, n + 1);
    return n;
}

/* The fast path of uf_json_number for the common case, a value that is a decimal of at most
 * 15 significant digits (0.5, 1e-4, 0.006287): finds the smallest k with v = m / 10^k,
 * |m| < 10^15 (m / 10^k is one correctly rounded division of two exact doubles, so the
 * test is exact), and writes m·10^-k as %.15g would.  Any decimal of at most DBL_DIG = 15
 * significant digits survives the trip to a double and back to 15 digits, so %.15g gives
 * these very digits and the slow path would stop at 15 with the same text.  %g's rules:
 * exponent form when the decimal exponent X < -4 (X >= 15 cannot happen with |m| < 10^15),
 * trailing zeros dropped.  Returns 0 when v is not such a decimal (the caller then prints). */
static int short_decimal(double v, char *out) {
    static const double p10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    double a = fabs(v);
    int k = 0;
    long long m = 0;
    for (;; k++) {
        if (k > 22) return 0;
        double t = a * p10[k];
        if (t >= 1e15) return 0;
        m = (long long)(t + 0.5);
        if ((double)m / p10[k] == a) break;
        if (m > 0 && (double)(m - 1) / p10[k] == a) { m--; break; }
        if ((double)(m + 1) / p10[k] == a) { m++; break; }
    }
    if (m == 0) return 0;
    while (k > 0 && m % 10 == 0) { m /= 10; k--; }
    char rev[24], d[24] = {0};
    int L = 0, n = 0;
    while (m) { rev[L++] = (char)('0' + m % 10); m /= 10; }
    for (int i = 0; i < L; i++) d[i] = rev[L - 1 - i];
    int X = L - 1 - k; /* decimal exponent of the leading digit */
    if (v < 0) out[n++] = '-';
    if (X < -4) { /* d[0].d[1..]e-X */
        out[n++] = d[0];
        if (L > 1) { out[n++] = '.'; memcpy(out + n, d + 1, (size_t)(L - 1)); n += L - 1; }
        n += snprintf(out + n, 8, "e-%d", -X);
    } else if (X < 0) { /* 0.000ddd */
        out[n++] = '0';
        out[n++] = '.';
        for (int i = 0; i < -X - 1; i++) out[n++] = '0';
        memcpy(out + n, d, (size_t)L);
        n += L;
    } else { /* ddd.ddd (k > 0 here: integers took the integer path) */
        memcpy(out + n, d, (size_t)(X + 1));
        n += X + 1;
        if (L > X + 1) { out[n++] = '.'; memcpy(out + n, d + X + 1, (size_t)(L - X - 1)); n += L - X - 1; }
    }
    out[n] = '\0';
    return 1;
}

size_t uf_json_number(double v, char *out, size_t n) {
    char buf[64];
    if (!isfinite(v)) {
        snprintf(out, n, "null");
        return 0;
    }
    if (v == floor(v) && fabs(v) < 9007199254740992.0) { /* 2^53: every such integer is exact */
        long long i = (long long)v;
        unsigned long long u = i < 0 ? 0ull - (unsigned long long)i : (unsigned long long)i;
        char rev[24];
        size_t k = 0, len = 0;
        do { rev[k++] = (char)('0' + u % 10); u /= 10; } while (u);
        if (i < 0) buf[len++] = '-';
        while (k) buf[len++] = rev[--k];
        buf[len] = '\0';
    } else if (!short_decimal(v, buf)) {
        /* 17 significant digits always round-trip an IEEE double; fewer often do, and the
         * shortest that does is the canonical one. */
        for (int digits = 15; digits <= 17; digits++) {
            snprintf(buf, sizeof buf, "%.*g", digits, v);
            if (strtod(buf, NULL) == v) break;
        }
        canonical_spelling(buf);
    }
    size_t len = strlen(buf);
    if (n == 0) return 0;
    if (len >= n) len = n - 1;
    memcpy(out, buf, len);
    out[len] = '\0';
    return len;
}
