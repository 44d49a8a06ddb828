/* stages/core/base/fminbound.h: scipy.optimize.fminbound, the bounded Brent minimiser of a
 * scalar function of one variable.
 *
 * Golden sections with parabolic steps on [lo, hi], with scipy's constants and acceptance
 * rules, so that it visits scipy's sequence of trial points: tol1 = √ε_mach·|x| + xatol/3,
 * stop when |x − mid| ≤ 2·tol1 − (b − a)/2 or after maxfun evaluations.  f is called with
 * ctx; no allocation, no error.
 */
#ifndef UF_STAGES_CORE_BASE_FMINBOUND_H
#define UF_STAGES_CORE_BASE_FMINBOUND_H

typedef double (*geo_scalar_fn)(double x, void *ctx);

/* The minimiser found; *n_evals (may be NULL) = the number of calls of f. */
double geo_fminbound(geo_scalar_fn f, void *ctx, double lo, double hi, double xatol, int maxfun,
                     int *n_evals);

#endif
