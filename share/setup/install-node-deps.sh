#!/bin/sh
# Installs what the MCAP checks need (tests/mcap_check: the official TypeScript MCAP reader
# @mcap/core with @mcap/nodejs and @mcap/support, and Foxglove's ROS 2 message parser and CDR
# reader @foxglove/rosmsg and @foxglove/rosmsg2-serialization, under Node.js). Idempotent: Node.js and npm
# come from apt-get only if `node` is missing; the npm packages are installed from
# tests/mcap_check/package-lock.json (npm ci) unless node_modules already matches it.
# Usage: share/setup/install-node-deps.sh   (as root, or with sudo available, if node is missing)
set -eu

here=$(cd "$(dirname "$0")" && pwd)
check_dir="$here/../../tests/mcap_check"

if ! command -v node >/dev/null 2>&1; then
  echo "install-node-deps: node not found; installing nodejs and npm with apt-get"
  sudo_cmd=""
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
  $sudo_cmd apt-get update
  $sudo_cmd env DEBIAN_FRONTEND=noninteractive apt-get install -y nodejs npm
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "install-node-deps: npm not found; installing npm with apt-get"
  sudo_cmd=""
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
  $sudo_cmd env DEBIAN_FRONTEND=noninteractive apt-get install -y npm
fi

cd "$check_dir"
# npm writes node_modules/.package-lock.json after a successful install; skip when it matches.
if [ -f node_modules/.package-lock.json ] &&
   node -e '
     const want = require("./package-lock.json").packages, have = require("./node_modules/.package-lock.json").packages;
     for (const [k, v] of Object.entries(want)) if (k && (!have[k] || have[k].version !== v.version)) process.exit(1);
   ' 2>/dev/null; then
  echo "install-node-deps: tests/mcap_check/node_modules is up to date"
else
  if [ -f package-lock.json ]; then
    npm ci --no-audit --no-fund
  else
    npm install --no-audit --no-fund
  fi
fi
node -e 'Promise.all(["@mcap/core", "@mcap/nodejs", "@mcap/support", "@foxglove/rosmsg", "@foxglove/rosmsg2-serialization"].map((m) => import(m))).then(() => console.log("install-node-deps: @mcap/core, @mcap/nodejs, @mcap/support, @foxglove/rosmsg and @foxglove/rosmsg2-serialization load under node " + process.version))'
