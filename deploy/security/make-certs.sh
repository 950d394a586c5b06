#!/usr/bin/env bash
# make-certs.sh SCENARIO OUT_DIR: the files of a secure swarm for SCENARIO's robots (openssl).
#
#   OUT_DIR/ca.pem, ca.key          a certificate authority of its own (keep ca.key off the robots)
#   OUT_DIR/members/NAME.pem, .key  one identity per member: world, robot_<id> for every robot,
#                                   monitor (reads only), tool (erc-fault's live faults)
#   OUT_DIR/governance.p7s          the domain's rules, signed by the CA: no participant without a
#                                   certificate of the CA joins; discovery, liveliness and every
#                                   topic's submessages (their data with them) encrypted and
#                                   authenticated; every topic access-controlled
#   OUT_DIR/permissions.p7s         what each member may publish and read, signed by the CA
#
# Options: --days N (validity of the certificates and permissions, default 365), --force (replace
# the files of an existing OUT_DIR). Keys are EC P-256. Run the swarm with
#   erc-launch SCENARIO --secure OUT_DIR
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)

usage() {
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit "${1:-2}"
}
days=365
force=0
args=()
while [ $# -gt 0 ]; do
  case $1 in
    -h | --help) usage 0 ;;
    --days) [ $# -ge 2 ] || usage; days=$2; shift 2 ;;
    --force) force=1; shift ;;
    -*) echo "make-certs.sh: unknown option $1" >&2; usage ;;
    *) args+=("$1"); shift ;;
  esac
done
[ ${#args[@]} -eq 2 ] || usage
scenario=${args[0]}
out=${args[1]}
case $days in '' | *[!0-9]*) echo "make-certs.sh: --days: expected a whole number of days, found '$days'" >&2; exit 2 ;; esac
[ "$days" -ge 1 ] && [ "$days" -le 36500 ] || { echo "make-certs.sh: --days: expected 1 to 36500, found $days" >&2; exit 2; }
bash "$top/deploy/install-deps.sh" security >&2  # openssl

# The robots, as the runtime reads the scenario.
sim=${ERC_SIM:-}
if [ -z "$sim" ]; then
  for candidate in "${ERC_BUILD_DIR:-$top/build}/bin/erc-sim" "$(dirname "$0")/../../bin/erc-sim" "$(command -v erc-sim || true)"; do
    if [ -n "$candidate" ] && [ -x "$candidate" ]; then sim=$candidate; break; fi
  done
fi
[ -n "$sim" ] || { echo "make-certs.sh: erc-sim not found: build the project first (deploy/build.sh)" >&2; exit 2; }
ids=$("$sim" "$scenario" --robot-ids) || exit 2

if [ -e "$out/ca.pem" ] && [ $force -eq 0 ]; then
  echo "make-certs.sh: $out already holds a swarm's certificate authority; --force replaces every file" >&2
  exit 2
fi
mkdir -p "$out/members"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log=$work/openssl.log
run() { "$@" > "$log" 2>&1 || { echo "make-certs.sh: failed: $*" >&2; cat "$log" >&2; exit 1; }; }

members=(world)
for id in $ids; do members+=("robot_$id"); done
members+=(monitor tool)

# The subject's last part is the common name, so that its RFC 2253 form (the one the permissions
# name) reads "CN=NAME,O=ERC swarm".
organisation="ERC swarm"
umask 077
run openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$work/ca.key"
run openssl req -new -x509 -sha256 -days "$days" -key "$work/ca.key" -subj "/O=$organisation/CN=ERC swarm CA" -out "$work/ca.pem"
serial=1
for m in "${members[@]}"; do
  run openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$work/$m.key"
  run openssl req -new -sha256 -key "$work/$m.key" -subj "/O=$organisation/CN=$m" -out "$work/$m.csr"
  run openssl x509 -req -sha256 -days "$days" -in "$work/$m.csr" -CA "$work/ca.pem" -CAkey "$work/ca.key" \
    -set_serial $serial -out "$work/$m.pem"
  serial=$((serial + 1))
done

# Governance: one rule for every domain of the swarm's range. Every submessage of every topic is
# encrypted whole (metadata protection: the data, heartbeats, acknowledgements and gaps), so a
# second encryption of the data alone (data protection) would only cost time (published pentagon,
# lockstep, the run after start-up: 2.3-2.6 s without it, 2.7 s with it).
cat > "$work/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>231</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
topics() { for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done; }
grant() {  # NAME, then "publish" topics, "--", "subscribe" topics
  local name=$1
  shift
  local pub=() sub=() side=pub
  for t in "$@"; do
    if [ "$t" = -- ]; then side=sub; continue; fi
    if [ $side = pub ]; then pub+=("$t"); else sub+=("$t"); fi
  done
  cat <<EOF
    <grant name="$name">
      <subject_name>CN=$name,O=$organisation</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>231</max></id_range></domains>
EOF
  if [ ${#pub[@]} -gt 0 ]; then
    printf '        <publish>\n          <topics>\n'
    topics "${pub[@]}"
    printf '          </topics>\n        </publish>\n'
  fi
  if [ ${#sub[@]} -gt 0 ]; then
    printf '        <subscribe>\n          <topics>\n'
    topics "${sub[@]}"
    printf '          </topics>\n        </subscribe>\n'
  fi
  cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
  echo '  <permissions>'
  # The world: every robot's sensors, the run's status and events and its own refusals; it reads
  # commands, the robots' link and refusal reports and the live faults.
  world_pub=(erc/world_status erc/world_events erc/rejected erc/fault_control)
  for id in $ids; do world_pub+=("erc/sensors/$id"); done
  grant world "${world_pub[@]}" -- erc/command erc/state erc/links erc/rejected erc/fault_control
  # A robot: its state (robots read each other's) and command, its link and refusal reports; it
  # reads the states, the run's status and events (an agent reads the events only), the live
  # faults and its own sensors only.
  for id in $ids; do
    grant "robot_$id" erc/state erc/command erc/links erc/rejected -- \
      erc/state erc/world_status erc/world_events erc/fault_control "erc/sensors/$id"
  done
  # A monitor reads; a tool (erc-fault) also publishes the live faults.
  grant monitor -- erc/state erc/world_status erc/links erc/rejected erc/fault_control
  grant tool erc/fault_control -- erc/state erc/world_status erc/links erc/rejected erc/fault_control
  echo '  </permissions>'
  echo '</dds>'
} > "$work/permissions.xml"

for doc in governance permissions; do
  run openssl smime -sign -text -in "$work/$doc.xml" -out "$work/$doc.p7s" -signer "$work/ca.pem" -inkey "$work/ca.key"
done

# Everything made: now into OUT_DIR (a failure above left it as it was).
cp "$work/ca.pem" "$work/ca.key" "$work/governance.xml" "$work/governance.p7s" "$work/permissions.xml" \
  "$work/permissions.p7s" "$out/"
for m in "${members[@]}"; do cp "$work/$m.pem" "$work/$m.key" "$out/members/"; done
chmod 644 "$out"/*.pem "$out"/*.p7s "$out"/*.xml "$out"/members/*.pem
echo "made a secure swarm's files for ${#members[@]} members (${members[*]}) in $out, valid $days days"
