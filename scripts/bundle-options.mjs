// How the package's code is bundled by esbuild (scripts/build-lib.mjs), shared with the
// benchmark, which times the command line bundled the same way (bench/cli-bundle.ts).

/** lib/index.js: one ES module for Node and browsers. */
export const bundleOptions = {
  bundle: true,
  platform: 'neutral',
  format: 'esm',
  target: 'es2022',
  mainFields: ['module', 'main'],
  legalComments: 'eof',
  logLevel: 'warning',
};

/** lib/cli.js: the command line, for Node. */
export const nodeBundleOptions = { ...bundleOptions, platform: 'node', target: 'node20' };
