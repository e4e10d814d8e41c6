#!/usr/bin/env node
// The package's command: runs the compiled command line (lib/cli.js, built by `npm run
// build:lib` and by `prepack`, so every installed package has it). In a source checkout
// that has not been built, it runs the TypeScript sources through tsx instead.
import { existsSync } from 'node:fs';

const compiled = new URL('../lib/cli.js', import.meta.url);
if (existsSync(compiled)) {
  await import(compiled.href);
} else {
  const { register } = await import('tsx/esm/api');
  register();
  await import(new URL('../src/cli/entry.ts', import.meta.url).href);
}
