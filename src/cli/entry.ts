/** Process entry point of the command line. */
import { run } from './main';

const status = run(process.argv.slice(2), {
  out: (s) => process.stdout.write(s),
  err: (s) => process.stderr.write(s),
});
process.exitCode = status;
