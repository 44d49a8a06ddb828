"""bench/vs_reference.py: u-Unwrap3D and unwrapflow on the same mesh, one after the other, and the
ratios per step (cMCF, area-distortion flow).  Run through bench/vs_reference.sh, which sets
up the reference (shared/tools/u-unwrap3d-reference) first.

For each mesh, back to back, --repeat times:
  reference  meshtools.conformalized_mean_curvature_flow(max_iter=50, delta=1e-4,
             rescale_output=True, conformalize=True, solver='scipy') and the change point
             (find_all_curvature_cutoff_index, the seed's arguments); when the picked cMCF
             mesh is genus 0: iterative_tutte_spherical_map (the seed's arguments) on it and
             area_distortion_flow_relax_sphere(delta=0.1, stepsize=1) for --relax-iters
             iterations, S_ref = the picked cMCF mesh (as run_oracle.py does);
  ours       build/vs_reference_bench cmcf MESH and adf SPHERE SREF N, on the reference's own
             Tutte sphere and S_ref, with OMP_NUM_THREADS = each of --threads.
Time inside each library call is recorded by run_oracle.py's timers; the conservative cMCF
ratio takes the reference's time less its numpy principal-curvature stand-in (libigl's C++
would be faster; README of the tool).  Wall seconds are noisy on a shared machine: the
load average is printed before each side, and CPU-second ratios are printed as well."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def load():
    return '%.2f %.2f %.2f' % os.getloadavg()


def write_obj(path, V, F):
    with open(path, 'w') as fh:
        for v in V:
            fh.write('v %.17g %.17g %.17g\n' % tuple(v))
        for f in F:
            fh.write('f %d %d %d\n' % (f[0] + 1, f[1] + 1, f[2] + 1))


def reference(ro, mesh_path, relax_iters, work):
    """The reference's steps on mesh_path; returns the figures and the adf input files."""
    import trimesh
    import unwrap3D.Mesh.meshtools as meshtools
    out = {'load_start': load()}
    mesh = meshtools.read_mesh(mesh_path, keep_largest_only=True)
    summary = {'steps': {}}
    with ro.Step(summary, 'cmcf'):
        U, _, meas = meshtools.conformalized_mean_curvature_flow(
            mesh, max_iter=50, rescale_output=True, delta=1e-4, conformalize=True, robust_L=False,
            mollify_factor=1e-5, solver='scipy')
    rec = summary['steps']['cmcf']
    fn = rec['functions']
    g = np.asarray(meas['gauss_curvature_iter'], dtype=float)
    inds = meshtools.find_all_curvature_cutoff_index(g, avg_fnc=np.nanmean, absval=True, winsize=15,
                                                     min_peak_height=1e-7, min_peak_distance=5)
    ind = int(inds[0]) if len(inds) else 0
    out['cmcf'] = {'wall_s': rec['wall_s'], 'cpu_s': rec['cpu_s'],
                   'principal_curvature_s': fn.get('igl.principal_curvature', {}).get('total_s', 0.0),
                   'spsolve_s': fn.get('scipy.sparse.linalg.spsolve', {}).get('total_s', 0.0),
                   'iterations': int(U.shape[-1] - 1), 'inds': [int(i) for i in inds]}
    sref = mesh.copy()
    sref.vertices = U[..., ind].copy()
    if int(sref.euler_number) != 2 or relax_iters <= 0:
        out['adf'] = None
        return out, None
    with ro.Step(summary, 'tutte'):
        sph, _ = meshtools.iterative_tutte_spherical_map(sref.vertices, sref.faces, deltaL=5e-3, min_iter=5,
                                                         max_iter=25, mollify_factor=1e-5, scale=1.)
    sphere = sref.copy()
    sphere.vertices = sph
    out['load_adf'] = load()
    with ro.Step(summary, 'adf'):
        _, _, dist = meshtools.area_distortion_flow_relax_sphere(sphere, sref, max_iter=relax_iters, delta=0.1,
                                                                 stepsize=1, debugviz=False)
        t_end = time.perf_counter()
        per = ro.tqdm_loop_durations(relax_iters, t_end)
    rec = summary['steps']['adf']
    curve = np.hstack([np.mean(d) for d in dist])
    rising = np.arange(len(curve))[:-1][np.sign(np.diff(curve)) > 0]
    pick = int(rising[0]) if len(rising) else -1
    out['adf'] = {'wall_s': rec['wall_s'], 'cpu_s': rec['cpu_s'], 'iterations': len(dist),
                  'median_iter_s': float(np.median(per)) if per else float('nan'),
                  'spsolve_s': rec['functions'].get('scipy.sparse.linalg.spsolve', {}).get('total_s', 0.0),
                  'pick': pick, 'value_at_pick': float(curve[pick]) if pick >= 0 else None}
    files = (os.path.join(work, 'sphere.obj'), os.path.join(work, 'sref.obj'))
    write_obj(files[0], sphere.vertices, sphere.faces)
    write_obj(files[1], sref.vertices, sref.faces)
    return out, files


