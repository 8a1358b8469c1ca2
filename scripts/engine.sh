# Sourced inside a private network namespace (scripts/netns-run) by the container tests and by
# scripts/compose-run: a Docker engine of the caller's own (Debian's docker.io), started and
# stopped by it, its state in folders of its own, no iptables rules, no default bridge (compose
# makes the fleet's network); the echelon image (deploy/image/build.sh) imported into it.
#   start_engine OUT IMAGE_TAR TAG    sets DOCKER_HOST; the engine's log is OUT/dockerd.log
#   stop_engine                       stops every container, then the engine; removes its state
start_engine() {
  local out=$1 image=$2 tag=$3
  [ "${ECHELON_IN_NETNS:-}" = 1 ] || { echo "start_engine: only inside scripts/netns-run"; return 1; }
  # A unix socket path is at most 107 bytes: the engine's run state goes in a short /tmp path.
  engine_run=$(mktemp -d /tmp/echelon-engine.XXXXXX)
  engine_data=$out/engine-data
  mkdir -p "$engine_data"
  export DOCKER_HOST=unix://$engine_run/docker.sock
  dockerd --iptables=false --ip-masq=false --bridge=none --data-root "$engine_data" \
    --exec-root "$engine_run/exec" --pidfile "$engine_run/dockerd.pid" -H "$DOCKER_HOST" \
    --containerd-namespace echelon-test --containerd-plugins-namespace echelon-test-plugins \
    > "$out/dockerd.log" 2>&1 &
  engine_pid=$!
  for _ in $(seq 150); do
    /usr/bin/docker version > /dev/null 2>&1 && break
    kill -0 "$engine_pid" 2>/dev/null || { echo "dockerd exited:"; tail -20 "$out/dockerd.log"; return 1; }
    sleep 0.2
  done
  /usr/bin/docker version > /dev/null || { echo "dockerd did not answer in 30 s:"; tail -20 "$out/dockerd.log"; return 1; }
  /usr/bin/docker import \
    --change 'ENTRYPOINT ["/opt/echelon/bin/echelon"]' \
    --change 'ENV ECHELON_QOS=/opt/echelon/deploy/qos/loopback.xml' \
    --change 'WORKDIR /echelon' \
    "$image" "$tag" > /dev/null
}

stop_engine() {
  [ -n "${engine_pid:-}" ] || return 0
  /usr/bin/docker ps -q | xargs -r /usr/bin/docker kill > /dev/null 2>&1 || true
  kill "$engine_pid" 2>/dev/null || true
  for _ in $(seq 100); do kill -0 "$engine_pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$engine_pid" 2>/dev/null || true
  wait "$engine_pid" 2>/dev/null || true
  # A container's shim outlives a killed engine: none may stay.
  pkill -9 -f "containerd-shim.*-address $engine_run/" 2>/dev/null || true
  # The engine's mounts (overlay layers, container rootfs) go with it; what is left is removed.
  grep -o " $engine_data[^ ]*\| $engine_run[^ ]*" /proc/mounts | sort -r | xargs -r -n1 umount -l 2>/dev/null || true
  rm -rf "$engine_run" "$engine_data"
  engine_pid=
}
