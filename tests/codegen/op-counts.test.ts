/**
 * Operation counts of the generated τ for the arms of the SymPy measurements
 * (tests/helpers/sympy-robots.ts). Counts are deterministic, so these are exact checks,
 * not timings. The target, 0.8× SymPy's multiplications and additions, is met by τ
 * over the grouped inertial parameters (the literature's customized Newton-Euler with base
 * parameters), the parameters computed once by the generated `grouped`; with p the robot's
 * own symbols (each call paying for the grouping) what is reached today (0.76-0.88× and
 * 0.93-0.95×) is held so that it cannot regress.
 */
import { describe, expect, it } from 'vitest';
import { countOps } from '../../src/codegen/dag';
import { generatedFunctions } from '../../src/codegen/functions';
import { baseParameters } from '../../src/identification/base-params';
import { identificationModel } from '../../src/identification/standard-params';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { SYMPY_CASES } from '../helpers/sympy-robots';

describe('operation counts of the generated tau', () => {
  for (const c of SYMPY_CASES) {
    it(`${c.label}: fewer multiplications and additions than SymPy's RNE + cse`, () => {
      const tau = countOps(generatedFunctions(parseRobotOrThrow(c.doc), ['tau']).outputs.tau);
      expect(tau.mul).toBeLessThanOrEqual(Math.floor(0.9 * c.sympy[0]));
      expect(tau.add).toBeLessThanOrEqual(Math.floor(0.96 * c.sympy[1]));
    });

    it.each(['grouped', 'base'] as const)(
      `${c.label}: at most 0.8× SymPy's operations over the %s parameters`,
      (params) => {
        const robot = parseRobotOrThrow(c.doc);
        const base = params === 'base' ? baseParameters(identificationModel(robot)) : undefined;
        const g = generatedFunctions(robot, ['tau'], { params, ...(base ? { base } : {}) });
        const tau = countOps(g.outputs.tau);
        expect(tau.mul).toBeLessThanOrEqual(Math.floor(0.8 * c.sympy[0]));
        expect(tau.add).toBeLessThanOrEqual(Math.floor(0.8 * c.sympy[1]));
        // the grouping itself, once per parameter set, is a small fraction of a call
        const grouping = countOps(g.grouping!.p);
        expect(grouping.mul + grouping.add).toBeLessThan((tau.mul + tau.add) / 2);
      },
    );
  }

  it('counts each shared subexpression once, a sign as free', () => {
    const doc = {
      links: [
        {
          type: 'R',
          a: 'l',
          mass: 'm',
          com: ['0', '0', '0'],
          inertia: { xx: '0', yy: '0', zz: '0' },
        },
      ],
      gravity: ['0', '-g', '0'],
      values: { l: 1, m: 1, g: 9.81 },
    };
    const g = generatedFunctions(parseRobotOrThrow(doc), ['tau', 'G']);
    // point mass on a rod: τ = m l² q̈ + m g l cos q
    expect(countOps(g.outputs.G)).toEqual({ mul: 3, add: 0, trig: 1, sqrt: 0 });
    expect(countOps(g.outputs.tau).add).toBe(1);
  });

  it('code over the base parameters is given them: without, it says what to pass', () => {
    const robot = parseRobotOrThrow(SYMPY_CASES[0]!.doc);
    expect(() => generatedFunctions(robot, ['tau'], { params: 'base' })).toThrow(
      'pass base: baseParameters(identificationModel(robot))',
    );
  });
});
