"""Where a run's time goes, by phase, from `perf report` text (issue 11, README "Performance").

    perf record -o R.data build/bin/crater run --spec S.json --out R.h5
    perf report -i R.data --no-children --sort symbol -g none | grep % > R.txt
    /usr/bin/python3 tests/benchmark/perf_phases.py BEFORE.txt AFTER.txt

Prints a Markdown table: the share of all samples (both threads) in each phase. The phases
are groups of the solver's symbols; libm's pow/log/exp count with the HJC update and cbrt with
the coupling (a bound particle's h), the libgomp addresses and kernel samples as waiting.
"""
import re, sys
rules = [
  ('element kinematics', ['calc_kinematics_for_elems']),
  ('element hourglass + stress force', ['calc_viscous_hourglass_batches', 'gather_batch_state', 'calc_stored_hourglass']),
  ('element material update (HJC)', ['HjcMaterial', 'update_element_at_centre', 'calc_material_update', '__ieee754_pow', '__ieee754_log', 'scalbn', 'frexp', 'pow@', 'log@', '__ieee754_exp', 'exp@']),
  ('element viscosity, step, assembly, nodes', ['calc_bulk_viscosity', 'calc_stable_dt', 'ElementForces', 'integrate_nodes', 'refresh_min_dt']),
  ('erosion', ['ElementErosion']),
  ('SPH search: bound candidates, images', ['ReachMap', 'build_neighbours', 'add_mirror_images', 'add_unsorted', 'extend_active_box']),
  ('SPH search: grid sort, lists', ['NeighbourGrid']),
  ('SPH search: bound lists / participants', ['add_bound_lists', 'find_bound_participants', '__introsort', 'insertion_sort']),
  ('SPH gather', ['gather_entries']),
  ('SPH pair forces', ['calc_pair_forces', 'add_active_pair_forces']),
  ('SPH state pass', ['sum_pairs', 'calc_state_for_particles', 'book_force_energy', 'integrate_active']),
  ('coupling (bound particles, their forces)', ['SphCoupling', '__cbrt', 'cbrt@']),
  ('contact', ['Contact', 'project_on', 'collect_candidates', 'SurfaceFaces', 'tangents_and_residual', 'closest_face', 'neighbourhood_speed']),
  ('resistance budget', ['TargetWorkBudget']),
  ('OpenMP waiting, kernel', ['0x0000', '[k]']),
]
def classify(line):
    for name, keys in rules:
        if any(k in line for k in keys): return name
    return 'other'
out = {}
if len(sys.argv) < 2:
    sys.exit(__doc__)
for path in sys.argv[1:]:
    d = {}
    for line in open(path):
        m = re.match(r'\s*([\d.]+)%\s+(.*)', line)
        if not m: continue
        d[classify(m.group(2))] = d.get(classify(m.group(2)), 0.0) + float(m.group(1))
    out[path] = d
names = [n for n, _ in rules] + ['other']
print('| phase | ' + ' | '.join(sys.argv[1:]) + ' |')
print('|---|' + '---:|' * (len(sys.argv) - 1))
for n in names:
    print('| %s | ' % n + ' | '.join('%.1f' % out[p].get(n, 0.0) for p in sys.argv[1:]) + ' |')
