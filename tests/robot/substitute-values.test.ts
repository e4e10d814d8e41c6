/**
 * The robot with its numbers substituted (what the simulation compiles): every field that
 * holds an expression, a urdf joint's xyz, rpy and axis included, and the same equations.
 */
import { describe, expect, it } from 'vitest';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { substituteValues } from '../../src/robot/substitute-values';
import { relativeError } from '../helpers/compare';

const robot = parseRobotOrThrow({
  convention: 'urdf',
  links: [
    {
      type: 'R',
      xyz: ['0', '0', 'h'],
      rpy: ['0', 'tilt', '0'],
      axis: ['0', '0', '1'],
      mass: 'm1',
      com: ['0.1', '0', '0'],
    },
    {
      type: 'R',
      xyz: ['L', '0', '0'],
      rpy: ['roll', '0', '0'],
      axis: ['0', 'c', 's'],
      mass: '1',
      com: ['0.2', '0', '0'],
    },
  ],
  values: { h: 0.3, tilt: 0.4, L: 0.5, roll: 0.7, c: 0.6, s: 0.8, m1: 2 },
});

describe('substituteValues', () => {
  it("leaves no symbol, a urdf joint's xyz, rpy and axis included", () => {
    const s = substituteValues(robot);
    expect(s.symbols).toEqual([]);
    expect(s.links[1]!.origin!.axis.map((x) => x.expr)).toEqual([
      { k: 'num', text: '0' },
      { k: 'num', text: '0.6' },
      { k: 'num', text: '0.8' },
    ]);
  });
  it('the simulation of a urdf robot with symbols in its joints follows Newton-Euler', () => {
    const model = instantiate(simulationSpec(robot));
    const q = [0.3, -0.8];
    const qd = [0.5, 1.1];
    const ne = newtonEulerDynamics(numericRobot(robot), q, qd, [0, 0]);
    const D = new Float64Array(4);
    const Cqd = new Float64Array(2);
    const G = new Float64Array(2);
    model.evaluate(q, qd, D, Cqd, G);
    expect(relativeError(Array.from(D), ne.M.flat())).toBeLessThan(1e-12);
    expect(relativeError(Array.from(G), ne.G)).toBeLessThan(1e-12);
    expect(relativeError(Array.from(Cqd), ne.Cqd, 1)).toBeLessThan(1e-12);
  });
});
