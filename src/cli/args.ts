/**
 * A small, strict option parser: `--name value` or `--name=value` (a 'values' option may be
 * repeated), positional arguments, and an error naming any unknown option or missing value.
 */
import { DEFAULT_MAX_TERMS } from '../cas/term-budget';
import { CliError } from './errors';

export interface ParsedArgs {
  readonly positional: string[];
  /** each option's value (a repeated option's last) */
  readonly options: Map<string, string>;
  /** every value of a repeatable ('values') option, in order */
  readonly lists: Map<string, string[]>;
}

export function parseArgs(
  argv: readonly string[],
  known: Readonly<Record<string, 'value' | 'values' | 'flag'>>,
): ParsedArgs {
  const positional: string[] = [];
  const options = new Map<string, string>();
  const lists = new Map<string, string[]>();
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i]!;
    if (!a.startsWith('--') || a === '--') {
      positional.push(a);
      continue;
    }
    const eq = a.indexOf('=');
    const name = a.slice(2, eq < 0 ? undefined : eq);
    const kind = known[name];
    if (!kind) throw new CliError(`unknown option --${name}`);
    if (kind === 'flag') {
      if (eq >= 0) throw new CliError(`--${name} takes no value`);
      options.set(name, 'true');
      continue;
    }
    const value = eq >= 0 ? a.slice(eq + 1) : argv[++i];
    if (value === undefined || (eq < 0 && value.startsWith('--')))
      throw new CliError(`--${name} needs a value`);
    options.set(name, value);
    if (kind === 'values') lists.set(name, [...(lists.get(name) ?? []), value]);
  }
  return { positional, options, lists };
}

export function choice<T extends string>(
  name: string,
  value: string | undefined,
  allowed: readonly T[],
  fallback: T,
): T {
  if (value === undefined) return fallback;
  if (!(allowed as readonly string[]).includes(value)) {
    throw new CliError(`--${name} must be one of ${allowed.join(', ')}, not "${value}"`);
  }
  return value as T;
}

/** --max-terms N: the closed form's term budget (cas/term-budget.ts). */
export function maxTermsOption(value: string | undefined): number {
  if (value === undefined) return DEFAULT_MAX_TERMS;
  const n = Number(value);
  if (!Number.isInteger(n) || n < 1 || n > 1e9)
    throw new CliError(
      `--max-terms must be a whole number from 1 to 1,000,000,000, not "${value}"`,
    );
  return n;
}

/** `--frames F1,F2`: the names, or undefined without the option. */
export function frameList(value: string | undefined): string[] | undefined {
  if (value === undefined) return undefined;
  const names = value
    .split(',')
    .map((x) => x.trim())
    .filter((x) => x);
  if (names.length === 0)
    throw new CliError('--frames needs the names of frames, such as tool,link3');
  return names;
}
