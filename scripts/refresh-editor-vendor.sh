#!/bin/sh
# Refresh the editor's front-end libraries from the npm registry.
#
# The editor never loads anything from a CDN: the files below are shipped inside
# the Python package (pelea_py/editor/static/vendor/) with their licences, and
# this script is the only way they change. Run it, look at the diff, commit.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
vendor="$here/pelea_py/editor/static/vendor"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --no-audit --no-fund --silent cytoscape@3 dagre@0.8 cytoscape-dagre@2
rm -rf "$vendor"
mkdir -p "$vendor"
copy() {  # package, file inside it, name in vendor/
    cp "node_modules/$1/$2" "$vendor/$3"
}
copy cytoscape dist/cytoscape.min.js cytoscape.min.js
copy dagre dist/dagre.min.js dagre.min.js
copy cytoscape-dagre cytoscape-dagre.js cytoscape-dagre.js
for package in cytoscape dagre cytoscape-dagre graphlib lodash; do
    licence=$(ls node_modules/$package/LICENSE* 2>/dev/null | head -1)
    cp "$licence" "$vendor/LICENSE.$package"
done
{
    echo "Front-end libraries of the editor, from the npm registry (scripts/refresh-editor-vendor.sh)."
    echo "All MIT-licensed; each licence is beside this file as LICENSE.<package>."
    for package in cytoscape dagre cytoscape-dagre graphlib lodash; do
        version=$(node -p "require('./node_modules/$package/package.json').version")
        echo "$package $version"
    done
} > "$vendor/VERSIONS"
echo "vendor/ refreshed:"; cat "$vendor/VERSIONS"
