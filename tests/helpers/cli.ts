/** The command line run in process: its exit status and what it printed. */
import { run } from '../../src/cli/main';

export function cli(...argv: string[]): { status: number; out: string; err: string } {
  let out = '';
  let err = '';
  const status = run(argv, { out: (s) => (out += s), err: (s) => (err += s) });
  return { status, out, err };
}
