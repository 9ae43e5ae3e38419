#!/bin/sh
# Refresh the editor's front-end libraries from the npm registry.
#
# The editor never loads anything from a CDN: the files below are shipped inside
# the Python package with their licences, and this script is the only way they
# change. Run it, look at the diff, commit.
#   pelea_py/editor/static/vendor/  cytoscape (the diagram)
#   pelea_py/layout/vendor/         elkjs (the layout, which pelea draw runs too)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
editor="$here/pelea_py/editor/static/vendor"
layout="$here/pelea_py/layout/vendor"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --no-audit --no-fund --silent cytoscape@3 elkjs@0.13
rm -rf "$editor" "$layout"
mkdir -p "$editor" "$layout"
cp node_modules/cytoscape/dist/cytoscape.min.js "$editor/cytoscape.min.js"
cp "$(ls node_modules/cytoscape/LICENSE* | head -1)" "$editor/LICENSE.cytoscape"
cp node_modules/elkjs/lib/elk.bundled.js "$layout/elk.bundled.js"
cp "$(ls node_modules/elkjs/LICENSE* | head -1)" "$layout/LICENSE.elkjs"
version() { node -p "require('./node_modules/$1/package.json').version"; }
{
    echo "Front-end library of the editor, from the npm registry (scripts/refresh-editor-vendor.sh)."
    echo "MIT-licensed; its licence is beside this file as LICENSE.cytoscape."
    echo "cytoscape $(version cytoscape)"
} > "$editor/VERSIONS"
{
    echo "The layout engine of the editor and pelea draw, from the npm registry (scripts/refresh-editor-vendor.sh)."
    echo "EPL-2.0 (or GPL-3.0-or-later); its licence is beside this file as LICENSE.elkjs."
    echo "elkjs $(version elkjs)"
} > "$layout/VERSIONS"
echo "vendor/ refreshed:"; cat "$editor/VERSIONS" "$layout/VERSIONS"
