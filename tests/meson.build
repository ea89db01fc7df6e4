reference_lib = static_library('hsreference', 'reference.c', dependencies : [m_dep], include_directories : inc)

unit_tests = {
  'params' : 'test_params.c',
  'quadrature' : 'test_quadrature.c',
  'shell' : 'test_shell.c',
  'jetroot' : 'test_jetroot.c',
  'projection' : 'test_projection.c',
  'added_mass' : 'test_added_mass.c',
  'convergence' : 'test_convergence.c',
  'rigid_start' : 'test_rigid_start.c',
  'model' : 'test_model.c',
  'mass_solve' : 'test_mass_solve.c',
  'quadrature_rule' : 'test_quadrature_rule.c',
  'jacobian' : 'test_jacobian.c',
  'strain' : 'test_strain.c',
  'peaks' : 'test_peaks.c',
  'validity' : 'test_validity.c',
}
foreach name, src : unit_tests
  exe = executable('test_' + name, src,
    dependencies : [hydroshell_dep],
    link_with : reference_lib)
  test(name, exe, suite : 'unit', timeout : 300)
endforeach

wagner_test = executable('test_wagner', 'test_wagner.c', dependencies : [hydroshell_dep],
  include_directories : core_private_inc)
test('wagner', wagner_test, suite : 'unit', timeout : 300)

wagner_runs = executable('test_wagner_runs', 'test_wagner_runs.c', dependencies : [hydroshell_dep])
test('wagner_runs', wagner_runs, suite : 'integration', timeout : 900)

integrate = executable('test_integrate', 'test_integrate.c', dependencies : [hydroshell_dep])
exponential = executable('test_exponential', 'test_exponential.c', dependencies : [hydroshell_io_dep])
test('exponential', exponential, args : [meson.project_source_root() / 'config' / 'paper'],
  suite : 'integration', timeout : 900)
test('integrate', integrate, suite : 'integration', timeout : 900)

# The exponential integrator's phi functions and modal basis (private headers from src/core/).
modal_test = executable('test_modal', 'test_modal.c', dependencies : [hydroshell_dep],
  include_directories : include_directories('../src/core'))
test('modal', modal_test, suite : 'unit')
# The table of integrators: complete, each under its own name (a private header of src/core/).
steppers_test = executable('test_steppers', 'test_steppers.c', dependencies : [hydroshell_dep],
  include_directories : include_directories('../src/core'))
test('steppers', steppers_test, suite : 'unit')

# Config files, results files, batches (the I/O layer; its private headers for the key table).
config_test = executable('test_config', 'test_config.c', dependencies : [hydroshell_io_dep],
  include_directories : io_private_inc)
test('config', config_test, args : [meson.project_source_root() / 'docs' / 'config.md'], suite : 'unit')
config_maps_test = executable('test_config_maps', 'test_config_maps.c', dependencies : [hydroshell_io_dep])
test('config_maps', config_maps_test, args : [meson.project_source_root() / 'docs' / 'config.md'], suite : 'unit')
# The threshold search and the adaptive map on synthetic regime functions (no physics).
map_search_test = executable('test_map_search', 'test_map_search.c', dependencies : [hydroshell_io_dep])
test('map_search', map_search_test, suite : 'unit')
# A run's key: every member that decides the results, and nothing else (the name, build order).
run_key_test = executable('test_run_key', 'test_run_key.c', dependencies : [hydroshell_io_dep])
test('run_key', run_key_test, suite : 'unit')
output_test = executable('test_output', 'test_output.c', dependencies : [hydroshell_io_dep])
test('output', output_test, suite : 'unit', timeout : 300)

# The command line and crash behaviour (h5py from Debian's python3-h5py, hence /usr/bin).
system_python = find_program('/usr/bin/python3', required : true)
# A kill inside HDF5's flush at the moment it leaves a file cut short (LD_PRELOAD, test_cli).
cut_shim = shared_library('cut_at_flush', 'shim/cut_at_flush.c', dependencies : [cc.find_library('dl')],
  install : false)
test('cli', system_python, args : [files('test_cli.py'), hydroshell_exe, cut_shim.full_path()], suite : 'cli',
  timeout : 900, depends : [cut_shim])
# Maps on real runs: the rigid circle's closed-form boundary, thresholds against uniform sweeps,
# /maps in the file, info, --only/--shard, SIGKILL and --resume, mpirun (the cli suite, so under
# the sanitizers too); the steel threshold against a 0.01 mm sweep (integration: release only).
test('maps', system_python, args : [files('test_maps.py'), hydroshell_exe], suite : 'cli', timeout : 1500)
test('maps_steel', system_python, args : [files('test_maps.py'), hydroshell_exe, '--real'], suite : 'integration',
  timeout : 900)
# Studies that grow: runs reused by key after an edited config, --reuse, a map's raised cap.
# The file as netCDF-4 readers see it (xarray, h5netcdf and netCDF4 from Debian's packages).
test('netcdf', system_python, args : [files('test_netcdf.py'), hydroshell_exe], suite : 'cli', timeout : 300)
test('reuse', system_python, args : [files('test_reuse.py'), hydroshell_exe], suite : 'cli', timeout : 600)
# No data lost: locking, replacement, damaged files, signals, random kills (bounded counts here;
# scripts/stress.sh runs the long version).
test('reliability', system_python, args : [files('test_reliability.py'), hydroshell_exe], suite : 'cli',
  timeout : 1200)
# /study: its rows against the run groups in every file a path writes, read by xarray's engines.
test('study', system_python, args : [files('test_study.py'), hydroshell_exe], suite : 'cli', timeout : 600)
# tools/plot on small results files (matplotlib from Debian's python3-matplotlib).
test('plot', system_python, args : [files('test_plot.py'), hydroshell_exe], suite : 'cli', timeout : 600)

# Batches over MPI, shards and merge (needs the MPI build and mpirun).
mpirun = find_program('mpirun', required : false)
if mpi_dep.found() and mpirun.found()
  test('mpi', system_python, args : [files('test_mpi.py'), hydroshell_exe], suite : 'mpi', timeout : 900)
endif

# Static analysis of the sources (cppcheck, installed by scripts/setup.sh).
test('lint', find_program('bash'), args : [meson.project_source_root() / 'scripts' / 'lint.sh'], suite : 'lint',
  timeout : 300)

# The include graph's checker on temporary trees with a circle and upward includes, and on this tree.
test('include_graph', system_python, args : [files('test_include_graph.py')], suite : 'lint', timeout : 120)

# libFuzzer targets (scripts/fuzz.sh; built only with -Dfuzz=true and clang).
if get_option('fuzz')
  subdir('fuzz')
endif
