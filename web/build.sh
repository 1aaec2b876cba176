#!/usr/bin/env bash
# Builds the static site: index.html, the wasm-bindgen glue (.js) and the page's .wasm, in
# target/site/ (or $SITE_DIR). Serve it with any static server, e.g.
#
#   bash web/build.sh && python3 -m http.server -d target/site 8000
#
# Adds the wasm32-unknown-unknown target and installs wasm-bindgen-cli at the version Cargo.lock
# pins when either is missing (the CLI and the wasm-bindgen crate refuse each other otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."

site=${SITE_DIR:-target/site}
target_dir=${CARGO_TARGET_DIR:-target}
profile=web

# The wasm-bindgen version the page was built against, from Cargo.lock.
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if [ -z "$version" ]; then
  echo "web/build.sh: Cargo.lock names no wasm-bindgen version; run cargo once to write it" >&2
  exit 2
fi

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  echo "adding the Rust target wasm32-unknown-unknown" >&2
  rustup target add wasm32-unknown-unknown
fi

if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $version" ]; then
  echo "installing wasm-bindgen-cli $version (a few minutes, once)" >&2
  # --locked builds the CLI with the dependencies it was released with; a registry that lacks
  # one of those exact versions makes cargo pick the newest compatible ones instead. --force:
  # cargo's record of what it installed may name a binary that is gone or of another version.
  cargo install wasm-bindgen-cli --version "$version" --locked --force \
    || cargo install wasm-bindgen-cli --version "$version" --force
fi

cargo build -p vortex-apf-web --target wasm32-unknown-unknown --profile "$profile"

# Written beside the site, then moved into place, so a failed build leaves no half site.
staging="$site.partial"
rm -rf "$staging"
mkdir -p "$staging"
wasm-bindgen --target web --no-typescript --out-dir "$staging" \
  "$target_dir/wasm32-unknown-unknown/$profile/vortex_apf_web.wasm"
cp web/index.html "$staging/"
rm -rf "$site"
mv "$staging" "$site"
echo "wrote $site/ ($(du -h "$site/vortex_apf_web_bg.wasm" | cut -f1) of wasm)" >&2
