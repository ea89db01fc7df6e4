bench_rhs = executable('bench_rhs', 'bench_rhs.c', dependencies : [hydroshell_dep])
benchmark('rhs', bench_rhs, timeout : 600)
# CI only checks that the benchmark builds and runs on a tiny size.
test('bench_rhs_tiny', bench_rhs, args : ['--tiny'], suite : 'bench')
