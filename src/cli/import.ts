/**
 * dynagen import ROBOT.urdf [--tip LINK] [--base LINK] [--gravity gx,gy,gz]
 *     [--convention modified|urdf] [--floating] [--no-mimic] [--no-snap] [--no-source]
 *
 * Prints the serial chain of a URDF (with --tip, or when it has one), or else its whole
 * tree, as a dynagen robot (urdf/urdf-import.ts) on standard output; what it merged, locked or read as quarter turns and zeros (snap.ts;
 * `--no-snap` keeps the file's numbers) goes to standard error as notes. The document keeps the
 * file as its `source` (so that `identify --write-urdf` and `export` write the user's own file
 * back with the identified bodies), unless `--no-source`. `--floating` frees the root link
 * (issue 32): a free-flyer as Pinocchio's JointModelFreeFlyer, the whole tree in the urdf
 * convention. A `<mimic>` joint follows its joint (issue 33) unless `--no-mimic`.
 */
import type { Vec3n } from '../numeric/numeric-robot';
import { importUrdf, withSource } from '../urdf/urdf-import';
import { MAX_URDF_BYTES, UrdfError } from '../urdf/urdf-model';
import { choice, parseArgs } from './args';
import { CliError } from './errors';
import { readText } from './io';
import type { Io } from './main';

export function runImport(argv: readonly string[], io: Io): void {
  const { positional, options } = parseArgs(argv, {
    tip: 'value',
    base: 'value',
    gravity: 'value',
    convention: 'value',
    'no-snap': 'flag',
    'no-source': 'flag',
    floating: 'flag',
    'no-mimic': 'flag',
  });
  // a chain is written in modified DH unless asked, a whole tree in the urdf convention
  const convention = options.has('convention')
    ? choice('convention', options.get('convention'), ['modified', 'urdf'] as const, 'modified')
    : undefined;
  if (positional.length !== 1) throw new CliError('import takes one URDF file');
  const path = positional[0]!;
  let gravity: Vec3n | undefined;
  const g = options.get('gravity');
  if (g !== undefined) {
    const xs = g.split(',').map((x) => Number(x.trim()));
    if (xs.length !== 3 || xs.some((x) => !Number.isFinite(x)))
      throw new CliError(
        `--gravity needs three comma-separated numbers (m/s², root frame), not "${g}"`,
      );
    gravity = xs as unknown as Vec3n;
  }
  const text = readText(path, MAX_URDF_BYTES);
  let result;
  const importOptions = {
    ...(options.has('tip') ? { tip: options.get('tip')! } : {}),
    ...(options.has('base') ? { base: options.get('base')! } : {}),
    ...(gravity ? { gravity } : {}),
    ...(convention ? { convention } : {}),
    ...(options.has('floating') ? { floating: true } : {}),
    ...(options.has('no-mimic') ? { mimic: false } : {}),
    snap: !options.has('no-snap'),
  };
  try {
    result = importUrdf(text, importOptions);
  } catch (e) {
    if (e instanceof UrdfError) throw new CliError(`${path}: ${e.message}`);
    throw e;
  }
  for (const note of result.notes) io.err(`dynagen: note: ${note}\n`);
  const doc = options.has('no-source') ? result.doc : withSource(result.doc, text, importOptions);
  io.out(JSON.stringify(doc, null, 2) + '\n');
}
