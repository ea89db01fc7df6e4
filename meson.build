project('hydroshell', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
add_project_arguments(cc.get_supported_arguments([
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes', '-Wconversion', '-Wno-sign-conversion',
  '-Wdouble-promotion', '-Wundef', '-fno-math-errno']), language : 'c')
# The default build targets plain x86-64 (SSE2) and runs anywhere; -Dnative=true lets the
# compiler use the build machine's vector units (benchmarks/RESULTS.md compares the two).
if get_option('native')
  add_project_arguments('-march=native', language : 'c')
endif
# aligned_alloc and M_PI-free code need nothing beyond C17; POSIX for clock_gettime.
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')

m_dep = cc.find_library('m', required : true)

# SUNDIALS 6.4.1 on Debian ships a CMake package and no pkg-config file.
sundials_modules = ['SUNDIALS::cvode_shared', 'SUNDIALS::nvecserial_shared',
                    'SUNDIALS::sunmatrixdense_shared', 'SUNDIALS::sunlinsoldense_shared',
                    'SUNDIALS::sunmatrixsparse_shared', 'SUNDIALS::sunlinsolklu_shared']
sundials_dep = dependency('SUNDIALS', method : 'cmake', modules : sundials_modules,
                          required : false)
if not sundials_dep.found()
  sundials_libs = []
  foreach l : ['sundials_cvode', 'sundials_nvecserial', 'sundials_sunmatrixdense',
               'sundials_sunlinsoldense', 'sundials_sunmatrixsparse', 'sundials_sunlinsolklu']
    sundials_libs += cc.find_library(l, required : true)
  endforeach
  sundials_dep = declare_dependency(dependencies : sundials_libs)
endif
klu_dep = declare_dependency(
  dependencies : cc.find_library('klu', required : true),
  include_directories : include_directories('/usr/include/suitesparse'))
if not cc.has_header('klu.h', include_directories : include_directories('/usr/include/suitesparse'))
  error('klu.h not found: install libsuitesparse-dev')
endif
# LAPACK (dsygvd, dpotrf) and BLAS for the exponential integrator's modal basis: Debian's
# OpenBLAS, single-threaded (libopenblas-serial-dev), since batches already run one process
# per core; any other LAPACK that pkg-config finds also works, only slower.
lapack_dep = dependency('openblas', required : false)
if not lapack_dep.found()
  lapack_dep = declare_dependency(dependencies : [dependency('lapack', required : true),
                                                  dependency('blas', required : true)])
endif
if not cc.has_function('dsygvd_', dependencies : lapack_dep) or not cc.has_function('dgemv_', dependencies : lapack_dep)
  error('LAPACK with dsygvd_ and BLAS with dgemv_ not found: install libopenblas-serial-dev')
endif
# libsundials-dev pulls in the MPI build of HDF5, which a bare 'hdf5' would resolve to.
hdf5_dep = dependency('hdf5-serial', required : true)
# Debian names the serial high-level library (dimension scales) libhdf5_serial_hl.
hdf5_hl_dep = cc.find_library('hdf5_serial_hl', required : true)
libconfig_dep = dependency('libconfig', required : true)
udunits_dep = dependency('udunits', required : true)
# MPI spreads batches over processes (hydroshell run under mpirun); without it the command
# runs serially and says so when launched by mpirun.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))
mpi_args = mpi_dep.found() ? ['-DHS_HAVE_MPI=1'] : []

inc = include_directories('include')

# The public version header (HS_VERSION from the project's version above).
subdir('include/hydroshell')
# The physics core: parameters, shell, jet root, quadrature, model, integrators, events, runs.
subdir('src/core')
# Config files, results files and batches: the layer between the core and the CLI.
subdir('src/io')
# The command line; defined here so that it is build/hydroshell.
hydroshell_exe = executable('hydroshell', 'src/cli/main.c', 'src/cli/info.c',
  dependencies : [hydroshell_io_dep], install : true)

subdir('tests')
subdir('benchmarks')
