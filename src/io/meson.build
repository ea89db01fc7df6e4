git_commit_h = vcs_tag(command : ['git', 'describe', '--always', '--dirty', '--abbrev=12'],
  input : 'git_commit.h.in', output : 'git_commit.h', fallback : 'unknown')

io_deps = [hydroshell_dep, libconfig_dep, udunits_dep, hdf5_dep, hdf5_hl_dep, sundials_dep]
libhydroshell_io = static_library('hydroshell_io',
  files('units.c', 'suggest.c', 'config_keys.c', 'config_include.c', 'config_reader.c', 'config.c', 'study.c', 'h5util.c', 'output.c',
        'run_writer.c', 'results.c', 'isolate.c', 'merge.c', 'salvage.c', 'lock.c', 'batch.c', 'batch_mpi.c',
        'map_search.c', 'map_spec.c', 'config_maps.c', 'map_output.c', 'maps.c'),
  git_commit_h, include_directories : inc, dependencies : io_deps + [mpi_dep], c_args : mpi_args)
hydroshell_io_dep = declare_dependency(link_with : libhydroshell_io, include_directories : inc,
  sources : git_commit_h, dependencies : io_deps + [mpi_dep])
# The I/O layer's private headers, for the tests that exercise them directly.
io_private_inc = include_directories('.')
