import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import {
  ExpressionError,
  mathjsExpression,
  parseExpression,
  simpleExpression,
} from '../../src/robot/mathjs-adapter';
import { EXAMPLES_DIR } from '../helpers/paths';

/** What mathjs makes of text: the tree, or the error's message. */
function viaMathjs(text: string): unknown {
  try {
    return mathjsExpression(text);
  } catch (e) {
    if (e instanceof ExpressionError) return { error: e.message };
    throw e;
  }
}

function stringsOf(x: unknown, out: Set<string>): Set<string> {
  if (typeof x === 'string') out.add(x);
  else if (Array.isArray(x)) x.forEach((y) => stringsOf(y, out));
  else if (x && typeof x === 'object') Object.values(x).forEach((y) => stringsOf(y, out));
  return out;
}

describe('the direct path for simple expressions', () => {
  const crafted = [
    '0',
    '-0',
    '0.4318',
    '.5',
    '1.',
    '1e-3',
    '2.5E+4',
    '1e400',
    '007',
    '1_0',
    '0x1F',
    'a2',
    'Ixx_3',
    '-pi/2',
    'pi/2',
    ' - pi / 2 ',
    '2*pi',
    '-2*pi',
    'm3*g',
    'a/b',
    '-a*b',
    'pi',
    'e',
    'i',
    'true',
    'NaN',
    'Infinity',
    'mod',
    'q1',
    't',
    'qd2',
    '2pi',
    '2 pi',
    'a*b*c',
    'a/-b',
    '--a',
    '-(a)',
    'a**b',
    'a/',
    '*a',
    '-',
    'a^2',
    '-a^2',
    'x.y',
    'ä',
    'sqrt(2)/2',
    '1/3',
    '-1/3',
    '3*-1',
    '+a',
    'a+b',
    'a*2e-3',
  ];
  it('gives the tree mathjs gives, or leaves the text to mathjs', () => {
    let direct = 0;
    for (const text of crafted) {
      const simple = simpleExpression(text);
      if (simple === undefined) continue;
      direct++;
      expect(simple, text).toEqual(viaMathjs(text));
    }
    expect(direct).toBeGreaterThan(20);
  });

  it('reads every expression of every example as mathjs does', () => {
    let count = 0;
    for (const f of readdirSync(EXAMPLES_DIR).filter((x) => x.endsWith('.json'))) {
      const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')) as { links: unknown };
      for (const text of stringsOf(doc.links, new Set())) {
        if (text === 'R' || text === 'P' || text.trim() === '') continue;
        count++;
        expect(parseExpression(text), `${f}: ${text}`).toEqual(mathjsExpression(text));
      }
    }
    expect(count).toBeGreaterThan(50);
  });
});
