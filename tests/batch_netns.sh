#!/usr/bin/env bash
# `edl batch` across three hosts (issue 12): three network namespaces, each a
# host reached by an `ip netns exec NS` launch prefix, one slot each; a
# 30-case grid. Mid-campaign the second host is lost: its namespace is
# removed (the prefix no longer reaches it) and its processes are killed.
# Every case must end done exactly once, the lost host named in the ledger
# with its reason, its interrupted case moved to the other hosts without
# counting as a failed attempt, and results.csv identical to the same
# campaign on this host alone. The namespaces are removed on exit.
source "$(dirname "$0")/lib.sh"
[[ $(id -u) == 0 ]] || fail "needs root for ip netns"
cd "$SRC"
NS=(edl-b1-$$ edl-b2-$$ edl-b3-$$)
cleanup() {
  local rc=$?
  for ns in "${NS[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
  lib_exit "$rc"
}
trap cleanup EXIT
for ns in "${NS[@]}"; do
  ip netns add "$ns"
  ip -n "$ns" link set lo up
done
db() { sqlite3 -batch "$WORK/c/ledger.sqlite" "$1"; }

write_campaign() {  # FILE RESOURCES
  cat > "$1" <<YAML
name: netns_grid
scenario: $SRC/scenarios/pathfinder.yaml
seed: 5
set: {end.on: time, end.time_s: 8, run.publish: none}
vary:
  grid:
    - key: vehicle.bodies[0].initial_state.fpa_deg
      from: -14.3
      to: -13.8
      count: 6
    - key: vehicle.bodies[0].mass_kg
      values: [140, 143, 146, 149, 152]
outputs:
  - {name: alt_end_m, column: entry_vehicle.alt_m}
  - {name: v_end_mps, column: entry_vehicle.v_rel_mps}
$2
YAML
}
write_campaign "$WORK/hosts.yaml" "resources:
  local: {slots: 0}
  hosts:
    - {name: host1, slots: 1, prefix: ip netns exec ${NS[0]}}
    - {name: host2, slots: 1, prefix: ip netns exec ${NS[1]}}
    - {name: host3, slots: 1, prefix: ip netns exec ${NS[2]}}"
write_campaign "$WORK/local.yaml" "resources:
  local: {slots: 2}"

"$BIN/edl" batch "$WORK/hosts.yaml" --out "$WORK/c" > "$WORK/c.txt" 2>&1 &
pid=$!
# Lose host2 once 8 cases are done and it is running one.
lost=0
for _ in $(seq 1 1200); do
  n=$(db "SELECT count(*) FROM cases WHERE status='done'" 2>/dev/null || echo 0)
  r=$(db "SELECT count(*) FROM attempts WHERE host='host2' AND status='running'" 2>/dev/null || echo 0)
  if ((n >= 8 && r == 1)); then
    pids=$(ip netns pids "${NS[1]}")
    [[ -n $pids ]] || continue
    ip netns del "${NS[1]}"
    kill -9 $pids
    lost=1
    break
  fi
  sleep 0.05
done
((lost)) || { kill $pid; cat "$WORK/c.txt"; fail "host2 was never caught running a case after 8 were done"; }
rc=0
wait $pid || rc=$?
[[ $rc == 0 ]] || { cat "$WORK/c.txt"; fail "edl batch exited $rc"; }
[[ $(db "SELECT count(*) FROM cases WHERE status='done'") == 30 ]] || { db "SELECT idx,status,error FROM cases"; fail "not every case done"; }
[[ $(db "SELECT count(*) FROM attempts WHERE status='done'") == 30 ]] || fail "a case was done more than once"
[[ $(db "SELECT count(DISTINCT case_idx) FROM attempts WHERE status='done'") == 30 ]] || fail "a case is missing"
[[ $(db "SELECT status FROM hosts WHERE name='host2'") == lost ]] || { db "SELECT * FROM hosts"; fail "host2 is not marked lost"; }
reason=$(db "SELECT lost_reason FROM hosts WHERE name='host2'")
grep -q "Cannot open network namespace" <<< "$reason" || fail "the lost host's reason does not say why: $reason"
[[ $(db "SELECT count(*) FROM hosts WHERE status='lost'") == 1 ]] || fail "another host was marked lost"
# The interrupted attempt on host2 is 'lost' and did not count; the case ran again elsewhere.
[[ $(db "SELECT count(*) FROM attempts WHERE host='host2' AND status='lost' AND counts=0") -ge 1 ]] || { db "SELECT * FROM attempts WHERE host='host2'"; fail "no lost attempt on host2"; }
[[ $(db "SELECT count(*) FROM attempts WHERE status='done' AND host='host2' AND started_utc > (SELECT lost_utc FROM hosts WHERE name='host2')") == 0 ]] || fail "a case started on host2 after it was lost"
[[ $(db "SELECT max(attempts) FROM cases") == 1 ]] || { db "SELECT case_idx, attempt, host, status, counts, error FROM attempts WHERE status != 'done'"; fail "a counted attempt failed"; }
for h in host1 host3; do
  ((  $(db "SELECT count(*) FROM attempts WHERE status='done' AND host='$h'") > 0 )) || fail "$h did no case"
done
grep -q "host host2 was lost" "$WORK/c.txt" || { cat "$WORK/c.txt"; fail "the end of the run does not name the lost host"; }
# The same campaign on this host: the same results.
"$BIN/edl" batch "$WORK/local.yaml" --out "$WORK/l" > "$WORK/l.txt" 2>&1 || { cat "$WORK/l.txt"; fail "local campaign failed"; }
cmp "$WORK/c/results.csv" "$WORK/l/results.csv" || { diff "$WORK/c/results.csv" "$WORK/l/results.csv" | head; fail "results differ from the one-host campaign"; }
per_host=$(db "SELECT group_concat(host || ' ' || n, ', ') FROM (SELECT host, count(*) n FROM attempts WHERE status='done' GROUP BY host)")
pass "3 hosts, host2 lost mid-campaign: 30 cases done exactly once ($per_host), results identical to one host"
