#!/bin/sh
# jalv, a real host, instantiates the built bundle and runs it for a few seconds on a
# private JACK server with the dummy backend (no sound card needed).
#   jalv_smoke.sh LV2_DIR PLUGIN_URI
set -u
lv2_dir=$1 uri=$2
export JACK_DEFAULT_SERVER="vdrum_test_$$" JACK_NO_AUDIO_RESERVATION=1
jackd --no-realtime -d dummy -r 44100 -p 256 >/dev/null 2>&1 &
jack_pid=$!
trap 'kill $jack_pid 2>/dev/null; wait $jack_pid 2>/dev/null' EXIT
sleep 2
out=$( (sleep 3; echo quit) | LV2_PATH="$lv2_dir" timeout 20 jalv -p "$uri" 2>&1)
echo "$out"
echo "$out" | grep -q "^Plugin: *$uri" || { echo "jalv did not load the plugin"; exit 1; }
echo "$out" | grep -q "^note_ride = 51" || { echo "jalv did not see the control ports"; exit 1; }
echo "$out" | grep -qi "failed\|error: failed" && { echo "jalv reported a failure"; exit 1; }
exit 0
