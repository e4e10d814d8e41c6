/**
 * V8 settings for one command in a fresh process (the CLI's entry and `npm run bench`).
 *
 * A command such as `dynagen derive` runs for a second or less, and most of its code runs
 * once per entry of the equations: it finishes before TurboFan's optimized code arrives.
 * With inlining, TurboFan spends seconds of background compilation on the factoring's
 * functions (`node --trace-opt`: 2.2 s of compile jobs for the symbolic PUMA's 0.8 s
 * derive, on this 2-core machine), competing with the work for the second core, and its
 * code comes too late. Without inlining, each job is a few milliseconds and the code
 * arrives while it is still useful: the symbolic PUMA's derivation and printing take
 * ~40% less in-process (0.85 → 0.47 s), its whole process ~15% less (medians of 7,
 * `/usr/bin/time`); simulation, identification and code generation are unchanged within
 * the noise. Flags read when a compile job starts, as this one is, take effect when set
 * at run time (node:v8 setFlagsFromString).
 */
import { setFlagsFromString } from 'node:v8';

export function tuneV8ForOneCommand(): void {
  setFlagsFromString('--no-turbo-inlining');
}
