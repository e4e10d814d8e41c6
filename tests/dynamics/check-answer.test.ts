/**
 * The answer checker (issue 24 part 2): equal answers in many written forms are equal
 * (property tests: dynagen's own printed entries rewritten at random: expanded, with
 * angle sums and double angles written out, sin² as 1 − cos², multiplied by
 * sin² + cos²); answers with one term removed, one sign flipped or a factor of 2 are not,
 * and the message names the term; the 1988 paper's Stanford arm: its correctly printed
 * equations are equal, its misprints (docs/paper-errata.md) are not; input dynagen cannot
 * bring to its canonical form gets a message.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { expanded, toText } from '../../src/cas/display';
import { Poly } from '../../src/cas/poly';
import {
  CheckError,
  checkAnswer,
  entryValue,
  parseEntryName,
} from '../../src/dynamics/check-answer';
import { LagrangeEulerSteps } from '../../src/dynamics/steps';
import { derive, type Derivation } from '../../src/dynamics/derive';
import { buildReport } from '../../src/dynamics/report';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { EXAMPLES_DIR } from '../helpers/paths';
import { rng } from '../helpers/random';
import { randomRobot } from '../helpers/random-robot';

const load = (f: string) =>
  derive(parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8'))), {
    exact: true,
    coordinates: 'joint',
  });

const stanford = load('stanford-1988.json');
const planar = load('planar-2r.json');

/** A random rewrite of a printed expression into an equal one. */
function rewrite(text: string, revolute: readonly number[], r: () => number): string {
  const pick = <T>(xs: readonly T[]): T => xs[Math.floor(r() * xs.length)]!;
  let out = text
    // C12 → cos(q1 + q2) or its expansion; S2 → sin(q2), −sin(−q2)
    .replace(/\b([SC])(\d+)\b/g, (_, f: string, js: string) => {
      const qs = [...js].map((j) => `q${j}`);
      if (qs.length === 2 && r() < 0.5) {
        const [a, b] = qs;
        return f === 'S'
          ? `(sin(${a})*cos(${b}) + cos(${a})*sin(${b}))`
          : `(cos(${a})*cos(${b}) - sin(${a})*sin(${b}))`;
      }
      const arg = qs.join(' + ');
      return pick(
        f === 'S'
          ? [`sin(${arg})`, `(-sin(-(${arg})))`, `cos(${arg} - pi/2)`]
          : [`cos(${arg})`, `cos(-(${arg}))`, `sin(${arg} + pi/2)`],
      );
    });
  // sin²x → 1 − cos²x, cos²x → (1 + cos 2x)/2
  out = out.replace(/sin\((q\d)\)\^2/g, (_, q: string) =>
    r() < 0.5 ? `(1 - cos(${q})^2)` : `((1 - cos(2*${q}))/2)`,
  );
  // times sin² + cos² of a revolute joint, or plus a zero written out
  const j = pick(revolute);
  return pick([
    `(${out})*(sin(q${j})^2 + cos(q${j})^2)`,
    `${out} + sin(q${j})*cos(q${j}) - sin(2*q${j})/2`,
    `(${out})`,
  ]);
}

/** Every entry's name and dynagen's printed text (factored, short trig names). */
function entries(d: Derivation): [string, string][] {
  const rep = buildReport(d);
  const out: [string, string][] = [];
  for (let i = 0; i < d.n; i++) {
    out.push([`tau${i + 1}`, rep.tau[i]!.text], [`G${i + 1}`, rep.G[i]!.text]);
    for (let k = 0; k < d.n; k++) {
      out.push([`D${i + 1}${k + 1}`, rep.D[i]![k]!.text]);
      for (let m = 0; m < d.n; m++)
        out.push([`c${i + 1}${k + 1}${m + 1}`, rep.christoffel[i]![k]![m]!.text]);
    }
  }
  return out;
}

/** dynagen's entry `name` (D12, c123, G1, tau1) as a polynomial. */
const valueOf = (d: Derivation, name: string): Poly =>
  entryValue(d, new LagrangeEulerSteps(d, 400_000), parseEntryName(name, d.n)) as Poly;

const canonical = (p: Poly) => toText(expanded(p), { trig: 'long', fullPrecision: true });

