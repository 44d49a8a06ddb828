#!/usr/bin/python3
# tests/tools/check_crate.py: checks an RO-Crate written by unwrapflow against every MUST and
# SHOULD of RO-Crate 1.1, Workflow RO-Crate 1.0, Process Run Crate 0.5, Workflow Run Crate
# 0.5 and Provenance Run Crate 0.5, after loading it as JSON-LD with the contexts kept in
# tests/data/ro-crate (no network: any other context URL is an error).
#
#   check_crate.py CRATE_DIR CONTEXTS_DIR [--packed]
#
# CRATE_DIR holds ro-crate-metadata.json and the crate's files.  --packed: the layout of
# `unwrapflow export-crate` (workflow and input files inside the crate, README.md).  Prints
# one line per requirement (ok / FAIL / gap) and exits 1 when any MUST or SHOULD fails,
# except the gaps listed in KNOWN_GAPS (what unwrapflow cannot know; docs/provenance.md).
import hashlib
import json
import os
import sys
import urllib.parse

from pyld import jsonld
import rdflib

S = "http://schema.org/"
BS = "https://bioschemas.org/"
WR = "https://w3id.org/ro/terms/workflow-run#"
DCT = "http://purl.org/dc/terms/"
RO11 = "https://w3id.org/ro/crate/1.1"
CTX_RO = "https://w3id.org/ro/crate/1.1/context"
CTX_WR = "https://w3id.org/ro/terms/workflow-run/context"
PROCESS, WORKFLOW, PROVENANCE = ("https://w3id.org/ro/wfrun/%s/0.5" % p for p in ("process", "workflow", "provenance"))
WFRO = "https://w3id.org/workflowhub/workflow-ro-crate/1.0"
COMPLETED, FAILED = S + "CompletedActionStatus", S + "FailedActionStatus"
DATATYPES = {"Boolean", "Date", "DateTime", "Number", "Float", "Integer", "Text", "Time", "URL", "DataType",
             "File", "Dataset", "Collection", "PropertyValue"}

# SHOULDs unwrapflow does not meet, and why (each must really be unmet: a gap that closes is
# reported, so this list stays true).
KNOWN_GAPS = {
    "P2-url": "unwrapflow and its stages have no home page unless the build names one (-DUF_HOME_PAGE=...; "
              "its libraries have theirs)",
}

results = []


def req(rid, level, text, ok, detail=""):
    results.append((rid, level, text, bool(ok), detail))


