hydroshell_sources = files(
  'error.c',
  'params.c',
  'quadrature.c',
  'jetroot.c',
  'shell.c',
  'linalg.c',
  'model.c',
  'strain.c',
  'jacobian.c',
  'events.c',
  'names.c',
  'wagner.c',
  'run.c',
  'run_context.c',
  'peaks.c',
  'validity.c',
  'integrate_cvode.c',
  'integrate_rk4.c',
  'oscillator.c',
  'modal.c',
  'integrate_exponential.c',
)

libhydroshell = static_library('hydroshell', hydroshell_sources,
  include_directories : inc,
  dependencies : [m_dep, sundials_dep, klu_dep, lapack_dep])
hydroshell_dep = declare_dependency(link_with : libhydroshell, include_directories : inc,
  dependencies : [m_dep, sundials_dep, klu_dep, lapack_dep])
# The core's private headers, for the tests that exercise them directly.
core_private_inc = include_directories('.')
