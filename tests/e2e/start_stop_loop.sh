#!/bin/bash
# Start-up crash loop (not a ctest: it is a measurement). Starts a realtime plant simulator
# and uuv_inject (1 kHz of states with the vehicle's id) on DOMAIN, one busy process beside
# them, then starts and stops SERVICE N times (0.4 s each) and counts the runs that died by a
# signal other than the SIGTERM that stops it (e.g. 139 = SIGSEGV): a measurement of start-up
# crashes such as a listener running on a reader not yet built (why dds::Subscriber::listen()
# exists).
#
#   ip netns add t; ip netns exec t ip link set lo up      # optional: its own network
#   ip netns exec t tests/e2e/start_stop_loop.sh BUILD/bin/uuv_trajectory_generator 300 [DOMAIN] [OUTDIR]
#
# Run from the repository root; BUILD/bin must hold uuv_plant_simulator and uuv_inject.
set -u
svc=${1:?usage: start_stop_loop.sh SERVICE_BINARY N [DOMAIN] [OUTDIR]}
n=${2:?usage: start_stop_loop.sh SERVICE_BINARY N [DOMAIN] [OUTDIR]}
dom=${3:-150}
out=${4:-$(mktemp -d /tmp/uuv-start-stop-XXXXXX)}
bin=$(dirname "$svc")
[ -x "$bin/uuv_plant_simulator" ] && [ -x "$bin/uuv_inject" ] || { echo "start_stop_loop: $bin has no uuv_plant_simulator / uuv_inject" >&2; exit 2; }
V=configs/vehicles/seamor.yaml; P=configs/dds/profiles.xml
[ -f "$V" ] || { echo "start_stop_loop: run it from the repository root ($V not found)" >&2; exit 2; }
C=(--domain "$dom" --vehicle-id e2e-1 --vehicle "$V" --profiles "$P" --clock realtime --rate 100 --deadline-periods 5.0)
export FASTRTPS_DEFAULT_PROFILES_FILE=$P
mkdir -p "$out"
"$bin/uuv_plant_simulator" "${C[@]}" --arm --arm-delay 0 > "$out/sim.log" 2>&1 & sim=$!
"$bin/uuv_inject" --domain "$dom" --vehicle-id e2e-1 --vehicle "$V" --profiles "$P" --rate 1000 --duration 1000000 \
  --topics state --wait-real 60 --report "$out/inject.json" > "$out/inject.log" 2>&1 & inj=$!
python3 -c "while 1: pass" & busy=$!
trap 'kill $sim $inj $busy 2>/dev/null; wait 2>/dev/null' EXIT
sleep 3
crash=0
for i in $(seq 1 "$n"); do
  "$svc" "${C[@]}" > "$out/run_$i.log" 2>&1 & p=$!
  sleep 0.4
  kill -TERM $p 2>/dev/null; wait $p; rc=$?
  if [ $rc -gt 128 ] && [ $rc != 143 ]; then crash=$((crash + 1)); echo "run $i: exit $rc ($out/run_$i.log)"; else rm -f "$out/run_$i.log"; fi
done
echo "start_stop_loop: $(basename "$svc"): $crash of $n start-ups crashed (logs of those in $out)"
[ $crash -eq 0 ]
