/** The lines of chunked text, as the command line and the page's worker read logs. */
import { describe, expect, it } from 'vitest';
import { LineSplitter, MAX_LINE } from '../../src/identification/line-splitter';
import { LogError } from '../../src/identification/log-stream';

const split = (chunks: string[]) => {
  const out: [string, number][] = [];
  const s = new LineSplitter((t, n) => out.push([t, n]));
  for (const c of chunks) s.push(c);
  s.end();
  return out;
};

describe('LineSplitter', () => {
  it('joins lines cut across chunks and numbers them from 1', () => {
    expect(split(['t,q1\n0,', '1\n0.1,2', '\n'])).toEqual([
      ['t,q1', 1],
      ['0,1', 2],
      ['0.1,2', 3],
    ]);
  });

  it('keeps a last line without a newline, and nothing after a final newline', () => {
    expect(split(['a\nb'])).toEqual([
      ['a', 1],
      ['b', 2],
    ]);
    expect(split(['a\n', ''])).toEqual([['a', 1]]);
  });

  it('refuses a line longer than 1 MiB, naming it', () => {
    const s = new LineSplitter(() => {});
    s.push('header\n');
    expect(() => s.push('x'.repeat(MAX_LINE + 1))).toThrow(LogError);
    expect(() => new LineSplitter(() => {}).push(`a\n${'x'.repeat(MAX_LINE + 1)}`)).toThrow(
      'line 2 is longer than 1 MiB',
    );
  });
});
