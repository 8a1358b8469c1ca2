# The command line as a user meets it: help, version, outputs and error messages.
set(ECHELON $<TARGET_FILE:echelon>)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
file(MAKE_DIRECTORY ${OUT})

add_test(NAME cli.version COMMAND ${ECHELON} --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^echelon [0-9]+\\.[0-9]+\\.[0-9]+")

add_test(NAME cli.help_lists_subcommands COMMAND ${ECHELON} --help)
set_tests_properties(cli.help_lists_subcommands PROPERTIES PASS_REGULAR_EXPRESSION "simulate.*validate")

add_test(NAME cli.simulate_writes_the_documented_columns
         COMMAND ${CMAKE_COMMAND} -DECHELON=${ECHELON} -DOUT=${OUT} -DDATA=${DATA}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_columns.cmake)

add_test(NAME cli.simulate_names_the_bad_torque_file_line
         COMMAND ${ECHELON} simulate --torque-file ${DATA}/bad-torque.csv --duration 1
                 --out ${OUT}/never.csv)
set_tests_properties(cli.simulate_names_the_bad_torque_file_line PROPERTIES
  PASS_REGULAR_EXPRESSION "bad-torque.csv:3: column 'tau_l': 'abc' is not a number")

add_test(NAME cli.simulate_needs_exactly_one_input
         COMMAND ${ECHELON} simulate --torque 1,1 --wheel-speed 1,1 --duration 1 --out ${OUT}/x.csv)
set_tests_properties(cli.simulate_needs_exactly_one_input PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.simulate_refuses_unknown_model
         COMMAND ${ECHELON} simulate --torque 1,1 --duration 1 --model lagrange --out ${OUT}/x.csv)
set_tests_properties(cli.simulate_refuses_unknown_model PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.fis_eval_reads_csv_and_writes_outputs
         COMMAND sh -c "printf 'dl_e,l_e\\n0,0\\n0,5\\n' | $<TARGET_FILE:echelon> fis eval ${PROJECT_SOURCE_DIR}/config/rules/tau_mag.fll")
# l_e = 0, dl_e = 0 fires ZE only (0); l_e = 5 (beyond the range) fires PL x ZE only: PM = 3.
set_tests_properties(cli.fis_eval_reads_csv_and_writes_outputs PROPERTIES
  PASS_REGULAR_EXPRESSION "^tau_mag\n0\n3\n$")

add_test(NAME cli.fis_check_lists_problems
         COMMAND ${ECHELON} fis check ${DATA}/broken.fll)
set_tests_properties(cli.fis_check_lists_problems PROPERTIES
  PASS_REGULAR_EXPRESSION "broken.fll:11: input 'x' has no term 'mid'")

add_test(NAME cli.sweep_writes_a_row_per_cell_and_the_heatmaps
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh ${ECHELON} ${PROJECT_SOURCE_DIR}
                 ${OUT}/sweep)
add_test(NAME cli.sweep_refuses_a_loss_above_one
         COMMAND ${ECHELON} sweep ${DATA}/short-circle.yaml --out ${OUT}/never --loss 0,1.5)
set_tests_properties(cli.sweep_refuses_a_loss_above_one PROPERTIES
  PASS_REGULAR_EXPRESSION "--loss: 1.5 is a probability: at most 1")
add_test(NAME cli.sweep_refuses_bad_seeds
         COMMAND ${ECHELON} sweep ${DATA}/short-circle.yaml --out ${OUT}/never --seeds 5-2)
set_tests_properties(cli.sweep_refuses_bad_seeds PROPERTIES
  PASS_REGULAR_EXPRESSION "--seeds: bad range '5-2'")
