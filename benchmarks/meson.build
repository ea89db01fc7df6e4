bench_rhs = executable('bench_rhs', 'bench_rhs.c', 'literal.c', dependencies : [hydroshell_dep])
benchmark('rhs', bench_rhs, timeout : 1800)
# CI only checks that the benchmarks build and run on a tiny size.
test('bench_rhs_tiny', bench_rhs, args : ['--tiny'], suite : 'bench')
bench_run = executable('bench_run', 'bench_run.c', dependencies : [hydroshell_dep])
benchmark('run', bench_run, timeout : 600)
test('bench_run_tiny', bench_run, args : ['--tiny'], suite : 'bench')
bench_peak = executable('bench_peak', 'bench_peak.c')
test('bench_peak_tiny', bench_peak, args : ['--tiny'], suite : 'bench')
bench_workprec = executable('bench_workprec', 'bench_workprec.c', dependencies : [hydroshell_dep],
  include_directories : include_directories('../src/core'))
benchmark('workprec', bench_workprec, timeout : 3600)
test('bench_workprec_tiny', bench_workprec, args : ['--tiny'], suite : 'bench')
bench_batch = executable('bench_batch', 'bench_batch.c', dependencies : [hydroshell_io_dep])
test('bench_batch_tiny', bench_batch,
  args : [meson.project_source_root() / 'benchmarks' / 'sweep200.cfg', meson.current_build_dir() / 'bench_batch_tiny.h5',
          '--limit', '2'], suite : 'bench')
bench_linalg = executable('bench_linalg', 'bench_linalg.c', dependencies : [hydroshell_dep],
  include_directories : include_directories('../src/core'))
benchmark('linalg', bench_linalg, timeout : 600)
test('bench_linalg_tiny', bench_linalg, args : ['--tiny'], suite : 'bench')
bench_paper = executable('bench_paper', 'bench_paper.c', dependencies : [hydroshell_io_dep])
test('bench_paper_tiny', bench_paper,
  args : ['--tiny', meson.project_source_root() / 'config' / 'paper' / 'steel_depths.cfg',
          meson.project_source_root() / 'config' / 'paper' / 'rigid.cfg'], suite : 'bench')
bench_modes = executable('bench_modes', 'bench_modes.c', dependencies : [hydroshell_dep],
  include_directories : include_directories('../src/core'))
benchmark('modes', bench_modes, timeout : 3600)
test('bench_modes_tiny', bench_modes, args : ['--tiny'], suite : 'bench')
bench_quad = executable('bench_quad', 'bench_quad.c', dependencies : [hydroshell_dep])
benchmark('quad', bench_quad, timeout : 3600)
test('bench_quad_tiny', bench_quad, args : ['--tiny'], suite : 'bench')
