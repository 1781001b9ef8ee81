#!/usr/bin/env bash
# Creates the PKI and signed access-control documents for DDS Security (Fast DDS builtin plugins
# PKI-DH, Access-Permissions, AES-GCM-GMAC) for an airport of pads:
#   identity CA          signs one identity certificate per service instance ("<pad>/<service>")
#   permissions CA       signs the governance and every permissions document. It is a SEPARATE CA
#                        on purpose: with one CA, Debian's Fast DDS 2.9.1 accepts a permissions file
#                        that a participant signed itself with its identity key (fixed upstream in
#                        2.9.2); with two, an identity key cannot produce a valid permissions file.
#   governance.xml/.p7s  discovery and liveliness protected, estimates (locations, measurements)
#                        signed and encrypted, sensor streams at least signed (switches below)
#   permissions_<pad>_<service>.xml/.p7s
#                        each service publishes only the topics it owns and subscribes only to the
#                        ones it needs, in its own pad's partition (pad.<id>); the recorder and the
#                        monitor read every pad (pad.*) and publish only their own health
#                        (in pad.airport, or the one pad's partition they serve).
#
# Usage: make-certs.sh --out DIR [--pads "A B"] [--days N] [--domain-max N]
#                      [--sensor-protection NONE|SIGN|ENCRYPT] [--estimate-protection SIGN|ENCRYPT]
#                      [--discovery-protection NONE|SIGN|ENCRYPT]
# Cost of the switches (bench/dds-security/pad_cost.sh, figures in deploy/security/README.md):
# SIGN adds an HMAC per submessage, ENCRYPT AES-GCM over the payload. Security costs a pad about
# 0.2-0.3 cores; unsigned sensor streams (NONE) measured no cheaper than SIGN, hence SIGN.
set -euo pipefail

out="" pads="A B" days=825 domain_max=232
sensor_protection=SIGN estimate_protection=ENCRYPT discovery_protection=ENCRYPT
die() { echo "make-certs.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=${2:?}; shift 2 ;;
    --pads) pads=${2:?}; shift 2 ;;
    --days) days=${2:?}; shift 2 ;;
    --domain-max) domain_max=${2:?}; shift 2 ;;
    --sensor-protection) sensor_protection=${2:?}; shift 2 ;;
    --estimate-protection) estimate_protection=${2:?}; shift 2 ;;
    --discovery-protection) discovery_protection=${2:?}; shift 2 ;;
    -h|--help) sed -n 2,25p "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$out" ] || die "--out DIR is required"
case "$sensor_protection" in NONE|SIGN|ENCRYPT) ;; *) die "--sensor-protection: NONE, SIGN or ENCRYPT, got '$sensor_protection'" ;; esac
case "$estimate_protection" in SIGN|ENCRYPT) ;; *) die "--estimate-protection: SIGN or ENCRYPT, got '$estimate_protection'" ;; esac
case "$discovery_protection" in NONE|SIGN|ENCRYPT) ;; *) die "--discovery-protection: NONE, SIGN or ENCRYPT, got '$discovery_protection'" ;; esac
for p in $pads; do [[ "$p" =~ ^[A-Za-z0-9_-]{1,16}$ ]] || die "pad id '$p' is not 1..16 characters of [A-Za-z0-9_-]"; done
command -v openssl >/dev/null || die "openssl not found (Debian package openssl)"

mkdir -p "$out"
cd "$out"
umask 077  # private keys readable by the owner only

