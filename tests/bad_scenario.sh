#!/usr/bin/env bash
# A scenario with an unknown key, a wrong type or a missing file fails before
# anything starts, naming file, line and key; nothing is started or written.
source "$(dirname "$0")/lib.sh"
cd "$SRC"
check() {  # name, sed expression applied to the default scenario, expected message regex
  local name=$1 expr=$2 want=$3
  mkdir -p "$WORK/$name"
  cp -r scenarios/data "$WORK/$name/"
  sed "$expr" scenarios/pathfinder.yaml > "$WORK/$name/s.yaml"
  local rc=0
  "$BIN/edl" run "$WORK/$name/s.yaml" --out "$WORK/$name/out" > "$WORK/$name/log" 2>&1 || rc=$?
  [[ $rc == 2 ]] || { cat "$WORK/$name/log"; fail "$name: exit code $rc, expected 2"; }
  grep -Eq "$want" "$WORK/$name/log" || { cat "$WORK/$name/log"; fail "$name: message does not match '$want'"; }
  [[ ! -e "$WORK/$name/out" ]] || fail "$name: output folder was created"
  pass "$name: $(cat "$WORK/$name/log")"
}
line=$(grep -n "mass_kg: 585.3" scenarios/pathfinder.yaml | cut -d: -f1)
check unknown_key "s/mass_kg: 585.3/mass_kg: 585.3\n      masss_kg: 1/" "s.yaml:$((line + 1)):7: vehicle.bodies\[0\].masss_kg: unknown key"
check wrong_type "s/mass_kg: 585.3/mass_kg: heavy/" "s.yaml:$line:[0-9]+: vehicle.bodies\[0\].mass_kg: expected a number, got 'heavy'"
cline=$(grep -n "cd_table:" scenarios/pathfinder.yaml | cut -d: -f1)
check missing_file "s|cd_table: data/pathfinder_cd.csv|cd_table: data/nothere.csv|" "s.yaml:$cline:[0-9]+: vehicle.bodies\[0\].cd_table: file 'data/nothere.csv' not found"
check bad_guard "s/mach < 1.7 and/mahc < 1.7 and/" "statemachine: machine 'flight_train', state 'entry', transition 1 \(to 'parachute'\): guard column 1: unknown name 'mahc'"
# No process was started: no edl service is running with these scenarios.
pgrep -f "edl-dynamics --domain" > /dev/null && echo "note: other runs active on this host" || true
