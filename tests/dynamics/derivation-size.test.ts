import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derivationSize, derive, type Method } from '../../src/dynamics/derive';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

/** derivationSize counted the long way: τ built, its terms counted. */
function countedSize(d: ReturnType<typeof derive>): number {
  let s = 0;
  for (let i = 0; i < d.n; i++) {
    for (let k = i; k < d.n; k++) s += d.D[i]![k]!.size;
    for (let j = 0; j < d.n; j++) for (let k = j; k < d.n; k++) s += d.christoffel[i]![j]![k]!.size;
    s += d.G[i]!.size + d.tau[i]!.size;
  }
  return s;
}

describe('derivationSize counts τ without building it', () => {
  const robots: [string, unknown, Method][] = [
    [
      'panda.json (friction)',
      JSON.parse(readFileSync(join(EXAMPLES_DIR, 'panda.json'), 'utf8')),
      'energy',
    ],
    [
      'stanford-1988.json',
      JSON.parse(readFileSync(join(EXAMPLES_DIR, 'stanford-1988.json'), 'utf8')),
      'lagrange-euler',
    ],
    ...[1, 2, 3].map((seed): [string, unknown, Method] => [
      `random robot ${seed}`,
      randomRobot(rng(900 + seed), { n: 3, friction: true, symbolic: 0.5 }),
      seed === 2 ? 'lagrange-euler' : 'energy',
    ]),
  ];
  it.each(robots)('%s', (name, doc, method) => {
    const d = derive(parseRobotOrThrow(doc), { method });
    expect(derivationSize(d)).toBe(countedSize(d));
    // friction's terms are counted too
    expect(d.friction.some((f) => !f.isZero())).toBe(!name.startsWith('stanford'));
  });
});
