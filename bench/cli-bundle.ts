/**
 * The command line bundled as the package bundles it (scripts/bundle-options.mjs, as
 * lib/cli.js is), but as a module that exports `run` instead of running on import: the
 * whole-command rows time the code an installed `dynagen` runs, not the TypeScript
 * sources through tsx (whose separate modules run ~8% slower cold: the symbolic PUMA's
 * derive + print, medians of 7 interleaved runs, 244 ms through tsx, 224 ms bundled).
 */
import { buildSync } from 'esbuild';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { nodeBundleOptions } from '../scripts/bundle-options.mjs';

const root = fileURLToPath(new URL('..', import.meta.url));

/** Bundles src/cli/main.ts into node_modules/.cache and returns the file's path. */
export function bundleCli(): string {
  const outfile = join(root, 'node_modules', '.cache', 'dynagen-bench', 'cli-run.mjs');
  buildSync({ ...nodeBundleOptions, entryPoints: [join(root, 'src/cli/main.ts')], outfile });
  return outfile;
}
