#!/usr/bin/env python3
# tests/tools/reference_signatures.py: extract u-Unwrap3D's function signatures and the seed's calls
"""Writes two tables for tests/stages/reference_signatures_test.c:

  tests/data/reference_signatures.tsv   function, argument, kind, default (a JSON value or
                                        python:<source text> when the default is not a literal)
  tests/data/seed_calls.tsv             call number, function, argument, value (JSON or
                                        python:<source text>)

from the reference's source (a bare git mirror, read with git show) and the seed notebook's text.
Rerun when the reference or the seed changes:

  python3 tests/tools/reference_signatures.py \
      --mirror /work/.mirror/DanuserLab+u-unwrap3D/repo --commit 496a468 \
      --seed /work/shared/seed/000_66398b292a7eaa56.txt --out tests/data
"""
import argparse
import ast
import json
import os
import re
import subprocess


def git(mirror, *args):
    return subprocess.run(["git", "-C", mirror, *args], check=True, capture_output=True,
                          text=True).stdout


def value_text(node, source):
    """A JSON spelling of a literal default, else python:<its source text>."""
    try:
        v = ast.literal_eval(node)
        if isinstance(v, tuple):
            v = list(v)
        return json.dumps(v)
    except (ValueError, SyntaxError, TypeError):
        return "python:" + ast.get_source_segment(source, node).replace("\t", " ").replace("\n", " ")


def signatures(mirror, commit):
    rows = []
    files = [p for p in git(mirror, "ls-tree", "-r", "--name-only", commit).split()
             if p.startswith("unwrap3D/") and p.endswith(".py")]
    seen = set()
    for path in sorted(files):
        source = git(mirror, "show", f"{commit}:{path}")
        tree = ast.parse(source)
        module = path[:-3].replace("/", ".")
        for node in tree.body:                      # module-level functions only
            if not isinstance(node, ast.FunctionDef):
                continue
            a = node.args
            pos = a.posonlyargs + a.args
            first_default = len(pos) - len(a.defaults)
            for i, arg in enumerate(pos):
                if i < first_default:
                    rows.append((module, node.name, arg.arg, "required", ""))
                else:
                    rows.append((module, node.name, arg.arg, "default",
                                 value_text(a.defaults[i - first_default], source)))
            for arg, d in zip(a.kwonlyargs, a.kw_defaults):
                rows.append((module, node.name, arg.arg, "required" if d is None else "default",
                             "" if d is None else value_text(d, source)))
            seen.add(node.name)
    return rows


CALL = re.compile(r"\b(meshtools|segmentation|vol_colors|uzip|topo_tools|image_fn)\.(\w+)\(")


ASSIGN = re.compile(r"^(\w+)\s*=\s*([^#\n]+)", re.M)


def seed_literals(text, end, spans):
    """The seed's variables assigned a literal (total_shrinkwrap_iters = 100) before `end`,
    outside the calls' argument lists (spans)."""
    names = {}
    for m in ASSIGN.finditer(text, 0, end):
        if any(a <= m.start() < b for a, b in spans):
            continue
        try:
            names[m.group(1)] = ast.literal_eval(m.group(2).strip())
        except (ValueError, SyntaxError):
            names.pop(m.group(1), None)
    return names


def seed_value(node, src, names):
    """A keyword's value; a bare name the seed assigned a literal to is resolved."""
    if isinstance(node, ast.Name) and node.id in names and not isinstance(names[node.id], str):
        return json.dumps(names[node.id])
    return value_text(node, src)


def seed_calls(seed):
    text = open(seed, encoding="utf-8").read()
    rows = []
    spans = []
    n = 0
    for m in CALL.finditer(text):
        depth, i = 0, m.end() - 1
        in_str = None
        while i < len(text):                        # the matching closing parenthesis
            c = text[i]
            if in_str:
                if c == in_str:
                    in_str = None
            elif c in "'\"":
                in_str = c
            elif c == "#":
                i = text.index("\n", i) - 1
            elif c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
                if depth == 0:
                    break
            i += 1
        src = text[m.start():i + 1]
        call = ast.parse(src, mode="eval").body
        n += 1
        names = seed_literals(text, m.start(), spans)
        spans.append((m.end(), i))
        for kw in call.keywords:
            rows.append((n, m.group(2), kw.arg, seed_value(kw.value, src, names)))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mirror", required=True)
    ap.add_argument("--commit", default="HEAD")
    ap.add_argument("--seed", required=True)
    ap.add_argument("--out", required=True)
    o = ap.parse_args()
    commit = git(o.mirror, "rev-parse", o.commit).strip()
    with open(os.path.join(o.out, "reference_signatures.tsv"), "w", encoding="utf-8") as f:
        f.write(f"# u-Unwrap3D {commit}: module\tfunction\targument\tkind\tdefault"
                " (made by tests/tools/reference_signatures.py)\n")
        for r in signatures(o.mirror, commit):
            f.write("\t".join(map(str, r)) + "\n")
    with open(os.path.join(o.out, "seed_calls.tsv"), "w", encoding="utf-8") as f:
        f.write(f"# {os.path.basename(o.seed)}: call\tfunction\targument\tvalue"
                " (made by tests/tools/reference_signatures.py)\n")
        for r in seed_calls(o.seed):
            f.write("\t".join(map(str, r)) + "\n")


if __name__ == "__main__":
    main()
