# libFuzzer targets (meson option fuzz, clang only): the config reader and the results-file
# readers. scripts/fuzz.sh builds them (with AddressSanitizer and UBSan) and runs them; the
# test suite runs each for a bounded time on seed corpora from config/ and small results files.
fuzz_args = ['-fsanitize=fuzzer']
fuzz_config = executable('fuzz_config', 'fuzz_config.c', dependencies : [hydroshell_io_dep],
  include_directories : io_private_inc, c_args : fuzz_args, link_args : fuzz_args)
fuzz_results = executable('fuzz_results', 'fuzz_results.c', dependencies : [hydroshell_io_dep],
  include_directories : io_private_inc, c_args : fuzz_args, link_args : fuzz_args)
# Each runs for $HS_FUZZ_SECONDS (default 45: the test suite's bounded run); no timeout here,
# since scripts/fuzz.sh asks for as long as it is told.
fuzz_run = files('run.sh')
test('fuzz_config', find_program('bash'), args : [fuzz_run, fuzz_config, 'config', meson.project_source_root(),
  hydroshell_exe], suite : 'fuzz', timeout : 0, is_parallel : false)
test('fuzz_results', find_program('bash'), args : [fuzz_run, fuzz_results, 'results', meson.project_source_root(),
  hydroshell_exe], suite : 'fuzz', timeout : 0, is_parallel : false)
