git_commit_h = vcs_tag(command : ['git', 'describe', '--always', '--dirty', '--abbrev=12'],
  input : 'store/git_commit.h.in', output : 'git_commit.h', fallback : 'unknown')

# One library, a folder per concern (docs/architecture.md); a folder includes only the headers
# of the folders below it (scripts/include_graph.py, in lint):
#   maps -> batch -> store -> study -> search -> core;  config -> study
io_sources = {
  'search' : ['map_search.c'],
  'study' : ['suggest.c', 'config_keys.c', 'study.c', 'run_key.c', 'map_spec.c'],
  'config' : ['units.c', 'config_include.c', 'config_reader.c', 'config.c', 'config_maps.c'],
  'store' : ['h5util.c', 'keys.c', 'pool.c', 'output.c', 'run_writer.c', 'results.c', 'isolate.c', 'merge.c', 'salvage.c', 'family.c', 'partial.c', 'study_table.c'],
  'batch' : ['batch.c', 'batch_mpi.c'],
  'maps' : ['map_output.c', 'maps.c', 'study_run.c'],
}
io_files = []
foreach dir, names : io_sources
  foreach n : names
    io_files += files(dir / n)
  endforeach
endforeach

io_deps = [hydroshell_dep, libconfig_dep, udunits_dep, hdf5_dep, hdf5_hl_dep, sundials_dep]
libhydroshell_io = static_library('hydroshell_io', io_files,
  git_commit_h, include_directories : inc, dependencies : io_deps + [mpi_dep], c_args : mpi_args)
hydroshell_io_dep = declare_dependency(link_with : libhydroshell_io, include_directories : inc,
  sources : git_commit_h, dependencies : io_deps + [mpi_dep])
# The I/O layer's private headers ("store/family.h", ...), for the tests that exercise them directly.
io_private_inc = include_directories('.')
