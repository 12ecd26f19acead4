#!/usr/bin/env bash
# Prints the built-in shader with every live option (the keys that reach it
# as uniforms) read as its default value instead: the shader as it would be
# with those keys pipeline constants, for timing the uniforms against it in
# one build (docs/speed.md, "Live options: uniforms against constants"):
#
#   scripts/constant-options-shader.sh [SPHERES_BINARY] > constants.wgsl
#   spheres bench --size 640x360 --frames 10 --entry fragment --shader constants.wgsl
#
# The defaults come from the binary's own option table.
set -euo pipefail
spheres=${1:-target/release/spheres}
shader=$("$spheres" shader)
# `| `KEY` | `DEFAULT` | …` rows of the option table, for the keys whose
# value the shader reads as frame.options.key.
while IFS='|' read -r _ key default _; do
  key=$(echo "$key" | tr -d ' `')
  default=$(echo "$default" | tr -d ' `')
  field=$(echo "$key" | tr 'A-Z' 'a-z')
  case "$shader" in
    *"frame.options.$field"*) shader=${shader//"frame.options.$field"/"$default"} ;;
  esac
done < <("$spheres" example-config --markdown | grep '^| `')
printf '%s' "$shader"
