#!/usr/bin/env bash
# Every program's options: an empty value, a port outside 1..65535 and a
# garbled endpoint are refused with exit code 2 and a message naming the
# option, before anything is written (an empty --out once replaced
# runs/<name>/ in the current folder; a monitor port of 99999 bound port
# 34463; an empty --accuracy was ignored).
set -u
root="$1"
build="$2"
export COSIM_APP="$build/orchestrator/orchestrator"
launcher="$root/scripts/cosim"
scene="$root/scenes/dam_break.pbtxt"
dry="$root/scenes/dry_collapse.pbtxt"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
cases=0

refused() {  # name, expected text, command...: exit 2, the text, nothing written
  local name="$1" expected="$2"
  shift 2
  local here="$work/cwd_$name"
  mkdir -p "$here"
  (cd "$here" && timeout 60 "$@" >"$work/stdout" 2>"$work/stderr")
  local code=$?
  cases=$((cases + 1))
  if [ "$code" -ne 2 ]; then
    echo "FAIL $name: exit code $code, expected 2"; cat "$work/stderr"; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$expected" "$work/stderr"; then
    echo "FAIL $name: message lacks '$expected':"; cat "$work/stderr"; failures=$((failures + 1)); return
  fi
  if [ -n "$(ls -A "$here")" ]; then
    echo "FAIL $name: wrote into the current folder: $(ls -A "$here")"; failures=$((failures + 1)); return
  fi
  echo "ok   $name: $(head -n 1 "$work/stderr")"
}

# The launcher and the orchestrator.
refused run_out_empty "--out: the value is empty" "$launcher" run "$scene" --out ""
refused check_out_empty "--out: the value is empty" "$launcher" check "$scene" --out ""
refused run_accuracy_empty "--accuracy: the value is empty" "$launcher" run "$scene" --accuracy ""
refused check_accuracy_empty "--accuracy: the value is empty" "$launcher" check "$scene" --accuracy ""
refused run_transport_empty "--transport: the value is empty" "$launcher" run "$scene" --transport ""
refused run_set_empty "--set: the value is empty" "$launcher" run "$scene" --set ""
refused run_set_equals_empty "--set: the value is empty" "$launcher" run "$scene" --set=
refused run_grain_engine_empty "--grain-engine: the value is empty" "$launcher" run "$dry" --grain-engine ""
refused run_resume_empty "--resume: the value is empty" "$launcher" run "$scene" --resume ""
refused run_monitor_empty "--monitor: the value is empty" "$launcher" run "$scene" --monitor ""
refused run_monitor_port_wraps "--monitor: 'tcp://127.0.0.1:99999': the port '99999' is not a port from 1 to 65535" \
  "$launcher" run "$scene" --monitor tcp://127.0.0.1:99999
refused run_monitor_port_zero "--monitor: 'tcp://127.0.0.1:0'" "$launcher" run "$scene" --monitor tcp://127.0.0.1:0
refused run_monitor_garbled "--monitor: 'tcp//127.0.0.1:5570' is not an endpoint" \
  "$launcher" run "$scene" --monitor tcp//127.0.0.1:5570
refused run_monitor_no_port "--monitor: 'tcp://127.0.0.1' needs a port" \
  "$launcher" run "$scene" --monitor tcp://127.0.0.1
refused run_monitor_junk_port "--monitor: 'tcp://127.0.0.1:55x'" \
  "$launcher" run "$scene" --monitor tcp://127.0.0.1:55x
refused run_monitor_in_process "--monitor: 'tcp://127.0.0.1:70000'" \
  "$launcher" run "$scene" --in-process --monitor tcp://127.0.0.1:70000
refused orchestrator_fluid_endpoint "--fluid-endpoint: 'tcp://127.0.0.1:65535'" \
  "$COSIM_APP" run "$scene" --fluid-endpoint tcp://127.0.0.1:65535
refused orchestrator_accuracy_table_empty "--accuracy-table: the value is empty" \
  "$COSIM_APP" check "$scene" --accuracy 3% --accuracy-table ""

# The services.
for service in fluid grain; do
  program="$build/${service}_service/${service}_service"
  refused "${service}_scene_empty" "--scene: the value is empty" "$program" --scene "" --endpoint ipc://x
  refused "${service}_endpoint_empty" "--endpoint: the value is empty" "$program" --scene "$scene" --endpoint ""
  refused "${service}_endpoint_port" "--endpoint: endpoint tcp://127.0.0.1:99999" \
    "$program" --scene "$scene" --endpoint tcp://127.0.0.1:99999
  refused "${service}_set_empty" "--set: the value is empty" "$program" --scene "$scene" --set "" --endpoint ipc://x
done

# The monitoring clients.
refused monitor_endpoint_port "cosim_monitor: ENDPOINT: 'tcp://127.0.0.1:99999'" \
  "$build/client/cosim_monitor" tcp://127.0.0.1:99999
refused monitor_endpoint_garbled "cosim_monitor: ENDPOINT: 'localhost:5570' is not an endpoint" \
  "$build/client/cosim_monitor" localhost:5570
refused monitor_server_key_empty "--server-key: the value is empty" \
  "$build/client/cosim_monitor" tcp://127.0.0.1:5570 --server-key ""
refused record_endpoint_garbled "cosim_record: ENDPOINT: 'tcp://:5570' needs a host" \
  "$build/client/cosim_record" tcp://:5570 "$work/frames"
refused record_folder_empty "OUTDIR: the folder name is empty" \
  "$build/client/cosim_record" tcp://127.0.0.1:5570 ""
refused web_endpoint_port "cosim_web: ENDPOINT: 'tcp://127.0.0.1:65536'" \
  "$build/client/cosim_web" tcp://127.0.0.1:65536 --port 0
refused web_bind_empty "--bind: the value is empty" "$build/client/cosim_web" --bind ""

# The fuzz script's own options.
refused fuzz_runs_empty "--runs needs a value" "$root/scripts/fuzz" --runs ""
refused fuzz_runs_not_a_number "--runs: '1e6' is not a whole number" "$root/scripts/fuzz" --runs 1e6

# The grain tools: counts and seeds are whole numbers (a --count of 1e300
# was cast to int, 2.5 rounded down), numbers finite, names plain.
samples="$build/grain_service/grain_make_samples"
refused samples_count_fraction "--count needs a whole number" "$samples" --name x --count 2.5
refused samples_count_huge "--count needs a whole number" "$samples" --name x --count 1e300
refused samples_width_inf "--width needs a positive finite number" "$samples" --name x --width inf
refused samples_seed_negative "--seed needs a whole number" "$samples" --name x --seed -3
refused samples_name_path "--name needs a plain name" "$samples" --name ../x --count 10
refused samples_out_dir_empty "--out-dir needs a value" "$samples" --out-dir ""
refused samples_out_dir_missing "--out-dir needs a value" "$samples" --out-dir
sweep="$build/grain_service/grain_repose_sweep"
refused sweep_grains_junk "--grains: '12x' is not a whole number" "$sweep" --grains 12x
refused sweep_grains_zero "--grains: '0' is not a whole number" "$sweep" --grains 0
refused sweep_seeds_empty "--seeds: '' is not a value" "$sweep" --seeds ""
refused sweep_mu_r_nan "--mu-r: 'nan' is not a finite number" "$sweep" --mu-r 0.1,nan
refused sweep_engine "--engine: 'lamps' is not dem or box2d" "$sweep" --engine lamps

echo "$((cases - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
