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
add_test(NAME cli.sweep_refuses_an_ns3_scenario
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh
                 "network.model: ns3: its channel decides every delay and loss"
                 -- ${ECHELON} sweep ${DATA}/radio-switch.yaml --out ${OUT}/never)
add_test(NAME cli.sweep_refuses_bad_seeds
         COMMAND ${ECHELON} sweep ${DATA}/short-circle.yaml --out ${OUT}/never --seeds 5-2)
set_tests_properties(cli.sweep_refuses_bad_seeds PROPERTIES
  PASS_REGULAR_EXPRESSION "--seeds: bad range '5-2'")

# Bad values on the command line: named, with what was expected (issue 11's list).
add_test(NAME cli.run_refuses_a_negative_seed
         COMMAND ${ECHELON} run ${DATA}/short-circle.yaml --out ${OUT}/never --in-process --seed -1)
set_tests_properties(cli.run_refuses_a_negative_seed PROPERTIES
  PASS_REGULAR_EXPRESSION "--seed: '-1' is not a whole number from 0")
add_test(NAME cli.run_refuses_a_domain_beyond_the_port_formula
         COMMAND ${ECHELON} run ${DATA}/short-circle.yaml --out ${OUT}/never --domain 300)
set_tests_properties(cli.run_refuses_a_domain_beyond_the_port_formula PROPERTIES
  PASS_REGULAR_EXPRESSION "--domain: Value 300 not in range 1 to 231")
add_test(NAME cli.run_refuses_a_zero_timeout
         COMMAND ${ECHELON} run ${DATA}/short-circle.yaml --out ${OUT}/never --timeout 0)
set_tests_properties(cli.run_refuses_a_zero_timeout PROPERTIES
  PASS_REGULAR_EXPRESSION "--timeout: '0' is not a number of seconds > 0")
add_test(NAME cli.formation_set_refuses_an_infinite_time
         COMMAND ${ECHELON} formation set line --at 1e400 --domain 5)
set_tests_properties(cli.formation_set_refuses_an_infinite_time PROPERTIES
  PASS_REGULAR_EXPRESSION "--at: '1e400' is not a number of seconds >= 0")
add_test(NAME cli.net_set_refuses_a_robot_id_beyond_32_bits
         COMMAND ${ECHELON} net set --to 4294967298 --delay-ms 10 --loss 0 --domain 5)
set_tests_properties(cli.net_set_refuses_a_robot_id_beyond_32_bits PROPERTIES
  PASS_REGULAR_EXPRESSION "--to: Value 4294967298 not in range -1 to 2147483647")
add_test(NAME cli.run_refuses_an_empty_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh "empty.yaml: the file is empty"
                 -- sh -c ": > ${OUT}/empty.yaml && exec ${ECHELON} run ${OUT}/empty.yaml --out ${OUT}/never --in-process")
add_test(NAME cli.fis_check_refuses_unordered_and_nan_terms
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh
                 "bad-terms.fll:4: term 'lo': Triangle vertices must be in order (0.5 > 0.2)"
                 "bad-terms.fll:5: term 'mid': a parameter is nan"
                 "bad-terms.fll:6: term 'hi': Trapezoid vertices must be in order (0.5 > 0.4)"
                 "bad-terms.fll:7: term 'flat': a Ramp's start and end must differ"
                 "bad-terms.fll:10: term 'a': the constant must be finite"
                 -- ${ECHELON} fis check ${DATA}/bad-terms.fll)
# echelon robots: a list of ids is checked before any agent starts (a range of billions is an
# error, not billions of agents; a robot the scenario lacks is named).
foreach(ids_case "0-4294967295|more than 50 robots for one process"
                 "3-1|3-1 is a reversed range" "1,1|robot 1 is named twice" "1-|'' is not a robot id"
                 "0,9|robot 9 is not in")
  string(REPLACE "|" ";" parts "${ids_case}")
  list(GET parts 0 ids)
  list(GET parts 1 message)
  string(MAKE_C_IDENTIFIER "${ids}" name)
  add_test(NAME cli.robots_refuses_ids_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh "${message}"
                   -- ${ECHELON} robots --ids ${ids} --scenario ${DATA}/short-circle.yaml --domain 99)
endforeach()
