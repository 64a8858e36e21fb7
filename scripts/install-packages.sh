# scripts/install-packages.sh: sourced by setup.sh, sanitize.sh and fuzz.sh.
# install_packages PKG...: apt-get installs those of the Debian packages that are missing
# (no recommends; sudo when not root). Nothing is fetched when all are installed.
install_packages() {
  local sudo_cmd=() missing=() p
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    "${sudo_cmd[@]}" apt-get update -q
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}