# --- the two certificate authorities (ECDSA P-256, as Fast DDS's PKI-DH expects) ---------------
make_ca() {  # name subject
  [ -f "$1.pem" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$1.key"
  openssl req -x509 -new -key "$1.key" -sha256 -days "$days" -subj "$2" -out "$1.pem" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}
make_ca identity_ca "/C=XX/O=mmE-Loc airport/CN=mmE-Loc identity CA"
make_ca permissions_ca "/C=XX/O=mmE-Loc airport/CN=mmE-Loc permissions CA"

subject_of() { echo "CN=$1/$2,O=mmE-Loc airport,C=XX"; }  # pad service (DDS subject_name form)

make_identity() {  # pad service
  local base="identity_$1_$2"
  [ -f "$base.pem" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$base.key"
  openssl req -new -key "$base.key" -subj "/C=XX/O=mmE-Loc airport/CN=$1\/$2" -out "$base.csr"
  openssl x509 -req -in "$base.csr" -CA identity_ca.pem -CAkey identity_ca.key -CAcreateserial \
    -sha256 -days "$days" -out "$base.pem" 2>/dev/null
  rm -f "$base.csr"
}

sign() {  # xml: S/MIME signature by the permissions CA, as the Access-Permissions plugin reads it
  openssl smime -sign -in "$1" -text -out "${1%.xml}.p7s" -signer permissions_ca.pem \
    -inkey permissions_ca.key
}

# --- governance ---------------------------------------------------------------------------------
topic_rule() {  # expression protection
  local data=$2 meta=$2
  cat <<XML
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$meta</metadata_protection_kind>
          <data_protection_kind>$data</data_protection_kind>
        </topic_rule>
XML
}
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by deploy/security/make-certs.sh: sensors $sensor_protection, estimates $estimate_protection, discovery $discovery_protection. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>$domain_max</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$discovery_protection</discovery_protection_kind>
      <liveliness_protection_kind>$discovery_protection</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
XML
  topic_rule "mmeloc/drone_location" "$estimate_protection"
  topic_rule "mmeloc/drone_measurement" "$estimate_protection"
  topic_rule "mmeloc/events" "$sensor_protection"
  topic_rule "mmeloc/radar" "$sensor_protection"
  topic_rule "mmeloc/imu" "$sensor_protection"
  topic_rule "mmeloc/*" SIGN  # object tracks, ground truth, health
  cat <<XML
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
} > governance.xml
sign governance.xml

# --- permissions: who publishes and subscribes what, per pad -----------------------------------
# service: topics it publishes | topics it subscribes (without the mmeloc/ prefix)
declare -A publishes=(
  [radar-driver]="radar" [event-driver]="events" [tracker]="drone_measurement object_tracks"
  [optimizer]="drone_location" [world-sim]="ground_truth imu" [flight-link]="imu"
  [recorder]="" [monitor]=""
)
declare -A subscribes=(
  [radar-driver]="" [event-driver]="" [tracker]="events radar" [optimizer]="drone_measurement imu"
  [world-sim]="" [flight-link]="drone_location"
  [recorder]="events radar imu drone_measurement object_tracks drone_location ground_truth health"
  [monitor]="events radar imu drone_measurement object_tracks drone_location ground_truth health"
)
pad_services="radar-driver event-driver tracker optimizer world-sim flight-link"
airport_services="recorder monitor"

topics_xml() { for t in $1; do printf '            <topic>mmeloc/%s</topic>\n' "$t"; done; }
permissions() {  # pad service partition
  local base="permissions_$1_$2" not_before not_after
  not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)  # tolerate clocks a little behind
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$1_$2">
      <subject_name>$(subject_of "$1" "$2")</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>$domain_max</max></id_range></domains>
        <publish>
          <topics>
$(topics_xml "${publishes[$2]} health")
          </topics>
          <partitions><partition>$3</partition></partitions>
        </publish>
XML
    if [ -n "${subscribes[$2]}" ]; then
      cat <<XML
        <subscribe>
          <topics>
$(topics_xml "${subscribes[$2]}")
          </topics>
          <partitions><partition>$4</partition></partitions>
        </subscribe>
XML
    fi
    cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } > "$base.xml"
  sign "$base.xml"
}

for pad in $pads; do
  for s in $pad_services; do
    make_identity "$pad" "$s"
    permissions "$pad" "$s" "pad.$pad" "pad.$pad"
  done
done
for s in $airport_services; do  # airport-wide: identity "airport/<service>", reads every pad
  make_identity airport "$s"
  # Publishes only its health: as pad "airport", or as the one pad it serves (recorder --pads A).
  permissions airport "$s" "pad.*" "pad.*"
done
echo "make-certs.sh: wrote $(ls identity_*_*.pem | wc -l) identities for pads '$pads' + airport in $PWD"
