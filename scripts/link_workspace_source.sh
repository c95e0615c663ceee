#!/bin/sh
# scripts/link_workspace_source.sh WORKSPACE: makes WORKSPACE/src/fuzzy_visual_servo the package
# for catkin, as a folder of links to each top-level entry of this repository but the workspaces
# themselves and .git (issue 24): a link to the whole repository put the workspace inside its own
# source, and every rosrun printed "find: File system loop detected". Run by make before each
# build, it adds links for new entries and removes those to entries that are gone; it replaces
# nothing that is not one of its links.
set -eu
repo="$(cd "$(dirname "$0")/.." && pwd)"
ws="${1:?usage: link_workspace_source.sh WORKSPACE}"
pkg="$ws/src/fuzzy_visual_servo"
mkdir -p "$ws/src"
# The former link to the whole repository.
if [ -L "$pkg" ]; then rm "$pkg"; fi
mkdir -p "$pkg"
for link in "$pkg"/* "$pkg"/.[!.]*; do
  if [ -L "$link" ] && [ ! -e "$link" ]; then rm "$link"; fi
done
for entry in "$repo"/* "$repo"/.[!.]*; do
  [ -e "$entry" ] || continue
  name="$(basename "$entry")"
  case "$name" in .git | .ws | .ws-*) continue ;; esac
  target="../../../$name"
  if [ -L "$pkg/$name" ]; then
    [ "$(readlink "$pkg/$name")" = "$target" ] || ln -sfn "$target" "$pkg/$name"
  elif [ -e "$pkg/$name" ]; then
    echo "link_workspace_source.sh: $pkg/$name is no link of this script's; leaving it" >&2
  else
    ln -s "$target" "$pkg/$name"
  fi
done
