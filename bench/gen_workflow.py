#!/usr/bin/python3
"""bench/gen_workflow.py: writes a synthetic N-stage workflow (standard library only).

A layered DAG: stage i reads the output of stage i-1 and, every `--fan` stages, a second
input from a stage `--fan` back, so the graph has long chains and some joins.  Stage types,
ports and params are options, so the same generator serves the fake stages of the engine
tests and the real registry:

    bench/gen_workflow.py 5000 > /tmp/wf5000.yaml          # tests/engine/test_stages.c
    bench/gen_workflow.py 5000 --root read_mesh --root-params '{meshfile: cell.obj}' \\
        --stage conformalized_mean_curvature_flow --in mesh --out mesh --no-pair
"""
import argparse
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int, help="number of stages")
    ap.add_argument("--root", default="t_count", help="stage type of the first stage")
    ap.add_argument("--root-params", default="{counter: c.txt}", help="params of the root (flow YAML)")
    ap.add_argument("--stage", default="t_count", help="stage type of the chain stages")
    ap.add_argument("--params", default="{counter: c.txt}", help="params of chain stages (flow YAML; "
                    "{i} is replaced by the stage number)")
    ap.add_argument("--in", dest="inp", default="in", help="input port of chain stages")
    ap.add_argument("--out", default="out", help="output port of every stage")
    ap.add_argument("--pair", default="t_pair", help="stage type joining two inputs a, b")
    ap.add_argument("--pair-params", default="{counter: c.txt}")
    ap.add_argument("--no-pair", action="store_true", help="a plain chain, no joins")
    ap.add_argument("--pairs", action="store_true",
                    help="add the joins (off by default: t_count and t_pair outputs grow with their "
                         "inputs, so joined chains of thousands of stages write tens of GB)")
    ap.add_argument("--fan", type=int, default=10, help="every FAN-th stage joins two inputs")
    a = ap.parse_args()

    w = sys.stdout.write
    w(f"name: synthetic_{a.n}\nstages:\n")
    w(f"  s0:\n    run: {a.root}\n    params: {a.root_params}\n")
    for i in range(1, a.n):
        if a.pairs and not a.no_pair and i % a.fan == 0 and i >= a.fan:
            w(f"  s{i}:\n    run: {a.pair}\n    inputs: {{a: s{i - 1}.{a.out}, b: s{i - a.fan}.{a.out}}}\n"
              f"    params: {a.pair_params}\n")
        else:
            w(f"  s{i}:\n    run: {a.stage}\n    inputs: {{{a.inp}: s{i - 1}.{a.out}}}\n"
              f"    params: {a.params.replace('{i}', str(i))}\n")


if __name__ == "__main__":
    main()
