bench_rhs = executable('bench_rhs', 'bench_rhs.c', 'literal.c', dependencies : [hydroshell_dep])
benchmark('rhs', bench_rhs, timeout : 1800)
# CI only checks that the benchmarks build and run on a tiny size.
test('bench_rhs_tiny', bench_rhs, args : ['--tiny'], suite : 'bench')
bench_run = executable('bench_run', 'bench_run.c', dependencies : [hydroshell_dep])
benchmark('run', bench_run, timeout : 600)
test('bench_run_tiny', bench_run, args : ['--tiny'], suite : 'bench')
bench_peak = executable('bench_peak', 'bench_peak.c')
test('bench_peak_tiny', bench_peak, args : ['--tiny'], suite : 'bench')