def main():
    crate_dir, ctx_dir = sys.argv[1], sys.argv[2]
    packed = "--packed" in sys.argv[3:]
    contexts = {CTX_RO: os.path.join(ctx_dir, "ro-crate-1.1-context.jsonld"),
                CTX_WR: os.path.join(ctx_dir, "workflow-run-context.jsonld")}

    def loader(url, options=None):
        if url not in contexts:
            raise jsonld.JsonLdError("unknown context (no network): %s" % url, "jsonld.LoadDocumentError")
        with open(contexts[url]) as f:
            return {"contentType": "application/ld+json", "contextUrl": None, "documentUrl": url, "document": json.load(f)}

    with open(os.path.join(crate_dir, "ro-crate-metadata.json")) as f:
        doc = json.load(f)
    base = "file://" + urllib.parse.quote(os.path.abspath(crate_dir)) + "/"

    # ---- JSON-LD: the terms and types all come from the two contexts ----
    terms = {}
    for url in contexts.values():
        with open(url) as f:
            terms.update(json.load(f)["@context"])
    req("RC0-context", "SHOULD", "@context is the RO-Crate 1.1 context (and the workflow-run terms)",
        doc.get("@context") == [CTX_RO, CTX_WR])
    graph = doc.get("@graph", [])
    unknown = sorted({k for e in graph for k in e if not k.startswith("@") and k not in terms} |
                     {t for e in graph for t in (e.get("@type") if isinstance(e.get("@type"), list) else [e.get("@type")])
                      if t and t not in terms})
    req("RC0-terms", "MUST", "every property and type is defined by the contexts", not unknown, ", ".join(unknown))
    expanded = jsonld.expand(doc, {"documentLoader": loader, "base": base})
    nquads = jsonld.to_rdf(expanded, {"format": "application/n-quads", "documentLoader": loader})
    g = rdflib.Graph()
    g.parse(data=nquads, format="nquads")
    req("RC0-rdf", "MUST", "the crate loads as JSON-LD into an RDF graph", len(g) > 100, "%d triples" % len(g))

    # ---- the flat graph ----
    ids = [e.get("@id") for e in graph]
    by_id = {e["@id"]: e for e in graph if "@id" in e}
    req("RC1-flat", "MUST", "@graph is flat: every nested object is a bare {@id} reference",
        all(not isinstance(v, dict) or set(v) == {"@id"} for e in graph for vs in e.values()
            for v in (vs if isinstance(vs, list) else [vs])))
    req("RC1-unique", "MUST", "@id values are unique", len(ids) == len(set(ids)) and None not in ids)

    def refs(e, key):
        v = e.get(key, [])
        return [x["@id"] for x in (v if isinstance(v, list) else [v]) if isinstance(x, dict) and "@id" in x]

    def types(e):
        t = e.get("@type", [])
        return set(t if isinstance(t, list) else [t])

    def IRI(rid):
        return rdflib.URIRef(urllib.parse.urljoin(base, rid))

    def has_type(rid, t):
        return (IRI(rid), rdflib.RDF.type, rdflib.URIRef(t)) in g

    dangling = sorted({r for e in graph for k in e if k != "@id" for r in refs(e, k)
                       if r not in by_id and not r.startswith(S)})
    req("RC1-refs", "SHOULD", "every entity referred to is described in the graph", not dangling, ", ".join(dangling))

    # ---- descriptor and root ----
    d = by_id.get("ro-crate-metadata.json", {})
    root = by_id.get("./", {})
    req("RC2-descriptor", "MUST", "the metadata descriptor is a CreativeWork about ./ conforming to RO-Crate 1.1",
        "CreativeWork" in types(d) and refs(d, "about") == ["./"] and RO11 in refs(d, "conformsTo"))
    req("W2-descriptor", "SHOULD", "the descriptor conformsTo lists RO-Crate 1.1 and Workflow RO-Crate 1.0",
        set(refs(d, "conformsTo")) >= {RO11, WFRO})
    req("RC3-root", "MUST", "the root data entity ./ is a Dataset", has_type("./", S + "Dataset"))
    dp = root.get("datePublished", "")
    req("RC3-date", "MUST", "the root has datePublished in ISO 8601", len(dp) >= 10 and dp[4] == "-" and dp[7] == "-", dp)
    req("RC3-name", "SHOULD", "the root has a name and a description", root.get("name") and root.get("description"))
    lic = refs(root, "license")
    req("RC3-license", "SHOULD", "the root has a licence entity with a name", lic and by_id.get(lic[0], {}).get("name"))
    req("W6-license", "MUST", "the crate specifies a license (Workflow RO-Crate)", lic)
    conf = refs(root, "conformsTo")
    for rid, prof, others in (("P1", PROCESS, []), ("WR1", WORKFLOW, [PROCESS, WFRO]),
                              ("PR1", PROVENANCE, [PROCESS, WORKFLOW, WFRO])):
        req(rid + "-profile", "MUST", "the root conformsTo %s, a CreativeWork entity" % prof,
            prof in conf and "CreativeWork" in types(by_id.get(prof, {})))
        if others:
            req(rid + "-others", "SHOULD", "the root also conformsTo " + ", ".join(others), set(others) <= set(conf))

    # ---- files ----
    files = [e for e in graph if "File" in types(e)]
    reach, todo = set(), ["./"]
    while todo:
        x = todo.pop()
        for r in refs(by_id.get(x, {}), "hasPart"):
            if r not in reach:
                reach.add(r)
                todo.append(r)
    req("RC4-haspart", "MUST", "every data entity is reached from the root through hasPart",
        all(f["@id"] in reach for f in files), ", ".join(f["@id"] for f in files if f["@id"] not in reach))
    bad = []
    for f in files:
        fid = f["@id"]
        path = urllib.parse.unquote(fid[7:]) if fid.startswith("file://") else os.path.join(crate_dir, urllib.parse.unquote(fid))
        if fid.startswith("file://") and packed:
            bad.append(fid + " (outside a packed crate)")
        elif not os.path.isfile(path):
            bad.append(fid + " (missing)")
        elif "sha256" not in f or "contentSize" not in f:
            bad.append(fid + " (no sha256 or contentSize)")
        else:
            with open(path, "rb") as fh:
                data = fh.read()
            if hashlib.sha256(data).hexdigest() != f["sha256"] or str(len(data)) != f["contentSize"]:
                bad.append(fid + " (sha256 or size differ)")
    req("RC4-files", "MUST", "every file exists (relative ids inside the crate) with its sha256 and contentSize",
        not bad, "; ".join(bad))
    moved = [f["@id"] for f in files if packed and f["@id"].split("/")[0] in ("workflow", "inputs") and not f.get("alternateName")]
    req("P6-renamed", "SHOULD", "a file stored under another name gives its original via alternateName", not moved, ", ".join(moved))
    if packed:
        rd = by_id.get("README.md", {})
        req("W7-readme", "SHOULD", "README.md about ./ as text/markdown",
            refs(rd, "about") == ["./"] and rd.get("encodingFormat") == "text/markdown")

    # ---- the main workflow ----
    wid = (refs(root, "mainEntity") or [None])[0]
    wf = by_id.get(wid, {})
    req("W4-main", "MUST", "the root refers to the main workflow through mainEntity", wid in by_id)
    req("W3-types", "MUST", "the main workflow is File, SoftwareSourceCode, ComputationalWorkflow (and HowTo: it has steps)",
        types(wf) >= {"File", "SoftwareSourceCode", "ComputationalWorkflow", "HowTo"} and has_type(wid, BS + "ComputationalWorkflow")
        and has_type(wid, S + "HowTo"))
    lang = refs(wf, "programmingLanguage")
    req("W5-language", "MUST", "the main workflow refers to its language, a ComputerLanguage",
        lang and "ComputerLanguage" in types(by_id.get(lang[0], {})) and by_id[lang[0]].get("name"))
    req("W8-bioschemas", "SHOULD", "the main workflow indicates Bioschemas ComputationalWorkflow conformance",
        any("bioschemas" in c for c in refs(wf, "conformsTo")))
    if any("bioschemas" in c for c in refs(wf, "conformsTo")):  # the profile's minimum properties
        missing = [k for k in ("creator", "dateCreated", "input", "license", "name", "output", "programmingLanguage",
                               "sdPublisher", "url", "version") if not wf.get(k)]
        req("W8-bioschemas-minimum", "MUST", "a workflow claiming Bioschemas ComputationalWorkflow 1.0 has its minimum "
            "properties", not missing, ", ".join(missing))
    fps = refs(wf, "input") + refs(wf, "output")
    req("WR3-params", "MUST", "the workflow's input and output are FormalParameter entities",
        fps and all("FormalParameter" in types(by_id.get(p, {})) for p in fps))
    all_fp = [e for e in graph if "FormalParameter" in types(e)]
    req("WR6-name", "SHOULD", "every FormalParameter has a name", all(p.get("name") for p in all_fp))
    req("WR6-type", "MUST", "every FormalParameter has an additionalType (File, a DataType, PropertyValue, ...)",
        all(p.get("additionalType") in DATATYPES for p in all_fp),
        ", ".join(p["@id"] for p in all_fp if p.get("additionalType") not in DATATYPES))

    # ---- actions ----
    actions = [e for e in graph if "CreateAction" in types(e)]
    runs = [a for a in actions if refs(a, "instrument") == [wid]]
    tool_actions = [a for a in actions if a not in runs]
    req("WR2-run", "MUST", "one CreateAction has the main workflow as instrument", len(runs) == 1)
    run = runs[0] if runs else {}
    req("P3-instrument", "MUST", "every CreateAction has an instrument", all(refs(a, "instrument") for a in actions))
    req("P3-mentions", "SHOULD", "every CreateAction is listed in the root's mentions",
        {a["@id"] for a in actions} <= set(refs(root, "mentions")))
    for key in ("name", "description", "endTime"):
        req("P3-" + key, "SHOULD", "every CreateAction has %s" % key, all(a.get(key) for a in actions))
    completed = [a for a in actions if refs(a, "actionStatus") != [FAILED]]
    req("P3-result", "SHOULD", "every completed CreateAction has a result", all(refs(a, "result") for a in completed))
    reused = {refs(c, "object")[0] for c in graph if "ControlAction" in types(c) and "reused" in c.get("description", "")}
    req("P3-agent", "SHOULD", "every CreateAction of this run has an agent (a Person)",
        all(refs(a, "agent") and "Person" in types(by_id[refs(a, "agent")[0]]) for a in actions if a["@id"] not in reused))
    req("P3-agent-reused", "SHOULD", "a reused CreateAction (an earlier run's) has an agent",
        all(refs(a, "agent") for a in actions if a["@id"] in reused))
    every = [e for e in graph if types(e) & {"CreateAction", "ControlAction", "OrganizeAction"}]
    req("P3-status", "MAY", "actionStatus is CompletedActionStatus or FailedActionStatus, error only on failure",
        all(refs(a, "actionStatus") in ([COMPLETED], [FAILED], []) and
            (not a.get("error") or refs(a, "actionStatus") == [FAILED]) for a in every))
    objs = {r for a in actions for k in ("object", "result") for r in refs(a, k)}
    req("P4-objects", "SHOULD", "objects and results are File, Dataset, Collection, CreativeWork or PropertyValue",
        all(types(by_id.get(o, {})) & {"File", "Dataset", "Collection", "CreativeWork", "PropertyValue"} for o in objs))
    apps = {r for a in actions for r in refs(a, "instrument")}
    req("P2-type", "MUST", "every instrument is a SoftwareApplication, SoftwareSourceCode or ComputationalWorkflow",
        all(types(by_id.get(i, {})) & {"SoftwareApplication", "SoftwareSourceCode", "ComputationalWorkflow"} for i in apps))
    soft = [e for e in graph if "SoftwareApplication" in types(e)]
    req("P2-name", "SHOULD", "every SoftwareApplication has a name", all(s.get("name") for s in soft))
    req("P2-version", "SHOULD", "every SoftwareApplication has version or softwareVersion, not both",
        all(bool(s.get("version")) != bool(s.get("softwareVersion")) for s in soft))
    if by_id.get("#unwrapflow", {}).get("url"):  # a build that names its home page closes the gap
        KNOWN_GAPS.pop("P2-url", None)
    req("P2-url", "SHOULD", "every SoftwareApplication has a url", all(s.get("url") for s in soft))
    libs = [e for e in soft if e["@id"].startswith("#library/")]
    req("P2-url-libraries", "SHOULD", "every library the engine names has its home page as url",
        all(s.get("url") for s in libs), ", ".join(s["@id"] for s in libs if not s.get("url")))

    # the workflow run's objects and results realise its parameters
    wf_in = set(refs(wf, "input"))
    run_items = refs(run, "object") + refs(run, "result")
    req("WR4-example", "SHOULD", "every object and result of the workflow run refers to its FormalParameter (exampleOfWork)",
        all(any(p in fps for p in refs(by_id.get(o, {}), "exampleOfWork")) for o in run_items))
    req("WR5-inputs", "MUST NOT", "no object of the workflow run points to a workflow FormalParameter that is not an input",
        all(p in wf_in for o in refs(run, "object") for p in refs(by_id.get(o, {}), "exampleOfWork") if p in fps))
    traces = [f for f in files if f["@id"] == "provenance.json"]
    req("WR7-trace", "SHOULD", "the engine's trace provenance.json is in the crate, about an action",
        traces and refs(traces[0], "about") and types(by_id.get(refs(traces[0], "about")[0], {})) & {"OrganizeAction", "CreateAction"})

    # ---- provenance: tools, steps, control and organize actions ----
    tools = {r for a in tool_actions for r in refs(a, "instrument")}
    req("PR2-tools", "MUST", "every tool execution's instrument is a SoftwareApplication",
        all("SoftwareApplication" in types(by_id.get(t, {})) for t in tools))
    req("PR3-haspart", "MUST", "the workflow refers to every tool it ran through hasPart", tools <= set(refs(wf, "hasPart")))
    steps = refs(wf, "step")
    howto = [e["@id"] for e in graph if "HowToStep" in types(e)]
    req("PR5-step", "MUST", "the workflow refers to every HowToStep through step", set(howto) == set(steps) and steps)
    req("PR5-workexample", "MUST", "every HowToStep refers to its tool through workExample",
        all(refs(by_id[s], "workExample") and refs(by_id[s], "workExample")[0] in refs(wf, "hasPart") for s in steps))
    pos = {s: by_id[s].get("position") for s in steps}
    tool_of_out = {}
    for s in steps:
        for c in refs(by_id[s], "connection"):
            pc = by_id.get(c, {})
            req("PR10-connection", "MUST", "a ParameterConnection joins two FormalParameters",
                all("FormalParameter" in types(by_id.get(p, {})) for p in refs(pc, "sourceParameter") + refs(pc, "targetParameter")))
    controls = [e for e in graph if "ControlAction" in types(e)]
    req("PR4-control", "SHOULD", "every tool execution is the object of a ControlAction",
        {a["@id"] for a in tool_actions} <= {o for c in controls for o in refs(c, "object")})
    req("PR4-control-refs", "MUST", "every ControlAction has a HowToStep as instrument and a CreateAction as object",
        controls and all(refs(c, "instrument") and refs(c, "instrument")[0] in howto and refs(c, "object") and
                         "CreateAction" in types(by_id.get(refs(c, "object")[0], {})) for c in controls))
    # positions respect the data flow: a step reading an output comes after the step writing it
    producer = {}
    for c in controls:
        a = by_id[refs(c, "object")[0]]
        for r in refs(a, "result"):
            producer[r] = refs(c, "instrument")[0]
    order_ok = True
    for c in controls:
        a = by_id[refs(c, "object")[0]]
        for o in refs(a, "object"):
            if o in producer and isinstance(pos.get(producer[o]), int) and isinstance(pos.get(refs(c, "instrument")[0]), int):
                order_ok &= pos[producer[o]] < pos[refs(c, "instrument")[0]]
    req("PR5-position", "MAY", "step positions follow the data flow", order_ok)
    orgs = [e for e in graph if "OrganizeAction" in types(e)]
    req("PR7-organize", "MUST", "the OrganizeAction has the engine as instrument, the workflow run as result and every "
        "ControlAction as object",
        len(orgs) == 1 and "SoftwareApplication" in types(by_id.get(refs(orgs[0], "instrument")[0], {})) and
        refs(orgs[0], "result") == [run.get("@id")] and set(refs(orgs[0], "object")) == {c["@id"] for c in controls})

    # ---- the project's own promises (issue 18) ----
    for c in controls:
        a = by_id[refs(c, "object")[0]]
        if "reused" in c.get("description", ""):
            req("UF-reused", "MUST", "a reused step points to an execution that ended before this run started",
                a.get("endTime", "") <= run.get("startTime", ""), c["@id"])
    failed = [a for a in tool_actions if refs(a, "actionStatus") == [FAILED]]
    req("UF-failed", "MUST", "a failed execution has its error text", all(a.get("error") for a in failed))
    eng = by_id.get(refs(orgs[0], "instrument")[0], {}) if orgs else {}
    req("UF-versions", "MUST", "the engine gives its version and its libraries' versions",
        eng.get("softwareVersion") and refs(eng, "softwareRequirements") and
        all(by_id[l].get("softwareVersion") for l in refs(eng, "softwareRequirements")))
    req("UF-machine", "MUST", "the engine's run names the machine", orgs and "on host" in orgs[0].get("description", ""))

    # ---- the verdict ----
    bad = 0
    for rid, level, text, ok, detail in results:
        gap = rid in KNOWN_GAPS
        word = "ok" if ok else "gap" if gap else "FAIL" if level in ("MUST", "SHOULD", "MUST NOT") else "no"
        print("%-4s %-8s %-18s %s%s" % (word, level, rid, text, (": " + detail) if detail and not ok else ""))
        if gap and not ok:
            print("     (known: %s)" % KNOWN_GAPS[rid])
        if gap and ok:
            print("FAIL %-8s %-18s a known gap is closed: update KNOWN_GAPS" % (level, rid))
            bad += 1
        bad += word == "FAIL"
    print("%d requirements checked, %d failed" % (len(results), bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
