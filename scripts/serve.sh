# Sourced by the benchmark scripts (load.sh, soak.sh): a fresh `sunroute serve` of $binary on a
# temporary database in $work, on a free port.
#   start_server NAME [SERVE OPTIONS]: database $work/NAME.db (removed first), standard error in
#     $work/serve.err; sets $server (its pid) and $port once it serves
#   stop_server: SIGTERM, and waits for it to drain and exit
start_server() {
  local name=$1
  shift
  rm -f "$work/$name".db* "$work/serve.err"
  "$binary" serve --db "$work/$name.db" --port 0 "$@" >/dev/null 2>"$work/serve.err" &
  server=$!
  port=
  for _ in $(seq 100); do
    port=$(sed -n 's|.*serving http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/serve.err")
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { cat "$work/serve.err" >&2; exit 1; }
}
stop_server() {
  kill -TERM "$server"
  wait "$server"
}
