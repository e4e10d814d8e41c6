/**
 * The 1988 paper's example (table 4, the Stanford arm's first three joints), checked term
 * by term against the paper's printed F1, F2, F3 as corrected in docs/paper-errata.md.
 *
 * The coefficients are transcribed in the paper's notation, with sin 2Q2 written as
 * 2 sin Q2 cos Q2 and cos 2Q2 as 1 − 2 sin² Q2 (the same functions), then compared
 * exactly, as canonical polynomials, with the derived D_ik, h_ijk and G_i.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { Poly } from '../../src/cas/poly';
import { Rational } from '../../src/cas/rational';
import { findVar } from '../../src/cas/variables';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { parseExpression } from '../../src/robot/mathjs-adapter';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { toPoly } from '../../src/robot/to-poly';

const model = parseRobotOrThrow(
  JSON.parse(readFileSync(join(__dirname, '../../examples/stanford-1988.json'), 'utf8')),
);

/** The paper's text in its own symbols, mapped onto the derivation's joint variables. */
function paper(d: Derivation, text: string): Poly {
  const p = toPoly(
    parseExpression(
      text
        .replace(/sin\(2\*Q2\)/g, '(2*sin(Q2)*cos(Q2))')
        .replace(/cos\(2\*Q2\)/g, '(1 - 2*sin(Q2)^2)'),
    ),
  );
  let out = p;
  const sub = (name: string, value: Poly) => {
    const v = findVar(name);
    if (v) out = out.substitute(v.index, value);
  };
  sub('sin(Q2)', d.joints[1]!.trig!.sin);
  sub('cos(Q2)', d.joints[1]!.trig!.cos);
  sub('Q3', d.joints[2]!.q!);
  return out;
}

// Corrected F_i: coefficient of ddQk, of dQj dQk (j ≤ k, the paper's h), and gravity.
const F: Record<number, { dd: Record<number, string>; dq: Record<string, string>; g: string }> = {
  1: {
    dd: {
      1: 'IYY1 + IZZ2 + IZZ3 + M2*D2*(D2 + 2*Y2) + M3*(Q3*(Q3 + 2*Z3)*sin(Q2)^2 + D2^2) + (IXX2 + IXX3 - (IZZ2 + IZZ3))*sin(Q2)^2 + Ia1',
      2: '-D2*M3*(Q3 + Z3)*cos(Q2)',
      3: '-D2*M3*sin(Q2)',
    },
    dq: {
      '1,2':
        '2*Q3*M3*Z3*sin(2*Q2) + IXX2*sin(2*Q2) - IZZ2*sin(2*Q2) + IXX3*sin(2*Q2) - IZZ3*sin(2*Q2) + Q3^2*M3*sin(2*Q2)',
      '2,2': 'D2*M3*(Q3 + Z3)*sin(Q2)',
      '1,3': 'Q3*M3 - Q3*M3*cos(2*Q2) + M3*Z3 - M3*Z3*cos(2*Q2)',
      '2,3': '-2*D2*M3*cos(Q2)',
    },
    g: '0',
  },
  2: {
    dd: { 1: '-D2*M3*(Q3 + Z3)*cos(Q2)', 2: 'IYY2 + IYY3 + Q3*M3*(Q3 + 2*Z3) + Ia2' },
    dq: {
      '1,1': '(IZZ2 + IZZ3 - (IXX2 + IXX3 + Q3*M3*(Q3 + 2*Z3)))*sin(2*Q2)/2',
      '2,3': '2*Q3*M3 + 2*M3*Z3',
    },
    g: '-M3*G*(Q3 + Z3)*sin(Q2)',
  },
  3: {
    dd: { 1: '-D2*M3*sin(Q2)', 3: 'M3 + Ia3' },
    dq: { '1,1': '-M3*(Q3 + Z3)*sin(Q2)^2', '2,2': '-M3*(Q3 + Z3)' },
    g: 'M3*G*cos(Q2)',
  },
};

describe('the 1988 paper, table 4 (Stanford arm R-R-P)', () => {
  for (const method of ['energy', 'lagrange-euler'] as const) {
    const d = derive(model, { method });
    for (const i of [1, 2, 3]) {
      it(`F${i} agrees term by term with the corrected paper (${method} route)`, () => {
        const f = F[i]!;
        for (let k = 1; k <= 3; k++) {
          expect(d.D[i - 1]![k - 1]!.equals(paper(d, f.dd[k] ?? '0')), `D${i}${k}`).toBe(true);
        }
        for (let j = 1; j <= 3; j++) {
          for (let k = j; k <= 3; k++) {
            // the paper's coefficient of dQj dQk is c_ijk for j = k and 2 c_ijk for j < k
            const h = d.christoffel[i - 1]![j - 1]![k - 1]!.scale(Rational.of(j === k ? 1n : 2n));
            expect(h.equals(paper(d, f.dq[`${j},${k}`] ?? '0')), `h${i}${j}${k}`).toBe(true);
          }
        }
        expect(d.G[i - 1]!.equals(paper(d, f.g)), `G${i}`).toBe(true);
      });
    }
  }

  it('the misprints are real: the printed D22 differs from the derived one', () => {
    const d = derive(model);
    expect(d.D[1]![1]!.equals(paper(d, 'IYY2 + IYY3 + Q3*M3*(Q3 + Z3) - Ia2'))).toBe(false);
  });
});
