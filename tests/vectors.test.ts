import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive, METHODS } from '../src/dynamics/derive';
import { evaluateDerivation } from '../src/numeric/evaluate-derivation';
import { newtonEulerDynamics } from '../src/numeric/newton-euler';
import { numericRobot } from '../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../src/robot/parse';
import { relativeError } from './helpers/compare';

import { VECTORS_DIR } from './helpers/paths';

interface Expected {
  tau: number[];
  M: number[][];
  G: number[];
  Cqd: number[];
}

function load(name: string): unknown {
  return JSON.parse(readFileSync(join(VECTORS_DIR, name), 'utf8'));
}

const robots = ['planar2r', 'stanford3', 'puma560'];

describe.each(robots)('reference vectors: %s', (name) => {
  const states = (
    load(`${name}.states.json`) as { states: { q: number[]; qd: number[]; qdd: number[] }[] }
  ).states;
  const expected = (load(`${name}.expected.json`) as { results: Expected[] }).results;

  for (const variant of ['numeric', 'symbolic']) {
    const model = parseRobotOrThrow(load(`${name}.${variant}.json`));
    it(`${variant}: numeric Newton-Euler agrees to 1e-9`, () => {
      const robot = numericRobot(model);
      states.forEach((s, k) => {
        const got = newtonEulerDynamics(robot, s.q, s.qd, s.qdd);
        for (const key of ['tau', 'M', 'G', 'Cqd'] as const) {
          expect(relativeError(got[key], expected[k]![key]), `${key} state ${k}`).toBeLessThan(
            1e-9,
          );
        }
      });
    });
    for (const [method, exact] of METHODS.flatMap(
      (m) =>
        [
          [m, false],
          [m, true],
        ] as const,
    )) {
      if (name === 'puma560' && variant === 'symbolic' && method === 'lagrange-euler') continue; // covered in the slower suite
      const arithmetic = exact ? 'exact' : 'floating-point';
      it(`${variant}: derived equations (${method}, ${arithmetic}) agree to 1e-9`, () => {
        const d = derive(model, { method, exact });
        states.forEach((s, k) => {
          const got = evaluateDerivation(d, s);
          for (const key of ['tau', 'M', 'G', 'Cqd'] as const) {
            expect(relativeError(got[key], expected[k]![key]), `${key} state ${k}`).toBeLessThan(
              1e-9,
            );
          }
        });
      });
    }
  }
});
