# Run as: sh scripts/setup_debian.sh
# Installs the Debian packages listed in scripts/debian_packages.txt that are not installed yet.
# Uses sudo when not run as root. Idempotent: does nothing (and needs no network) when all are
# present.
set -eu
list="$(dirname "$0")/debian_packages.txt"
wanted=$(grep -v '^[[:space:]]*#' "$list" | awk 'NF > 1 { for (i = 2; i <= NF; ++i) print $i }' | sort -u)
missing=""
for p in $wanted; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "setup_debian: installing$missing"
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
$sudo apt-get update -q
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends $missing
