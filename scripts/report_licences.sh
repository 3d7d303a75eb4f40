#!/usr/bin/env bash
# Regenerates framework/report-assets/THIRD-PARTY-NOTICES: which packages the vendored report
# bundles contain, at which versions, with each package's licence and copyright lines.
#   - the bundles are packed from npm at the versions below and must be byte-identical to the
#     vendored files (so a stale version list fails instead of describing other files);
#   - each bundle's source map names every file rollup put in it; a file under node_modules/<pkg>/
#     is that package, a file ../../<pkg>/build/ is a sibling package of the vega monorepo at the
#     version vega's package.json pins;
#   - a third-party package's version is the newest one published before the bundle (plus one
#     day) whose files are identical to the source map's sourcesContent, so it is checked, not
#     guessed from a range;
#   - the licence is the package's own LICENSE file at that version; vega's monorepo packages that
#     ship none are covered by the vega repository's LICENSE (LICENSE.vega here);
#   - licence and copyright comments inside the bundled sources (code adapted from elsewhere) are
#     listed verbatim at the end.
# Needs node, npm and the network (the npm registry). Run by hand after updating the bundles;
# never run by the build or CI. Usage: scripts/report_licences.sh [OUTPUT] (default: the file above).
set -euo pipefail

# Keep in step with framework/report-assets/README.md.
bundles=(vega@5.33.1 vega-lite@5.23.0 vega-embed@6.29.0)

