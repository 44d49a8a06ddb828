# tests/e2e/batch_lib.sh: helpers of the batch and Slurm tests (sourced).
#   UF   the unwrapflow executable      SRC  the source tree
set -Eeuo pipefail
export UNWRAPFLOW_DURABLE=0   # scratch caches: atomic, no fsync
FAILS=0
say() { printf '[%s %s] %s\n' "${TEST_NAME:-test}" "$(date +%H:%M:%S)" "$*" >&2; }
ok() { say "ok   - $*"; }
bad() { say "FAIL - $*"; FAILS=$((FAILS + 1)); }
check() { local name=$1; shift; if "$@"; then ok "$name"; else bad "$name"; fi; }
is() { [ "$1" = "$2" ] || { say "  expected '$2', got '$1'"; return 1; }; }

# published_sums DIR: "sha256  relpath" of every published file (not the run's own records)
published_sums() {
	(cd "$1" && find . -type f ! -name provenance.json ! -name ro-crate-metadata.json ! -name 'batch.*' \
		! -name report.html -print0 | sort -z | xargs -0 sha256sum | sed 's|  \./|  |')
}

# same_results A B [EXCLUDED...]: every published file of A is in B with the same bytes and B has
# no other, except the relative paths listed (files whose bytes vary from run to run, e.g.
# iteration timings inside a record; found by nondeterministic_files)
same_results() {
	local a=$1 b=$2; shift 2
	local ex=" $* " da db
	da=$(published_sums "$a" | awk -v ex="$ex" 'index(ex, " " $2 " ") == 0')
	db=$(published_sums "$b" | awk -v ex="$ex" 'index(ex, " " $2 " ") == 0')
	[ -n "$da" ] || { say "  no published files in $a"; return 1; }
	if [ "$da" != "$db" ]; then diff <(echo "$da") <(echo "$db") | head -20 >&2; return 1; fi
}

# nondeterministic_files A B: relative paths whose bytes differ between two local runs
nondeterministic_files() {
	{ diff <(published_sums "$1") <(published_sums "$2") || true; } | awk '/^[<>]/ {print $3}' | sort -u | tr '\n' ' '
}

# same_hashes PROV_A PROV_B [EXCLUDED...]: the same stages with the same keys, input hashes and
# output hashes (outputs published only to excluded paths left out); hit or miss may differ
same_hashes() {
	python3 - "$@" <<'PY'
import json, sys
a, b, ex = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), set(sys.argv[3:])
def sig(p):
    out = {}
    for s in p["stages"]:
        outs = {k: v["sha256"] for k, v in s["outputs"].items()
                if not any(x.endswith("/" + e) or x.endswith(e) for x in v["published"] for e in ex)}
        out[s["id"]] = (s["key"], {k: v.get("sha256") for k, v in s["inputs"].items()}, outs)
    return out
sa, sb = sig(a), sig(b)
if sa != sb:
    for k in sorted(set(sa) | set(sb)):
        if sa.get(k) != sb.get(k): print("  stage", k, "\n   ", sa.get(k), "\n   ", sb.get(k), file=sys.stderr)
    sys.exit(1)
PY
}

# max_overlap PROVENANCE...: the most stages that ran at the same time, from their start and wall
max_overlap() {
	python3 - "$@" <<'PY'
import json, sys, datetime
ev = []
for f in sys.argv[1:]:
    for s in json.load(open(f))["stages"]:
        if s["cache"] != "miss" or not s["start"]: continue
        t = datetime.datetime.strptime(s["start"], "%Y-%m-%dT%H:%M:%S.%fZ").timestamp()
        ev += [(t, 1), (t + s["wall_s"], -1)]
n = m = 0
for _, d in sorted(ev, key=lambda e: (e[0], e[1])):
    n += d; m = max(m, n)
print(m)
PY
}

# csv_field FILE DATASET COLUMN
csv_field() {
	python3 - "$@" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    if r["dataset"] == sys.argv[2]: print(r[sys.argv[3]])
PY
}

# fsck_clean CACHE: unwrapflow fsck finds no problem
fsck_clean() { "$UF" fsck --cache "$1" >&2; }
