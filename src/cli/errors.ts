/** A user-facing command-line failure: one line on standard error, exit status 2. */
export class CliError extends Error {
  override readonly name = 'CliError';
}
