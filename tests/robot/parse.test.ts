import { describe, expect, it } from 'vitest';
import { parseRobot } from '../../src/robot/parse';
import { derive } from '../../src/dynamics/derive';
import { RobotConfigError } from '../../src/robot/types';
import { parseRobotOrThrow } from '../../src/robot/parse';

const link = { type: 'R', a: 'L1', mass: 'm1' };
const base = { links: [link], values: { L1: 1, m1: 2 } };

function errorsOf(doc: unknown): string[] {
  const r = parseRobot(doc);
  return r.ok ? [] : r.errors.map((e) => `${e.path}: ${e.message}`);
}

describe('parseRobot', () => {
  it('accepts the format with its defaults', () => {
    const r = parseRobot(base);
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    expect(r.robot.convention).toBe('standard');
    expect(r.robot.inertiaFrame).toBe('com');
    expect(r.robot.symbols).toEqual(['L1', 'm1']);
    expect(r.robot.gravity.map((g) => g.source)).toEqual(['0', '0', '-9.81']);
  });

  const bad: [string, unknown, RegExp][] = [
    ['not an object', 42, /^: the robot must be a JSON object/],
    ['zero joints', { links: [] }, /^links: a robot needs at least one joint/],
    ['no links', {}, /^links: required/],
    ['unknown top-level field', { ...base, colour: 'red' }, /^colour: unknown field/],
    ['unknown link field', { links: [{ ...link, mas: 1 }] }, /^links\[0\]\.mas: unknown field/],
    [
      'bad joint type',
      { links: [{ ...link, type: 'X' }] },
      /^links\[0\]\.type: must be "R" or "P"/,
    ],
    ['missing mass', { links: [{ type: 'R' }] }, /^links\[0\]\.mass: required/],
    [
      'wrong type',
      { links: [{ ...link, a: true }] },
      /^links\[0\]\.a: must be a number or an expression string, not a boolean/,
    ],
    ['empty expression', { links: [{ ...link, d: '  ' }] }, /^links\[0\]\.d: empty expression/],
    [
      'unparsable expression',
      { links: [{ ...link, d: '2*(L1' }] },
      /^links\[0\]\.d: cannot parse "2\*\(L1"/,
    ],
    [
      'unknown function',
      { links: [link, { ...link, alpha: 'foo(3)' }] },
      /^links\[1\]\.alpha: unknown function "foo"/,
    ],
    [
      'reserved symbol',
      { links: [{ ...link, d: 'q1 + 1' }] },
      /^links\[0\]\.d: "q1" is reserved for the joint variables/,
    ],
    ['reserved t', { links: [{ ...link, d: '2*t' }] }, /"t" is reserved/],
    [
      'JavaScript',
      { links: [{ ...link, d: 'constructor.constructor("alert(1)")()' }] },
      /^links\[0\]\.d: /,
    ],
    ['assignment', { links: [{ ...link, d: 'x = 3' }] }, /an assignment is not allowed/],
    [
      'bad convention',
      { ...base, convention: 'craig' },
      /^convention: must be "standard", "modified" or "urdf"/,
    ],
    [
      'urdf fields in a DH robot',
      { links: [{ ...link, xyz: [0, 0, 1] }] },
      /^links\[0\]\.xyz: is for "convention": "urdf"/,
    ],
    [
      'DH fields in a urdf robot',
      { convention: 'urdf', links: [{ ...link, alpha: 'pi/2' }] },
      /^links\[0\]\.alpha: is a DH parameter; a "urdf" link gives xyz, rpy and axis/,
    ],
    [
      'a urdf axis that is not a unit vector',
      { convention: 'urdf', links: [{ ...link, axis: [0, 2, 0] }] },
      /^links\[0\]\.axis: must be a unit vector \(its length is 2\)/,
    ],
    [
      'a urdf rpy of two numbers',
      { convention: 'urdf', links: [{ ...link, rpy: [0, 1] }] },
      /^links\[0\]\.rpy: must be an array of 3 expressions/,
    ],
    [
      'bad inertia frame',
      { ...base, inertiaFrame: 'tip' },
      /^inertiaFrame: must be "com" or "origin"/,
    ],
    ['gravity length', { ...base, gravity: [0, 0] }, /^gravity: must be an array of 3 expressions/],
    ['com type', { links: [{ ...link, com: 'x' }] }, /^links\[0\]\.com: must be an array of 3/],
    [
      'inertia key',
      { links: [{ ...link, inertia: { xw: 1 } }] },
      /^links\[0\]\.inertia\.xw: unknown field/,
    ],
    [
      'friction key',
      { links: [{ ...link, friction: { static: 1 } }] },
      /^links\[0\]\.friction\.static: unknown field \(viscous or coulomb\)/,
    ],
    [
      'friction type',
      { links: [{ ...link, friction: 0.1 }] },
      /^links\[0\]\.friction: must be an object/,
    ],
    [
      'friction expression',
      { links: [{ ...link, friction: { coulomb: 'foo(' } }] },
      /^links\[0\]\.friction\.coulomb: /,
    ],
    ['values type', { ...base, values: { m1: 'heavy' } }, /^values\.m1: must be a finite number/],
    ['reserved value', { ...base, values: { qd2: 1 } }, /^values\.qd2: "qd2" is reserved/],
    [
      '__proto__ key',
      JSON.parse('{"links":[{"type":"R","mass":"1"}],"__proto__":{"x":1}}'),
      /^__proto__: unknown field/,
    ],
    ['huge string', { links: [{ ...link, d: 'x'.repeat(10_000) }] }, /longer than 2000 characters/],
    [
      'too many links',
      { links: Array.from({ length: 1000 }, () => link) },
      /^links: at most 512 links are supported, got 1000/,
    ],
  ];
  for (const [what, doc, re] of bad) {
    it(`rejects ${what} with a message naming the field`, () => {
      const errs = errorsOf(doc);
      expect(errs.length).toBeGreaterThan(0);
      expect(
        errs.some((e) => re.test(e)),
        errs.join('\n'),
      ).toBe(true);
    });
  }

  it('reports non-polynomial problems at derivation with the field', () => {
    const m = parseRobotOrThrow({ links: [{ ...link, d: 'L1^0.5' }], values: base.values });
    expect(() => derive(m)).toThrow(RobotConfigError);
    expect(() => derive(m)).toThrow(/links\[0\]\.d: an exponent must be a constant integer/);
    const z = parseRobotOrThrow({ links: [{ ...link, d: '1/0' }] });
    expect(() => derive(z)).toThrow(/links\[0\]\.d: division by zero/);
  });

  it('understands pi, deg and exact quarter turns', () => {
    const m = parseRobotOrThrow({
      links: [
        { ...link, alpha: '-90 deg' },
        { ...link, alpha: '-pi/2' },
        { ...link, alpha: -1.5707963267948966 },
      ],
      values: base.values,
    });
    const d = derive(m);
    // the third row of each A_i is [0, sin α, cos α] = [0, −1, 0] exactly
    for (const i of [0, 1, 2]) {
      expect(d.robot.links[i]!.A.R[2].map((p) => p.constantValue()?.toString())).toEqual([
        '0',
        '-1',
        '0',
      ]);
    }
    const T1 = d.T0[0]!;
    expect(T1.R[2]![1]!.constantValue()?.toString()).toBe('-1'); // sin(−90°) exactly
    expect(T1.R[2]![2]!.isZero()).toBe(true); // cos(−90°) exactly 0
  });
});
