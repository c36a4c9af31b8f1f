# Regression suite, run by `make regress` (part of `make check`) as
#   cd tests && BD_BIN=<path to boomdyn> ctest --output-on-failure
# Each test is a shell script under regress/, run from the repository root
# (tests run in this file's directory, so "..").
macro(bd_test name script)
  add_test(${name} sh -c "cd .. && sh tests/regress/${script}")
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endmacro()
bd_test(accel_ordern_vs_dense accel_agree.sh)
bd_test(accel_contract accel_contract.sh)
bd_test(check_all_cases check_cases.sh)
bd_test(bad_inputs_exit_2 bad_inputs.sh)
bd_test(paper_wisp_extrusion wisp_extrusion.sh)
bd_test(paper_wisp_retraction wisp_retraction.sh)
bd_test(paper_tether_runaway tether.sh)
bd_test(chain20_ordern_vs_dense chain20.sh)
bd_test(static_tipload_by_run static_tipload.sh)
bd_test(spatial_cases spatial_cases.sh)
bd_test(oscillating_base oscillating_base.sh)
bd_test(deploy_check_at_time deploy_check_at_time.sh)
bd_test(rerun_saved_case rerun_case.sh)
