#!/usr/bin/env node
// Builds the package's compiled library into lib/ (run by `npm run build:lib` and `prepack`):
//   lib/index.js, lib/index.d.ts   the public API (src/index.ts), one ES module and its types
//   lib/cli.js                     the command line (src/cli/entry.ts), run by bin/dynagen.mjs
// Both are bundled by esbuild with their dependencies (mathjs' parser, fflate), so the package
// installs with no dependencies and the command starts without resolving hundreds of modules
// (mathjs imported whole takes ~0.7 s; its tree-shaken parser a few milliseconds).
import { build } from 'esbuild';
import { existsSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { generateDtsBundle } from 'dts-bundle-generator';
import { bundleOptions, nodeBundleOptions } from './bundle-options.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const lib = join(root, 'lib');
rmSync(lib, { recursive: true, force: true });

const api = await build({
  ...bundleOptions,
  metafile: true,
  entryPoints: { index: join(root, 'src/index.ts') },
  outdir: lib,
});
const cli = await build({
  metafile: true,
  ...nodeBundleOptions,
  entryPoints: { cli: join(root, 'src/cli/entry.ts') },
  outdir: lib,
});

const [dts] = generateDtsBundle(
  [
    {
      filePath: join(root, 'src/index.ts'),
      output: { noBanner: true, exportReferencedTypes: false },
    },
  ],
  { preferredConfigPath: join(root, 'tsconfig.lib.json') },
);
writeFileSync(join(lib, 'index.d.ts'), dts);

// The licenses of the bundled packages (mathjs is Apache-2.0: its notice travels with it).
const bundled = new Set();
for (const { metafile } of [api, cli]) {
  for (const input of Object.keys(metafile.inputs)) {
    const m = /node_modules\/((?:@[^/]+\/)?[^/]+)\//.exec(input);
    if (m) bundled.add(m[1]);
  }
}
const notices = [...bundled].sort().map((name) => {
  const dir = join(root, 'node_modules', name);
  const { version, license } = JSON.parse(readFileSync(join(dir, 'package.json'), 'utf8'));
  const file = readdirSync(dir).find((f) => /^(licen[cs]e|copying)/i.test(f));
  const text = file && existsSync(join(dir, file)) ? readFileSync(join(dir, file), 'utf8') : '';
  return `## ${name} ${version} (${license})\n\n${text.trim()}\n`;
});
writeFileSync(
  join(lib, 'THIRD-PARTY-LICENSES.md'),
  `# Packages bundled into lib/\n\n${notices.join('\n')}`,
);
