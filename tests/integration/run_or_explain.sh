# Sourced by the integration tests: runs `echelon run` with the given arguments inside a private
# network namespace, its log in LOG; on failure prints what happened (the exit status and the
# log's warnings and errors) and exits 1, instead of leaving the checks to fail on missing files.
#   run_or_explain LOG ECHELON_RUN_ARGS...
run_or_explain() {
  local log=$1
  shift
  "$root/scripts/netns-run" "$echelon" --log-level info run "$@" > "$log" 2>&1
  local rc=$?
  if [ $rc -ne 0 ]; then
    echo "FAILED: echelon run exited $rc; its log (warnings and errors):"
    grep -E "warn|error|critical|Sanitizer" "$log" | tail -40
    exit 1
  fi
  # Under a sanitizer build, any report fails the test, even one that left the exit status 0.
  if grep -q "Sanitizer" "$log"; then
    echo "FAILED: a sanitizer reported:"
    grep -A20 "Sanitizer" "$log" | head -60
    exit 1
  fi
}
