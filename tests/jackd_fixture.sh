#!/usr/bin/env bash
# start|stop NAME STATE_DIR: a JACK server with the dummy driver, for tests.
set -u
cmd=$1 name=$2 dir=$3
mkdir -p "$dir"
pidfile="$dir/$name.pid"
stop() {
  if [ -f "$pidfile" ]; then
    kill "$(cat "$pidfile")" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$(cat "$pidfile")" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$(cat "$pidfile")" 2>/dev/null
    rm -f "$pidfile"
  fi
}
case "$cmd" in
  start)
    stop
    # No real-time scheduling: CI may not grant it, and the dummy driver keeps time anyway.
    setsid jackd --no-realtime -n "$name" -d dummy -r 48000 -p 256 >"$dir/$name.log" 2>&1 &
    echo $! >"$pidfile"
    for _ in $(seq 100); do
      if JACK_NO_START_SERVER=1 jack_lsp -s "$name" >/dev/null 2>&1; then echo "jackd '$name' up"; exit 0; fi
      sleep 0.1
    done
    echo "jackd '$name' did not start:"; cat "$dir/$name.log"; stop; exit 1 ;;
  stop) stop; echo "jackd '$name' stopped" ;;
  *) echo "usage: $0 start|stop NAME DIR"; exit 2 ;;
esac
