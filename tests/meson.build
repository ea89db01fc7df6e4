reference_lib = static_library('hsreference', 'reference.c', dependencies : [m_dep])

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
  'jacobian' : 'test_jacobian.c',
  'strain' : 'test_strain.c',
}
foreach name, src : unit_tests
  exe = executable('test_' + name, src,
    dependencies : [hydroshell_dep],
    link_with : reference_lib)
  test(name, exe, suite : 'unit', timeout : 300)
endforeach

integrate = executable('test_integrate', 'test_integrate.c', dependencies : [hydroshell_dep])
test('integrate', integrate, suite : 'integration', timeout : 900)
