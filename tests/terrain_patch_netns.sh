#!/usr/bin/env bash
# Terrain patches across hosts: two network namespaces (two "hosts") joined by
# a veth pair with a multicast route for DDS discovery; each side's
# participant uses the shipped QoS file with EDL_DDS_INTERFACE naming its own
# address (the multi-host profile). The terrain side publishes 60 synthetic
# 257 x 257 patches (264 KB each, 15.9 MB, fragmented over a 1500-byte MTU)
# as TerrainPatch samples with edl_patch_writer; the instrument side receives
# them with edl_patch_reader and checks each bit for bit against its own
# generation of the same tile. Then again with 5 % of the UDP datagrams into
# the instrument side dropped at random (nftables; the input hook sees the
# reassembled 64 KB fragments of the samples), which reliability must repair.
# Last, the Pathfinder descent over the synthetic terrain with the
# instruments service on the second host (`edl run --launch`) and the
# patches over DDS: its telemetry equals, byte for byte, that of the
# one-host run with shared-memory patches. A bad
# EDL_DDS_INTERFACE is one clear error. The namespaces are removed on exit.
source "$(dirname "$0")/lib.sh"
[[ $(id -u) == 0 ]] || fail "needs root for ip netns"
A="edl-pa-$$"; B="edl-pb-$$"; VA="epa$$"; VB="epb$$"
cleanup() {
  local rc=$?
  ip netns del "$A" 2>/dev/null || true
  ip netns del "$B" 2>/dev/null || true
  lib_exit "$rc"
}
trap cleanup EXIT
ip netns add "$A"
ip netns add "$B"
ip link add "$VA" type veth peer name "$VB"
ip link set "$VA" netns "$A"
ip link set "$VB" netns "$B"
ip -n "$A" addr add 10.231.0.1/24 dev "$VA"
ip -n "$B" addr add 10.231.0.2/24 dev "$VB"
for ns in "$A" "$B"; do ip -n "$ns" link set lo up; done
ip -n "$A" link set "$VA" up
ip -n "$B" link set "$VB" up
ip -n "$A" route add 224.0.0.0/4 dev "$VA"
ip -n "$B" route add 224.0.0.0/4 dev "$VB"

# The bad-input check: one clear error naming the variable, exit 1.
if EDL_DDS_INTERFACE=not-an-address "$BIN/edl_test_patch_link" recv 7 1 1 > "$WORK/bad.txt" 2>&1; then
  fail "a bad EDL_DDS_INTERFACE was accepted"
fi
grep -q "EDL_DDS_INTERFACE=not-an-address: not an IPv4 address" "$WORK/bad.txt" || { cat "$WORK/bad.txt"; fail "no clear error for a bad EDL_DDS_INTERFACE"; }

link() {  # link NAME: one transfer of 60 patches from A to B
  local n=60
  EDL_DDS_INTERFACE=10.231.0.2 ip netns exec "$B" "$BIN/edl_test_patch_link" recv 7 $n 120 > "$WORK/$1.recv" 2> "$WORK/$1.recv.err" &
  local rpid=$!
  EDL_DDS_INTERFACE=10.231.0.1 ip netns exec "$A" "$BIN/edl_test_patch_link" send 7 $n 120 > "$WORK/$1.send" 2> "$WORK/$1.send.err" \
    || { cat "$WORK/$1.send" "$WORK/$1.send.err" "$WORK/$1.recv.err"; kill $rpid 2>/dev/null; fail "$1: sender failed"; }
  wait $rpid || { cat "$WORK/$1.recv" "$WORK/$1.recv.err"; fail "$1: receiver failed"; }
  grep -q "recv: $n of $n patches .* 0 bad" "$WORK/$1.recv" || { cat "$WORK/$1.recv"; fail "$1: not every patch intact"; }
  echo "$1: $(cat "$WORK/$1.send") / $(cat "$WORK/$1.recv")"
}
link clean
ip netns exec "$B" nft add table inet edl_loss
ip netns exec "$B" nft add chain inet edl_loss input '{ type filter hook input priority 0; }'
ip netns exec "$B" nft add rule inet edl_loss input meta l4proto udp numgen random mod 100 '<' 5 counter drop
link lossy
dropped=$(ip netns exec "$B" nft list ruleset | sed -n 's/.*counter packets \([0-9]*\).*/\1/p')
echo "lossy: $dropped UDP datagrams dropped on the way in"
[[ ${dropped:-0} -ge 10 ]] || fail "the loss rule dropped only ${dropped:-0} packets"
ip netns exec "$B" nft delete table inet edl_loss

cd "$SRC"
before=$(ip -n "$A" -s -j link show "$VA" | python3 -c "import json,sys; print(json.load(sys.stdin)[0]['stats64']['tx']['bytes'])")
ip netns exec "$A" env EDL_DDS_INTERFACE=10.231.0.1 "$BIN/edl" run scenarios/pathfinder_terrain.yaml --out "$WORK/x" \
  --set terrain.server.transport=dds --launch "instruments=ip netns exec $B env EDL_DDS_INTERFACE=10.231.0.2" \
  > "$WORK/x.txt" 2>&1 || { cat "$WORK/x.txt"; tail -20 "$WORK/x/logs/"*.log; fail "the two-host run exited non-zero"; }
after=$(ip -n "$A" -s -j link show "$VA" | python3 -c "import json,sys; print(json.load(sys.stdin)[0]['stats64']['tx']['bytes'])")
[[ $(json "$WORK/x/summary.json" "j['end_reason']") == touchdown ]] || fail "the two-host run did not reach touchdown"
grep -q "over DDS" "$WORK/x/logs/instruments.log" || fail "the instruments did not take patches over DDS"
sent=$(( (after - before) / 1000000 ))
[[ $sent -ge 5 ]] || fail "only $sent MB crossed the link: the services did not talk across it"
"$BIN/edl" run scenarios/pathfinder_terrain.yaml --out "$WORK/ref" > "$WORK/ref.txt" 2>&1 || { cat "$WORK/ref.txt"; fail "the one-host run exited non-zero"; }
for f in "$WORK/ref/telemetry/"*.csv; do
  cmp "$f" "$WORK/x/telemetry/$(basename "$f")" || fail "telemetry $(basename "$f") differs between the one-host (shm) and two-host (dds) runs"
done
echo "two-host run: $sent MB from the terrain's host to the instruments' host, $(json "$WORK/x/summary.json" "j['steps']") steps, telemetry identical to the one-host run"
pass "terrain patches across two hosts over DDS: all intact, on a clean link and with 5 % datagram loss; a two-host run equals the one-host run"