repo=$(cd "$(dirname "$0")/.." && pwd)
assets="$repo/framework/report-assets"
out=${1:-"$assets/THIRD-PARTY-NOTICES"}
for tool in node npm tar; do
  command -v "$tool" >/dev/null || { echo "report_licences: $tool is required" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

node - "$assets" "$work" "$out" "${bundles[@]}" <<'EOF'
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs'), path = require('path');
const [assets, work, outFile, ...bundleSpecs] = process.argv.slice(2);
const die = (msg) => { console.error('report_licences: ' + msg); process.exit(1); };
const npm = (args) => execFileSync('npm', args, { cwd: work, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

const unpacked = new Map();
function unpack(name, version) {
  const key = name + '@' + version;
  if (!unpacked.has(key)) {
    const info = JSON.parse(npm(['pack', key, '--json', '--pack-destination', work]));
    const tgz = path.join(work, info[0].filename);
    const dir = path.join(work, 'pkg', key.replace('/', '+'));
    fs.mkdirSync(dir, { recursive: true });
    execFileSync('tar', ['-xzf', tgz, '-C', dir, '--strip-components=1']);
    fs.unlinkSync(tgz);
    unpacked.set(key, dir);
  }
  return unpacked.get(key);
}
const times = new Map();
function publishTimes(name) {
  if (!times.has(name)) times.set(name, JSON.parse(npm(['view', name, 'time', '--json'])));
  return times.get(name);
}
// Enough of semver for the ranges these packages pin: x.y.z, ~x.y.z, ^x.y.z.
function satisfies(v, range) {
  const m = /^([~^]?)(\d+)\.(\d+)\.(\d+)$/.exec(range.trim());
  if (!m) die(`cannot read the version range ${range}`);
  const [a, b] = [v.split('.').map(Number), m.slice(2).map(Number)];
  const cmp = a[0] - b[0] || a[1] - b[1] || a[2] - b[2];
  if (m[1] === '') return cmp === 0;
  if (cmp < 0 || a[0] !== b[0]) return false;
  return m[1] === '^' ? (b[0] > 0 || a[1] === b[1]) : a[1] === b[1];
}
const readJson = (file) => JSON.parse(fs.readFileSync(file, 'utf8'));

// name@version -> { name, version, bundles:Set, dir, monorepo }
const packages = new Map();
const inSourceNotices = new Map();  // comment text -> Set of "bundle: source file"
// `same`: the bundled files are identical to the published package's.
function note(name, version, bundle, dir, same) {
  const key = name + '@' + version;
  if (!packages.has(key)) packages.set(key, { name, version, bundles: new Set(), dir, same });
  packages.get(key).bundles.add(bundle);
}

// Comments of a source file that mention a copyright or a licence or say the code is adapted or
// ported from elsewhere, verbatim. Only comments that
// open a line: a "/*" inside a string literal would otherwise swallow code.
function licenceComments(text) {
  const found = [];
  const re = /^[ \t]*\/\*[\s\S]*?\*\/|(?:^[ \t]*\/\/.*\n?)+/gm;
  for (const m of text.matchAll(re)) {
    const c = m[0].replace(/^[ \t]+/gm, '').trimEnd();
    if (/\bcopyright\b|\blicen[cs]e[ds]?\b|\badapted from\b|\bported from\b/i.test(c)) found.push(c);
  }
  return found;
}

for (const spec of bundleSpecs) {
  const at = spec.lastIndexOf('@');
  const bundle = spec.slice(0, at), version = spec.slice(at + 1);
  const dir = unpack(bundle, version);
  const file = `${bundle}.min.js`;
  const packed = path.join(dir, 'build', file);
  if (!fs.readFileSync(packed).equals(fs.readFileSync(path.join(assets, file))))
    die(`${file} is not the published build of ${spec}: update the versions in this script`);
  const pkg = readJson(path.join(dir, 'package.json'));
  const published = Date.parse(publishTimes(bundle)[version]);
  note(bundle, version, file, dir, true);
  const map = readJson(packed + '.map');
  const byPackage = new Map();  // name -> { monorepo, files: [[path in package, content]] }
  map.sources.forEach((source, i) => {
    const content = map.sourcesContent[i];
    const k = source.lastIndexOf('node_modules/');
    const rest = k >= 0 ? source.slice(k + 13) : source.replace(/^(\.\.\/)+/, '');
    for (const c of licenceComments(content)) {
      if (!inSourceNotices.has(c)) inSourceNotices.set(c, new Set());
      inSourceNotices.get(c).add(`${file}: ${rest}`);
    }
    if (k < 0 && (rest.startsWith('src/') || rest === 'index.js')) return;  // the bundle's own code
    const parts = rest.split('/');
    const name = parts[0].startsWith('@') ? parts[0] + '/' + parts[1] : parts[0];
    if (!byPackage.has(name)) byPackage.set(name, { monorepo: k < 0, files: [] });
    byPackage.get(name).files.push([rest.slice(name.length + 1), content]);
  });
  // Candidate versions: released (x.y.z) before the bundle plus a day, in `range` if given, newest first.
  const candidates = (name, range) => Object.entries(publishTimes(name))
    .filter(([v, t]) => /^\d+\.\d+\.\d+$/.test(v) && Date.parse(t) <= published + 86400e3 && (!range || satisfies(v, range)))
    .sort((a, b) => Date.parse(b[1]) - Date.parse(a[1]))
    .slice(0, 12).map(([v]) => v);
  const holds = (name, v, files) => files.every(([rel, content]) => {
    const f = path.join(unpack(name, v), rel);
    return fs.existsSync(f) && fs.readFileSync(f, 'utf8') === content;
  });
  // Monorepo siblings are built in the monorepo, so their files may differ from the published
  // build of the same version: the range a package pins (the bundle's own package.json, else a
  // sibling's) bounds them; within it, a content match wins, else the newest version.
  const pins = [pkg.dependencies || {}];
  const pending = [...byPackage].filter(([, e]) => e.monorepo).map(([name]) => name);
  while (pending.length) {
    const i = pending.findIndex((name) => pins.some((d) => d[name]));
    if (i < 0) die(`${file}: no package pins the version of ${pending.join(', ')}`);
    const name = pending.splice(i, 1)[0];
    const range = pins.find((d) => d[name])[name];
    const vs = candidates(name, range);
    if (vs.length === 0) die(`${file}: no published version of ${name} in ${range}`);
    const same = vs.find((c) => holds(name, c, byPackage.get(name).files));
    const v = same || vs[0];
    note(name, v, file, unpack(name, v), Boolean(same));
    pins.push(readJson(path.join(unpack(name, v), 'package.json')).dependencies || {});
  }
  for (const [name, { monorepo, files }] of byPackage) {
    if (monorepo) continue;
    const vs = candidates(name);
    const v = vs.find((c) => holds(name, c, files));
    if (!v) die(`${file}: no published version of ${name} holds the bundled files (tried ${vs.join(', ')})`);
    note(name, v, file, unpack(name, v), true);
  }
}

// Licence text, licence name and copyright lines of each package.
const copyrightLine = /^[ \t]*Copyright[ \t]+(\(c\)|©|\d)/i;
const vegaLicence = fs.readFileSync(path.join(assets, 'LICENSE.vega'), 'utf8');
for (const p of packages.values()) {
  const meta = readJson(path.join(p.dir, 'package.json'));
  p.licence = typeof meta.license === 'string' ? meta.license : (meta.license || {}).type || '?';
  const lf = fs.readdirSync(p.dir).find((f) => /^licen[cs]e(\.(md|txt))?$/i.test(f));
  if (lf) {
    p.text = fs.readFileSync(path.join(p.dir, lf), 'utf8');
  } else if (meta.repository === 'vega/vega' || (meta.repository || {}).url?.includes('vega/vega.git')) {
    p.text = vegaLicence;
    p.from = 'no LICENSE file in the npm package; the vega repository\'s LICENSE (LICENSE.vega) applies';
  } else {
    die(`${p.name}@${p.version} ships no LICENSE file and is not part of the vega repository`);
  }
  p.text = p.text.replace(/\r\n/g, '\n');
  const lines = p.text.split('\n');
  p.copyright = lines.filter((l) => copyrightLine.test(l)).map((l) => l.trim());
  p.body = lines.filter((l) => !copyrightLine.test(l)).join('\n').replace(/^\s*\n/, '').trimEnd() + '\n';
  if (p.copyright.length === 0) p.copyright = ['(no copyright line in the licence file)'];
}
for (const [bundle, local] of [['vega-lite', 'LICENSE.vega-lite'], ['vega-embed', 'LICENSE.vega-embed']]) {
  const p = [...packages.values()].find((q) => q.name === bundle);
  if (p && p.text.trimEnd() !== fs.readFileSync(path.join(assets, local), 'utf8').replace(/\r\n/g, '\n').trimEnd())
    console.error(`report_licences: warning: ${local} differs from the LICENSE of ${bundle}@${p.version}`);
}

const list = [...packages.values()].sort((a, b) => a.name.localeCompare(b.name) || a.version.localeCompare(b.version, undefined, { numeric: true }));
const groups = new Map();  // licence body -> packages
for (const p of list) {
  if (!groups.has(p.body)) groups.set(p.body, []);
  groups.get(p.body).push(p);
}
const pad = (s, n) => s + ' '.repeat(Math.max(1, n - s.length));
const rule = '='.repeat(100);
let o = '';
o += 'Third-party notices for the HTML report of sfx\n' + rule + '\n\n';
o += 'Every report.html written by sfx inlines three published JavaScript bundles (framework/report-assets/):\n';
o += bundleSpecs.map((s) => '  ' + pad(s.slice(0, s.lastIndexOf('@')) + '.min.js', 20) + s).join('\n') + '\n';
o += 'They contain the packages below (as named by each bundle\'s source map). Each package\'s licence\n';
o += 'text follows, grouped where the texts are identical apart from their copyright lines; every\n';
o += 'package\'s own copyright lines are listed with its group.\n\n';
o += 'A version marked * could not be checked file by file: the bundle holds the vega monorepo\'s own\n';
o += 'build of that package, which differs from the published one; it is the newest version released\n';
o += 'before the bundle in the range its dependents pin. Every other version holds exactly the bundled files.\n\n';
o += 'Generated by scripts/report_licences.sh from the npm registry; do not edit by hand.\n\n';
o += pad('package', 30) + pad('version', 10) + pad('licence', 14) + pad('in', 20) + 'copyright\n';
o += pad('-'.repeat(29), 30) + pad('-'.repeat(9), 10) + pad('-'.repeat(13), 14) + pad('-'.repeat(19), 20) + '-'.repeat(9) + '\n';
for (const p of list)
  o += pad(p.name, 30) + pad(p.version + (p.same ? '' : '*'), 10) + pad(p.licence, 14) + pad([...p.bundles].join(','), 20) + p.copyright.join('; ') + '\n';
let n = 0;
for (const [body, members] of groups) {
  ++n;
  const licences = [...new Set(members.map((p) => p.licence))].join(', ');
  o += `\n${rule}\n[${n}] ${licences}: ${members.map((p) => p.name + ' ' + p.version).join(', ')}\n${rule}\n\n`;
  for (const p of members) {
    o += `${p.name} ${p.version}:\n` + p.copyright.map((c) => '  ' + c + '\n').join('');
    if (p.from) o += `  (${p.from})\n`;
  }
  o += '\n' + body;
}
o += `\n${rule}\nLicence and copyright notices in the bundled source files (code adapted from elsewhere), verbatim\n${rule}\n`;
for (const [text, where] of inSourceNotices) o += `\nIn ${[...where].join(', ')}:\n${text}\n`;
fs.writeFileSync(outFile, o);
console.error(`report_licences: wrote ${outFile}: ${list.length} packages, ${groups.size} licence texts, ${inSourceNotices.size} in-source notices`);
EOF
