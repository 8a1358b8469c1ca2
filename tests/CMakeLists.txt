find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # tests read the monitor's JSON with it
include(GoogleTest)

# Tests mirror the source tree: pure cores first, then the reference engines, then the CLI.
function(echelon_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

echelon_gtest(test_simulator simulator/test_dynamics.cpp simulator/test_world.cpp
              simulator/test_motor_driver.cpp)
target_link_libraries(test_simulator PRIVATE echelon_simulator)

echelon_gtest(test_validation validation/test_mujoco.cpp)
target_link_libraries(test_validation PRIVATE echelon_validation)

echelon_gtest(test_controllers controllers/test_fuzzy.cpp controllers/test_follower.cpp
              controllers/test_tracking.cpp
              controllers/alloc_counter.cpp)
target_link_libraries(test_controllers PRIVATE echelon_controllers echelon_simulator)
target_compile_definitions(test_controllers PRIVATE ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

echelon_gtest(test_formation formation/test_plan.cpp formation/test_reference_filter.cpp
              formation/test_transition.cpp formation/test_network.cpp formation/test_safety.cpp)
target_link_libraries(test_formation PRIVATE echelon_formation echelon_simulator)  # closed loops
target_compile_definitions(test_formation PRIVATE ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The experiment around the agents: its metrics (its runs are tested with scenarios, common/).
echelon_gtest(test_experiment experiment/test_metrics.cpp)
target_link_libraries(test_experiment PRIVATE echelon_experiment)

# The ns-3 radio channel on its own: range, contention, determinism.
echelon_gtest(test_channels channels/test_ns3_channel.cpp)
target_link_libraries(test_channels PRIVATE echelon_channels)

# Scenarios as the services load them, run in process; the transport model's decisions.
echelon_gtest(test_common common/test_agreement.cpp common/test_wire.cpp common/test_results.cpp
              common/test_failover.cpp common/test_inbound.cpp common/test_checkpoint.cpp
              common/test_safety_runs.cpp common/test_stale_data.cpp common/test_mcap.cpp
              common/test_fleet_view.cpp common/test_ros2_messages.cpp common/test_ready.cpp
              common/test_radio.cpp common/test_endpoints.cpp common/test_scenario_keys.cpp)
target_link_libraries(test_common PRIVATE echelon_common echelon_dds echelon_manager echelon_monitor_view echelon_ros2
                                          nlohmann_json::nlohmann_json)
target_compile_definitions(test_common PRIVATE ECHELON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What a test killed at its timeout leaves: nothing (scripts/netns-run's private mounts).
add_test(NAME scripts.killed_netns_run_leaves_no_namespace
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/netns_cleanup.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/netns_cleanup)
set_tests_properties(scripts.killed_netns_run_leaves_no_namespace PROPERTIES TIMEOUT 60)

add_test(NAME structure.pure_cores
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_pure_cores.sh ${PROJECT_SOURCE_DIR})

add_test(NAME structure.listeners_outlive_their_participants
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_listener_lifetimes.sh ${PROJECT_SOURCE_DIR})

add_test(NAME structure.code_is_clang_formatted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_format.sh ${PROJECT_SOURCE_DIR})

add_test(NAME structure.ros2_messages_mirror_their_msg_files
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_ros2_msgs.py ${PROJECT_SOURCE_DIR})

add_test(NAME structure.endpoints_take_their_profiles_from_one_table
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_endpoints.py ${PROJECT_SOURCE_DIR})

add_test(NAME structure.scenario_keys_are_documented
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_scenario_keys.sh $<TARGET_FILE:echelon>
                 ${PROJECT_SOURCE_DIR})

include(cli/cli_tests.cmake)

# Fuzz targets: the committed corpus and the regressions replayed (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# fuzzylite 6.0 (LGPL-3+, Debian) is the reference in tests and benchmarks only; the echelon
# executable does not link it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
echelon_gtest(test_fuzzy_differential controllers/test_fuzzy_differential.cpp)
target_link_libraries(test_fuzzy_differential PRIVATE echelon_controllers PkgConfig::FUZZYLITE)
target_compile_definitions(test_fuzzy_differential PRIVATE
  ECHELON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  ECHELON_TEST_FLL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/controllers/fll")

# Multi-process runs over DDS: each test has its own domain id (and the suite runs inside a
# private network namespace, scripts/netns-run).
function(echelon_dds_test name script domain)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} $<TARGET_FILE:echelon>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${domain} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120)
endfunction()

echelon_dds_test(integration.lockstep_dds_equals_in_process lockstep_equals_in_process.sh 41)

# A scenario file that must be refused, every listed message printed (file:line: key: what).
function(echelon_refused_scenario name file)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh ${ARGN}
                   -- $<TARGET_FILE:echelon> run ${CMAKE_CURRENT_SOURCE_DIR}/data/${file}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/never --in-process)
endfunction()

echelon_refused_scenario(integration.malformed_scenario_lists_every_problem bad-scenario.yaml
  "bad-scenario.yaml:2: duration_s: must be > 0"
  "bad-scenario.yaml:4: timing.mode: must be lockstep or realtime"
  "bad-scenario.yaml:7: formation.initial: unknown formation 'hexagon'"
  "bad-scenario.yaml:10: leader.path.geometry.radius_m: must be non-zero"
  "bad-scenario.yaml:13: followers[1].id: robot 1 is defined twice"
  "bad-scenario.yaml:13: followers[1].controller: unknown controller 'telepathy'"
  "bad-scenario.yaml:15: colour: unknown key")

echelon_refused_scenario(integration.malformed_radio_lists_every_problem bad-radio.yaml
  "bad-radio.yaml:23: network.radio.antenna: unknown key"
  "bad-radio.yaml:18: network.radio.standard: must be 80211a or 80211g"
  "bad-radio.yaml:19: network.radio.rate_mbps: must be an OFDM rate"
  "bad-radio.yaml:20: network.radio.tx_power_dbm: must be from -30 to 30 dBm"
  "bad-radio.yaml:21: network.radio.propagation: must be log-distance or friis"
  "bad-radio.yaml:22: network.radio.send_spread_ms: must be at most the control period"
  "bad-radio.yaml:16: network.links: the ns3 model's channel decides every delivery"
  "bad-radio.yaml:24: network.radio.nakagami_m: must be 0 (no fading) or at least 0.5"
  "bad-radio.yaml:25: network.radio.pose_rate_hz: must be the control rate")
echelon_refused_scenario(integration.malformed_network_lists_every_problem bad-network.yaml
  "bad-network.yaml:12: network.model: must be sim, transport or ns3"
  "bad-network.yaml:14: network.links[0].to: '7' is not a robot of this scenario (nor '*')"
  "bad-network.yaml:14: network.links[0].bandwidth_kbps: a capacity limits datagrams on the wire: model: transport only"
  "bad-network.yaml:15: network.links[1].loss: is a probability: at most 1"
  "bad-network.yaml:16: network.links[2].delay_ms: must be >= 0"
  "bad-network.yaml:16: network.links[2].jitter_ms: must be a finite number"
  "bad-network.yaml:17: network.links[3].from: the manager's links carry plans"
  "bad-network.yaml:17: network.links[3].topic: the sim model impairs robot-to-robot poses only"
  "bad-network.yaml:18: network.links[4].burst.p_bad_to_good: is a probability: at most 1"
  "bad-network.yaml:18: network.links[4].loss: give loss or burst, not both"
  "bad-network.yaml:18: network.links[4].latency: unknown key")

echelon_refused_scenario(integration.duplicate_yaml_keys_are_refused duplicate-key.yaml
  "duplicate-key.yaml:4: duration_s: given twice (first on line 2)"
  "duplicate-key.yaml:13: followers[0].id: given twice (first on line 13)")

echelon_refused_scenario(integration.out_of_range_scenario_values_are_refused bad-limits.yaml
  "bad-limits.yaml:2: duration_s: at most 86400 s (a day)"
  "bad-limits.yaml:9: robot_model.watchdog.brake: unknown key"
  "bad-limits.yaml:9: robot_model.watchdog.timeout_s: must be > 0")

echelon_refused_scenario(integration.malformed_faults_are_refused bad-faults.yaml
  "bad-faults.yaml:14: faults.restart: unknown key"
  "bad-faults.yaml:14: faults.loss_after_s: must be > 0"
  "bad-faults.yaml:14: faults.silent[0].robot: no such robot"
  "bad-faults.yaml:14: faults.silent[0].to_s: must be after from_s")

echelon_refused_scenario(integration.malformed_safety_is_refused bad-safety.yaml
  "bad-safety.yaml:21: safety.sidestep: unknown key"
  "bad-safety.yaml:21: safety.clearance_m: must be >= 0"
  "bad-safety.yaml:21: safety.yield_for_s: must be a finite number"
  "bad-safety.yaml:21: safety.brake_decel_mps2: with brake_yaw_decel_radps2 needs more torque than the motors have")

echelon_refused_scenario(integration.malformed_pattern_is_refused bad-pattern.yaml
  "bad-grid.yaml:3: pattern.angle_deg: unknown key"
  "bad-grid.yaml:3: pattern.spacing_m: must be > 0"
  "bad-grid.yaml:3: pattern.columns: must be a whole number from 1 to 1000")
echelon_refused_scenario(integration.pattern_closer_than_the_robots_is_refused close-pattern.yaml
  "close-pattern.yaml:9: formation.shapes_dir: formation 'close': the leader and slot 1 are 1.5 m apart, less than the robots' 2 m length"
  "close-pattern.yaml:9: formation.shapes_dir: formation 'narrow-vee': slot 1 and slot 2 are 0.862842 m apart, less than the robots' 2 m length")
# More followers than a plan carries over DDS: refused before anything starts (in process it runs).
add_test(NAME integration.fleet_too_large_for_dds_is_refused
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh
                 "too-many-for-dds.yaml: 70 followers: a formation plan over DDS holds at most 64 (idl/echelon.idl); run it --in-process"
                 -- $<TARGET_FILE:echelon> run ${CMAKE_CURRENT_SOURCE_DIR}/data/too-many-for-dds.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/never-too-many)

# A host file that must be refused, every listed message printed; nothing is started.
function(echelon_refused_hosts name file)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_errors.sh ${ARGN}
                   -- $<TARGET_FILE:echelon> run ${CMAKE_CURRENT_SOURCE_DIR}/data/short-circle.yaml
                   --hosts ${CMAKE_CURRENT_SOURCE_DIR}/data/${file} --out ${CMAKE_CURRENT_BINARY_DIR}/never-hosts)
endfunction()

echelon_dds_test(integration.runtime_formation_switch_converges runtime_switch.sh 42)

echelon_dds_test(integration.late_robot_receives_the_plan late_joiner.sh 43)
echelon_dds_test(integration.realtime_mode_holds_the_formation realtime.sh 45)
# Real time asks for CPU on time: under the sanitizers (at 5x, before the test ran at 2x) its
# agents missed ticks and the drivers braked. The sanitizer run leaves it out (scripts/setup.sh,
# -LE wall_clock).
set_tests_properties(integration.realtime_mode_holds_the_formation PROPERTIES LABELS wall_clock)

echelon_dds_test(integration.killed_robot_does_not_stop_the_run robot_failure.sh 44)
echelon_dds_test(integration.killed_simulator_resumes_from_its_checkpoint sim_restart.sh 57)
echelon_dds_test(integration.transport_impairs_as_configured transport.sh 46)
echelon_dds_test(integration.net_set_changes_a_running_network net_set.sh 47)
echelon_dds_test(integration.sweep_runs_cells_over_dds sweep_transport.sh 50)
echelon_dds_test(integration.launcher_faults_leave_no_orphans launcher_failure.sh 49)
echelon_dds_test(integration.killed_recorder_is_restarted_and_resumes recorder_failure.sh 51)
echelon_dds_test(integration.mcap_recording_reads_back_independently mcap_recording.sh 53)
# The monitor's page in headless Chromium, live (a real-time run at 1 x: 40 s) and in replay.
echelon_dds_test(integration.monitor_page_in_a_browser monitor_page.sh 90)
set_tests_properties(integration.monitor_page_in_a_browser PROPERTIES LABELS wall_clock RUN_SERIAL TRUE)
# The ROS 2 bridge, read and driven by Cyclone DDS with ROS 2's names and types (tests/ros2).
add_subdirectory(ros2)
echelon_dds_test(integration.ros2_bridge_is_read_by_cyclone ros2_bridge.sh 39 "${ECHELON_ROS2_READER}")
# A secure fleet on domain 93, and the bridge's ROS side plain on domain 193 (--ros-domain,
# --ros-plain).
echelon_dds_test(integration.secure_fleet_is_read_by_plain_ros2_through_the_bridge ros2_bridge.sh 93
                 "${ECHELON_ROS2_READER}" secure)
set_tests_properties(integration.secure_fleet_is_read_by_plain_ros2_through_the_bridge PROPERTIES LABELS wall_clock)
echelon_dds_test(integration.killed_leader_is_replaced_within_a_second leader_failure.sh 52 lockstep)
# Real time under the sanitizers: a CI run had the three live agents wait 15 s for the
# supervisor's plan after the SIGKILL (the simulator now sends the plan in force again every
# second, docs/qos.md); real time asks for CPU on time, as above.
echelon_dds_test(integration.killed_leader_is_replaced_in_real_time leader_failure.sh 59 realtime)
set_tests_properties(integration.killed_leader_is_replaced_in_real_time PROPERTIES LABELS wall_clock)
echelon_dds_test(integration.second_run_on_a_domain_is_refused shared_domain.sh 54)
echelon_dds_test(integration.killed_manager_is_restarted_and_serves manager_failure.sh 55)
echelon_dds_test(integration.killed_manager_is_restarted_and_serves_in_real_time manager_failure.sh 58
                 switch-realtime.yaml)
set_tests_properties(integration.killed_manager_is_restarted_and_serves_in_real_time
                     PROPERTIES LABELS wall_clock)
echelon_dds_test(integration.killed_robot_is_restarted_and_rejoins robot_restart.sh 56)
# The same with two agents in the killed process (echelon robots, --robots-per-process 2).
echelon_dds_test(integration.killed_process_of_two_robots_is_restarted_and_both_rejoin robot_restart.sh 94 shared)
set_tests_properties(integration.killed_process_of_two_robots_is_restarted_and_both_rejoin PROPERTIES LABELS wall_clock)
# Three hosts as network namespaces the test makes inside its private one (scripts/netns-hosts).
echelon_dds_test(integration.lockstep_across_hosts_equals_one_host hosts.sh 35 lockstep)
echelon_dds_test(integration.killed_discovery_server_is_restarted_in_real_time hosts.sh 34 realtime)
# Alone: its fleet must keep real time after the restart, and beside another fleet on two cores
# it did not (robots 0.13-0.26 m behind, in both -j 2 suites of 2026-12-18; alone it passes).
set_tests_properties(integration.killed_discovery_server_is_restarted_in_real_time PROPERTIES
  LABELS wall_clock RUN_SERIAL TRUE)
# Containers: a Docker engine each test starts in its private namespace, the image that
# scripts/setup.sh test builds into the build folder (deploy/image/build.sh, outside the
# namespace: debootstrap needs the Debian archive). Not under the sanitizers.
set(ECHELON_IMAGE ${CMAKE_BINARY_DIR}/image/echelon-image.tar)
echelon_dds_test(integration.containers_in_lockstep_equal_processes containers.sh 33 ${ECHELON_IMAGE} lockstep)
echelon_dds_test(integration.stopped_robot_container_is_taken_for_lost containers.sh 32 ${ECHELON_IMAGE} realtime)
set_tests_properties(integration.containers_in_lockstep_equal_processes PROPERTIES LABELS containers)
set_tests_properties(integration.stopped_robot_container_is_taken_for_lost PROPERTIES LABELS "containers;wall_clock")
echelon_refused_hosts(integration.malformed_host_file_lists_every_problem bad-hosts.yaml
  "bad-hosts.yaml:1: discovery: must be peers or server"
  "bad-hosts.yaml:2: colour: unknown key"
  "bad-hosts.yaml:4: hosts.a.address: '10.77.0.300' is not an IPv4 address of an interface"
  "bad-hosts.yaml:4: hosts.a.services: unknown service 'physics' (sim, manager, recorder, discovery_server)"
  "bad-hosts.yaml:5: hosts.b.robots[1]: robot 7 is not a robot of the scenario"
  "bad-hosts.yaml:6: hosts.c.services: sim is already on host a"
  "bad-hosts.yaml:6: hosts.c.robots[0]: robot 1 is already on host b"
  "bad-hosts.yaml:6: hosts.c.exec: must be a list"
  "bad-hosts.yaml:7: discovery_port: must be a whole number from 1024 to 65535"
  "hosts: no host runs the manager"
  "hosts: no host runs robot 3")
# The README's live session, typed as a user does (real time at 1 x, about 50 s). Run alone: two
# real-time fleets at once on 2 cores starve each other's control loops (every follower's error
# in the last 5 s rose past 0.1 m when the monitor's test ran beside it). `echelon status` now
# waits for every robot's link report (it once printed none).
echelon_dds_test(integration.live_session_as_the_readme_types_it live_session.sh 40)
set_tests_properties(integration.live_session_as_the_readme_types_it PROPERTIES LABELS wall_clock RUN_SERIAL TRUE)

add_test(NAME experiments.planned_approach_regression_seeds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/planned_approach_seeds.sh
                 $<TARGET_FILE:echelon> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/planned-approach-seeds)

foreach(scenario circle-column circle-column-planned noisy-leader noisy-leader-filtered line-to-column
        line-to-column-push grid-40)
  add_test(NAME experiments.${scenario}_goals_over_20_seeds
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/experiment_goals.sh
                   $<TARGET_FILE:echelon> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/experiments-${scenario} ${scenario})
  # 20 in-process runs each: statistics, run in Release; the sanitizer suite leaves them out
  # (-LE statistics), the code they walk is sanitized in the lockstep and radio tests.
  set_tests_properties(experiments.${scenario}_goals_over_20_seeds PROPERTIES LABELS statistics)
endforeach()

# The docs' tables over seeds 1-20 against a fresh run (tools/docs_numbers.py; the 200-seed
# tables are --tier full, run by hand). Floating-point results are those of the Release build,
# so the sanitizer suite leaves it out (scripts/setup.sh, -LE report).
add_test(NAME docs.generated_tables_agree_with_a_fresh_run
         COMMAND ${PROJECT_SOURCE_DIR}/tools/docs_numbers.py check --tier ci
                 --out ${CMAKE_CURRENT_BINARY_DIR}/docs-fresh)
set_tests_properties(docs.generated_tables_agree_with_a_fresh_run PROPERTIES
  LABELS report TIMEOUT 900 ENVIRONMENT "ECHELON=$<TARGET_FILE:echelon>")

# How the recorder ends a real-time recording: the simulator's last word, or its death
# (tests/tools/scripted_sim.cpp stands in for it).
add_executable(scripted_sim tools/scripted_sim.cpp)
target_link_libraries(scripted_sim PRIVATE echelon_dds echelon_common)
echelon_dds_test(integration.recorder_ends_on_the_simulators_last_word recorder_end.sh 48
                 $<TARGET_FILE:scripted_sim>)

# DDS Security (docs/security.md): a secure run equals a plain one; only the fleet's own
# participants join, each doing only what it is granted (a robot that tries more:
# tests/security/rogue_robot.cpp); nothing in clear on the wire.
add_executable(rogue_robot security/rogue_robot.cpp)
target_link_libraries(rogue_robot PRIVATE echelon_dds)
# Preloaded into the rogue robot: a library that does not check its own writers.
add_library(unchecked_access MODULE security/unchecked_access.cpp)
echelon_dds_test(integration.secure_run_equals_the_plain_run security_lockstep.sh 38)
echelon_dds_test(integration.secure_fleet_refuses_strangers_and_overreach security_refusals.sh 37
                 $<TARGET_FILE:rogue_robot> $<TARGET_FILE:unchecked_access>)
# (A real-time run at 2 x, with its own timing: not for the sanitizer suite.)
set_tests_properties(integration.secure_fleet_refuses_strangers_and_overreach PROPERTIES LABELS wall_clock)
echelon_dds_test(integration.secure_run_shows_no_payload_on_the_wire security_wire.sh 36)