describe('checking an answer', () => {
  const robots: [string, Derivation][] = [
    ['planar 2R', planar],
    ['Stanford 1988', stanford],
    ['SCARA', load('scara.json')],
    [
      'a random 3-joint arm with friction (Fv qd + Fc sign(qd))',
      derive(parseRobotOrThrow(randomRobot(rng(8), { n: 3, friction: true })), {
        exact: true,
        coordinates: 'joint',
      }),
    ],
    [
      'a random 3-joint arm with symbols',
      derive(parseRobotOrThrow(randomRobot(rng(7), { n: 3, symbolic: 0.5 })), {
        exact: true,
        coordinates: 'joint',
      }),
    ],
  ];

  it.each(robots)('%s: every entry, rewritten at random, is equal', (_, d) => {
    const r = rng(21);
    for (const [name, text] of entries(d)) {
      for (let k = 0; k < 2; k++) {
        const answer = rewrite(
          text,
          d.joints.filter((j) => j.type === 'R').map((j) => j.joint),
          r,
        );
        const res = checkAnswer(d, name, answer);
        expect(res.equal, `${name}: ${answer}\n${res.findings.join('\n')}`).toBe(true);
      }
      // expanded, in sin(q1) and cos(q1) only
      const poly = valueOf(d, name);
      expect(checkAnswer(d, name, canonical(poly)).equal).toBe(true);
    }
  });

  it.each(robots)(
    '%s: one term removed, one sign flipped, twice the entry: not equal, and said',
    (_, d) => {
      const r = rng(5);
      for (const [name] of entries(d).filter(() => r() < 0.3)) {
        const poly = valueOf(d, name);
        if (poly.isZero()) continue;
        const terms = [...poly.terms];
        const drop = Math.floor(r() * terms.length);
        const dropped = Poly.fromTerms([terms[drop]!]);
        const without = poly.sub(dropped);
        const missing = checkAnswer(d, name, without.isZero() ? '0' : canonical(without));
        expect(missing.equal).toBe(false);
        expect(missing.findings.join('\n')).toMatch(/misses/);
        expect(missing.difference!.text).toBeTruthy();
        if (terms.length > 1) {
          const flipped = checkAnswer(d, name, canonical(without.sub(dropped)));
          expect(flipped.equal).toBe(false);
          expect(flipped.findings.join('\n')).toMatch(/flipped/);
        }
        const twice = checkAnswer(d, name, `2*(${canonical(poly)})`);
        expect(twice.equal).toBe(false);
        expect(twice.findings.join('\n')).toMatch(/2 times|different coefficient/);
      }
    },
  );

  it('names the missing term in words: "your D11 misses …"', () => {
    const r = checkAnswer(planar, 'D11', 'm1*l1^2 + m2*(l1^2 + l2^2)');
    expect(r.equal).toBe(false);
    expect(r.findings).toEqual(['your D11 misses in the terms: 2*l1*l2*m2*C2']);
    const t = checkAnswer(
      planar,
      'tau2',
      'l2*m2*(l1*C2 + l2)*qdd1 + l2^2*m2*qdd2 + l1*l2*m2*S2*qd1^2',
    );
    expect(t.findings).toEqual(['your tau2 misses the gravity term (no q̇ or q̈): g*l2*m2*C12']);
    const s = checkAnswer(
      planar,
      'tau2',
      'l2*m2*(l1*C2 + l2)*qdd1 + l2^2*m2*qdd2 - l1*l2*m2*S2*qd1^2 + g*l2*m2*C12',
    );
    expect(s.findings).toEqual(['your tau2 has the sign of the qd1^2 term flipped']);
  });

  it("reads Coulomb friction's sign(qd), as dynagen prints it or as sgn", () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'planar-2r.json'), 'utf8'));
    for (const l of doc.links) l.friction = { viscous: 'Fv', coulomb: 0.3 };
    doc.values = { ...doc.values, Fv: 0.1 };
    const d = derive(parseRobotOrThrow(doc), { exact: true, coordinates: 'joint' });
    const tau2 =
      'l2*m2*(l1*C2 + l2)*qdd1 + l2^2*m2*qdd2 + l1*l2*m2*S2*qd1^2 + g*l2*m2*C12 + Fv*qd2';
    expect(checkAnswer(d, 'tau2', `${tau2} + 0.3*sign(qd2)`).equal).toBe(true);
    expect(checkAnswer(d, 'tau2', `${tau2} + 3/10*sgn(qd2)`).equal).toBe(true);
    const r = checkAnswer(d, 'tau2', tau2);
    expect(r.equal).toBe(false);
    expect(r.findings.join('\n')).toMatch(
      /misses the sign\(qd2\) term: 3\/10|misses the sign\(qd2\) term: 0\.3/,
    );
  });

  it('is bounded: an answer whose expansion passes the budget, or a power past 15, is refused at once', () => {
    const puma = load('puma560-symbolic.json');
    const sum = '(S1+C1+S2+C2+S3+C3+S4+C4+S5+C5+S6+C6+a3+d3+m1+m2)';
    for (const answer of [`(${sum}^12)^3`, `((${sum}^12)^12)`])
      expect(() => checkAnswer(puma, 'D11', answer)).toThrow(
        /^your answer expands to more than 100,000 terms/,
      );
    expect(() => checkAnswer(puma, 'D11', 'sin(16*q1)')).toThrow(CheckError);
    expect(() => checkAnswer(puma, 'D11', 'sin(16*q1)')).toThrow(
      /exponent of cos\(q1\) exceeds 15/,
    );
    // within the budget, the answer is still read
    expect(checkAnswer(puma, 'D11', `${sum}^2`).equal).toBe(false);
  });

  it("keeps a 60° twist exact, and takes the panel's decimal form of it to its printed precision", () => {
    const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'planar-3r.json'), 'utf8'));
    doc.links[1].alpha = '1.0471975512';
    const model = parseRobotOrThrow(doc);
    const d = derive(model, { exact: true, coordinates: 'joint' });
    const exactText = buildReport(d).G[0]!.text;
    expect(exactText).toContain('1.0471975512');
    expect(checkAnswer(d, 'G1', exactText).equal).toBe(true);
    // the page's float printing writes cos(60°) as a decimal: the same entry, to its 12 digits
    const floatText = buildReport(derive(model, { coordinates: 'joint' })).G[0]!.text;
    expect(floatText).not.toContain('1.0471975512');
    const r = checkAnswer(d, 'G1', floatText);
    expect(r.equal).toBe(true);
    expect(r.findings[0]).toMatch(/equal to the 12 digits the Equations panel prints/);
    // a decimal answer that is wrong is still wrong, and the note says how the angles are kept
    const wrong = checkAnswer(
      d,
      'G1',
      floatText.replace(/(\d)\*/, (_, x) => `${(Number(x) + 1) % 10}*`),
    );
    expect(wrong.equal).toBe(false);
    expect(wrong.findings.at(-1)).toMatch(/constant angles exact, as .*1\.0471975512/);
  });

  it("takes the Equations panel's decimals of a measured robot (URDF numbers); an exact robot stays exact", () => {
    for (const f of ['ur5.json', 'panda.json']) {
      const model = parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')));
      const d = derive(model, { exact: true, coordinates: 'joint' });
      const shown = buildReport(derive(model, { coordinates: 'joint' }));
      for (const [entry, p] of [
        ['D22', shown.D[1]![1]!],
        ['G2', shown.G[1]!],
        ['c123', shown.christoffel[0]![1]![2]!],
      ] as const) {
        expect(checkAnswer(d, entry, p.text).equal, `${f} ${entry}`).toBe(true);
        // one coefficient off in its fourth digit is another answer
        const off = p.text.replace(/(\d\.\d\d)(\d)/, (_, a, b) => `${a}${(Number(b) + 5) % 10}`);
        expect(checkAnswer(d, entry, off).equal, `${f} ${entry}: ${off.slice(0, 40)}`).toBe(false);
      }
    }
    // the planar arm's numbers are exact (D22 = l2^2*m2): 1/3 is not 0.333333333333
    expect(checkAnswer(planar, 'D22', '1/3*l2^2*m2 + 2/3*l2^2*m2').equal).toBe(true);
    expect(checkAnswer(planar, 'D22', '0.333333333333*l2^2*m2 + 2/3*l2^2*m2').equal).toBe(false);
  });

  it('checks the steps: U, A, T, J, whole or one element', () => {
    expect(
      checkAnswer(
        planar,
        'U21',
        '[[-S12, -C12, 0, -(l1*S1 + l2*S12)], [C12, -S12, 0, l1*C1 + l2*C12], [0, 0, 0, 0]]',
      ).equal,
    ).toBe(true);
    expect(checkAnswer(planar, 'T2[1,4]', 'l1*cos(q1) + l2*cos(q1 + q2)').equal).toBe(true);
    const wrong = checkAnswer(planar, 'U21[1,4]', '-(l1*S1 + l2*C12)');
    expect(wrong.equal).toBe(false);
    expect(wrong.findings.join('\n')).toMatch(/misses in the terms: -l2\*S12/);
    expect(checkAnswer(planar, 'U12', '0').equal).toBe(true); // j > i: zero
    expect(checkAnswer(planar, 'J2[4,4]', 'm2').equal).toBe(true);
  });

  describe("the paper's Stanford arm (table 4)", () => {
    // the paper's Q, dQ, ddQ in dynagen's names
    const paper = (s: string) =>
      s
        .replace(/\bddQ(\d)/g, 'qdd$1')
        .replace(/\bdQ(\d)/g, 'qd$1')
        .replace(/\bQ(\d)/g, 'q$1');

    it('F3 as printed is right, and equal', () => {
      const F3 =
        '-D2*M3*sin(Q2)*ddQ1 + (M3 + Ia3)*ddQ3 - M3*(Q3 + Z3)*sin(Q2)^2*dQ1^2 - M3*(Q3 + Z3)*dQ2^2 + M3*G*cos(Q2)';
      expect(checkAnswer(stanford, 'tau3', paper(F3)).equal).toBe(true);
    });

    it('the corrected D22 and G2 are equal; the printed ones are not, and the message says where', () => {
      expect(
        checkAnswer(stanford, 'D22', paper('IYY2 + IYY3 + Q3*M3*(Q3 + 2*Z3) + Ia2')).equal,
      ).toBe(true);
      const printed = checkAnswer(stanford, 'D22', paper('IYY2 + IYY3 + Q3*M3*(Q3 + Z3) - Ia2'));
      expect(printed.equal).toBe(false);
      expect(printed.findings.join('\n')).toMatch(/sign of Ia2 flipped/);
      expect(printed.findings.join('\n')).toMatch(
        /different coefficient: yours − dynagen's = -M3\*Z3\*q3/,
      );
      expect(checkAnswer(stanford, 'G2', paper('-M3*G*(Q3 + Z3)*sin(Q2)')).equal).toBe(true);
      const g = checkAnswer(stanford, 'G2', paper('M3 - G*(Q3 + Z3)*sin(Q2)'));
      expect(g.equal).toBe(false);
      // the misprint "M3 − G" for "−M3 G": the product is missing, M3 and G (…) are extra
      expect(g.findings.join('\n')).toMatch(/misses in the terms: -G\*M3\*S2\*\(Z3 \+ q3\)/);
      expect(g.findings.join('\n')).toMatch(/has in the terms what dynagen's has not: .*M3/);
    });

    it('the velocity coefficient h211 with sin 2Q2, as the paper writes it (corrected)', () => {
      // the paper's h211 is the coefficient of dQ1² in F2: c_211
      const h = '(IZZ2 + IZZ3 - (IXX2 + IXX3 + Q3*M3*(Q3 + 2*Z3)))*sin(2*Q2)/2';
      expect(checkAnswer(stanford, 'c211', paper(h)).equal).toBe(true);
    });
  });

  it.each([
    ['D11', 'tan(q1)', /unknown function "tan"/],
    ['D11', 'x*l1', /unknown symbol "x".*l1, l2/],
    ['D11', 'l1/(1 + m2)', /division by an expression that is not a number/],
    ['D11', 'q1*l1', /q1 outside sin and cos/],
    ['D11', 'sin(q1*q2)', /sum of joint angles/],
    ['D11', 'sin(q1/2)', /fraction of a joint angle/],
    ['D11', 'l1^q1', /power must be a whole number/],
    ['D11', 'sign(q1)', /sign\(\) takes one joint rate only/],
    ['D11', 'sign(qd3)', /this robot has joints 1 … 2/],
    ['D11', '', /empty/],
    ['X12', '1', /not one dynagen prints/],
    ['D13', '1', /not a joint of this 2-joint robot/],
    ['D1', '1', /takes 2 indices/],
    ['D11[1,1]', '1', /not a matrix/],
    ['U21', 'l1', /4×4 matrix/],
    ['U21', '[[1, 2], [3, 4]]', /4 rows/],
  ])('%s = "%s": a clear message', (entry, answer, message) => {
    expect(() => checkAnswer(planar, entry, answer)).toThrow(CheckError);
    expect(() => checkAnswer(planar, entry, answer)).toThrow(message);
  });
});
