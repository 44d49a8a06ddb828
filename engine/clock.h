/* engine/clock.h: the two clock readings the engine takes — monotonic seconds for
 * durations and deadlines, and the UTC wall time as ISO 8601 for records (a stage's start,
 * a run's start and end in the provenance). */
#ifndef UF_ENGINE_CLOCK_H
#define UF_ENGINE_CLOCK_H

/* Seconds on CLOCK_MONOTONIC (to the nanosecond): only differences mean anything. */
double uf_mono_now(void);
/* The current UTC time as "2024-05-01T12:34:56.789Z" (milliseconds; 24 bytes and a NUL). */
void uf_utc_now_iso(char out[32]);

#endif