def ours(bench, args, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    res = subprocess.run([bench] + args, env=env, check=True, capture_output=True, text=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('meshes', nargs='+')
    ap.add_argument('--ref', required=True, help='shared/tools/u-unwrap3d-reference')
    ap.add_argument('--bench', required=True, help='build/vs_reference_bench')
    ap.add_argument('--relax-iters', type=int, default=50)
    ap.add_argument('--repeat', type=int, default=1)
    ap.add_argument('--threads', default='1,2')
    ap.add_argument('--json', help='also write every figure here')
    a = ap.parse_args()
    sys.path.insert(0, a.ref)
    import run_oracle as ro
    ro.warmup()
    ro.install_timers()
    threads = [int(t) for t in a.threads.split(',')]
    allres = []
    for mesh in a.meshes:
        for rep in range(a.repeat):
            with tempfile.TemporaryDirectory(prefix='uf_vsref.') as work:
                r, files = reference(ro, os.path.abspath(mesh), a.relax_iters, work)
                o = {'load_start': load()}
                for t in threads:
                    o['cmcf_t%d' % t] = ours(a.bench, ['cmcf', mesh], t)
                    if files:
                        o['adf_t%d' % t] = ours(a.bench, ['adf', files[0], files[1], str(a.relax_iters)], t)
            allres.append({'mesh': mesh, 'repeat': rep, 'reference': r, 'ours': o})
            report(mesh, rep, r, o, threads)
    if a.json:
        with open(a.json, 'w') as fh:
            json.dump(allres, fh, indent=1)


def fmt(x):
    return 'none' if x is None else '%.12g' % x


def report(mesh, rep, r, o, threads):
    c = r['cmcf']
    print('== %s (run %d): %d vertices; load before the reference %s, before ours %s'
          % (os.path.basename(mesh), rep + 1, o['cmcf_t%d' % threads[0]]['nv'], r['load_start'], o['load_start']))
    cons = c['wall_s'] - c['principal_curvature_s']
    print('cMCF  reference %.2f s wall (%.2f s CPU; principal-curvature stand-in %.2f s, spsolve %.2f s), '
          'change points %s' % (c['wall_s'], c['cpu_s'], c['principal_curvature_s'], c['spsolve_s'], c['inds']))
    cpu_frac = cons / c['wall_s'] if c['wall_s'] > 0 else float('nan')
    for t in threads:
        q = o['cmcf_t%d' % t]
        print('      ours %d thread%s %.2f s wall (%.2f s CPU, %s), change points %s%s:  %.1fx wall, %.1fx less the '
              'stand-in; CPU %.1fx, %.1fx less the stand-in'
              % (t, 's' if t > 1 else ' ', q['wall_s'], q['cpu_s'], q['solver'], q['inds'],
                 '' if q['inds'] == c['inds'] else ' (DIFFERENT)', c['wall_s'] / q['wall_s'], cons / q['wall_s'],
                 c['cpu_s'] / q['cpu_s'], c['cpu_s'] * cpu_frac / q['cpu_s']))
    d = r.get('adf')
    if not d:
        print('adf   skipped (the picked cMCF mesh is not genus 0)')
        return
    print('adf   reference %.3f s per iteration (median of %d; %.2f s wall, %.2f s CPU in all), pick %d, value %s'
          % (d['median_iter_s'], d['iterations'], d['wall_s'], d['cpu_s'], d['pick'], fmt(d['value_at_pick'])))
    for t in threads:
        q = o['adf_t%d' % t]
        print('      ours %d thread%s %.4f s per iteration (median of %d; %.2f s wall, %.2f s CPU), pick %d, value '
              '%s:  %.1fx per iteration, CPU %.1fx'
              % (t, 's' if t > 1 else ' ', q['median_iter_s'], q['iterations'], q['wall_s'], q['cpu_s'], q['pick'],
                 fmt(q['value_at_pick']), d['median_iter_s'] / q['median_iter_s'],
                 (d['cpu_s'] / d['iterations']) / (q['cpu_s'] / q['iterations'])))
    sys.stdout.flush()


if __name__ == '__main__':
    main()
