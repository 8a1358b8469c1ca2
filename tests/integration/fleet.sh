# Sourced by the fault tests inside their private network namespace: starts a run's services
# by hand (recorder, manager, one agent per robot, simulator), so that a test can kill one.
# Every agent waits for a peer's pose half as long as the simulator waits for a torque (1 s).
#   start_fleet SCENARIO DOMAIN RECORD_DIR SIM_LOG ROBOT_IDS...
# sets rec, man, sim and robot_pid[ID]; the simulator logs at info level into SIM_LOG.
start_fleet() {
  local scenario=$1 domain=$2 record_dir=$3 sim_log=$4
  shift 4
  local common=(--scenario "$scenario" --domain "$domain")
  "$ECHELON" --log-level warn record "${common[@]}" --out "$record_dir" & rec=$!
  "$ECHELON" --log-level warn manager "${common[@]}" & man=$!
  declare -gA robot_pid
  for id in "$@"; do
    "$ECHELON" --log-level warn robot "${common[@]}" --id "$id" --dead-after 1 &
    robot_pid[$id]=$!
  done
  "$ECHELON" --log-level info sim "${common[@]}" --dead-after 1 2> "$sim_log" & sim=$!
}

# Waits up to 10 s until FILE has a line matching PATTERN (a service's log); false otherwise.
#   wait_for_line PATTERN FILE
wait_for_line() {
  for _ in $(seq 100); do grep -q "$1" "$2" 2>/dev/null && return 0; sleep 0.1; done
  return 1
}
