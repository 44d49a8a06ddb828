/* stages/core/base/fminbound.c: scipy.optimize.fminbound (see fminbound.h). */
#include "stages/core/base/fminbound.h"

#include <math.h>

/* Bounded Brent minimisation (golden sections with parabolic steps) on [lo, hi], with
 * scipy's constants and acceptance rules: tol1 = √ε_mach·|x| + xatol/3, stop when
 * |x − mid| ≤ 2·tol1 − (b − a)/2. */
double geo_fminbound(geo_scalar_fn f, void *ctx, double lo, double hi, double xatol, int maxfun,
                     int *n_evals) {
    const double sqrt_eps = sqrt(2.2e-16), golden = 0.5 * (3.0 - sqrt(5.0));
    double a = lo, b = hi, fulc = a + golden * (b - a), nfc = fulc, xf = fulc;
    double rat = 0, e = 0, x = xf, fx = f(x, ctx);
    int num = 1;
    double ffulc = fx, fnfc = fx, xm = 0.5 * (a + b);
    double tol1 = sqrt_eps * fabs(xf) + xatol / 3.0, tol2 = 2.0 * tol1;
    while (fabs(xf - xm) > tol2 - 0.5 * (b - a)) {
        int use_golden = 1;
        if (fabs(e) > tol1) {
            use_golden = 0;
            double r = (xf - nfc) * (fx - ffulc), q = (xf - fulc) * (fx - fnfc);
            double p = (xf - fulc) * q - (xf - nfc) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) p = -p;
            q = fabs(q);
            r = e, e = rat;
            if (fabs(p) < fabs(0.5 * q * r) && p > q * (a - xf) && p < q * (b - xf)) {
                rat = (p + 0.0) / q;
                x = xf + rat;
                if (x - a < tol2 || b - x < tol2) {
                    double d = xm - xf, si = (d > 0) - (d < 0) + (d == 0);
                    rat = tol1 * si;
                }
            } else {
                use_golden = 1;
            }
        }
        if (use_golden) {
            e = xf >= xm ? a - xf : b - xf;
            rat = golden * e;
        }
        double si = (rat > 0) - (rat < 0) + (rat == 0);
        x = xf + si * fmax(fabs(rat), tol1);
        double fu = f(x, ctx);
        num++;
        if (fu <= fx) {
            if (x >= xf) a = xf;
            else b = xf;
            fulc = nfc, ffulc = fnfc;
            nfc = xf, fnfc = fx;
            xf = x, fx = fu;
        } else {
            if (x < xf) a = x;
            else b = x;
            if (fu <= fnfc || nfc == xf) {
                fulc = nfc, ffulc = fnfc;
                nfc = x, fnfc = fu;
            } else if (fu <= ffulc || fulc == xf || fulc == nfc) {
                fulc = x, ffulc = fu;
            }
        }
        xm = 0.5 * (a + b);
        tol1 = sqrt_eps * fabs(xf) + xatol / 3.0;
        tol2 = 2.0 * tol1;
        if (num >= maxfun) break;
    }
    if (n_evals) *n_evals = num;
    return xf;
}
