/** Process entry point of the command line. */
import { run } from './main';
import { tuneV8ForOneCommand } from './v8-tuning';

tuneV8ForOneCommand();

// `dynagen … | head` closes the pipe early: that ends the output, not in a stack trace
process.stdout.on('error', (e: NodeJS.ErrnoException) => {
  if (e.code === 'EPIPE') process.exit(0);
  throw e;
});

const status = run(process.argv.slice(2), {
  out: (s) => process.stdout.write(s),
  err: (s) => process.stderr.write(s),
});
process.exitCode = status;
