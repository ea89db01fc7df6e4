hydroshell_exe = executable('hydroshell', 'main.c', 'info.c',
  dependencies : [hydroshell_io_dep], install : true)
