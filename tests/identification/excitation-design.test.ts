/**
 * Designed experiments (issue 23 part 1): for the PUMA 560 and the Panda, the designed
 * trajectory's base regressor is at least 10× better conditioned than the fixed 5-harmonic
 * series', it starts and ends at rest, and it keeps every limit at every sample; the scorer's
 * condition number is the one Jacobi's eigenvalues give; limits per joint are obeyed.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { baseParameters } from '../../src/identification/base-params';
import { fixedTrajectory } from '../../src/identification/excitation';
import { designExcitation, type Design } from '../../src/identification/excitation-design';
import { trajectoryAt, type FourierTrajectory } from '../../src/identification/fourier-trajectory';
import { symmetricCondition } from '../../src/identification/linear-algebra';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel } from '../../src/identification/standard-params';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { URDF_DIR } from '../helpers/paths';

const EX = join(__dirname, '..', '..', 'examples');
const ROBOTS: [string, RobotModel][] = [
  ['PUMA 560', parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')))],
  [
    'Panda (URDF, its joint limits)',
    parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'panda.urdf'), 'utf8'), { tip: 'panda_hand' }).doc,
    ),
  ],
];

/** Every limit at every instant of two periods at dt (and q̇ = q̈ = 0 at 0 and at the period). */
function expectWithinLimits(d: Design, dt: number) {
  const f = d.trajectory;
  const outside: string[] = [];
  for (let t = 0; t <= 2 * f.period + 1e-9; t += dt) {
    const s = trajectoryAt(f, t);
    s.q.forEach((q, i) => {
      if (q < d.limits.q[i]![0] || q > d.limits.q[i]![1]) outside.push(`q${i + 1} at ${t}`);
      if (Math.abs(s.qd[i]!) > d.limits.qd[i]!) outside.push(`qd${i + 1} at ${t}`);
      if (Math.abs(s.qdd[i]!) > d.limits.qdd[i]!) outside.push(`qdd${i + 1} at ${t}`);
    });
  }
  expect(outside).toEqual([]);
  for (const t of [0, f.period]) {
    const s = trajectoryAt(f, t);
    for (const x of [...s.qd, ...s.qdd]) expect(Math.abs(x)).toBeLessThan(1e-9);
  }
}

/** cond(W) over 120 instants of the period, by Jacobi on WᵀW. */
function conditionByJacobi(model: RobotModel, f: FourierTrajectory): number {
  const b = baseParameters(identificationModel(model));
  const reg = numericRegressor(b.idm);
  const B = b.base.length;
  const Y = new Float64Array(reg.n * reg.P);
  const G = new Float64Array(B * B);
  for (let k = 0; k < 120; k++) {
    const s = trajectoryAt(f, (k * f.period) / 120);
    reg.evaluate(s.q, s.qd, s.qdd, Y);
    for (let i = 0; i < reg.n; i++)
      for (let a = 0; a < B; a++)
        for (let c = 0; c < B; c++)
          G[a * B + c] =
            G[a * B + c]! + Y[i * reg.P + b.base[a]!.column]! * Y[i * reg.P + b.base[c]!.column]!;
  }
  return Math.sqrt(symmetricCondition(G, B));
}

describe.each(ROBOTS)('the designed experiment for the %s', (_, model) => {
  const b = baseParameters(identificationModel(model));
  const design = designExcitation(model, b, { dt: 0.01 });
  it('is at least 10× better conditioned than the fixed 5-harmonic series', () => {
    expect(design.fixed.condition / design.condition).toBeGreaterThanOrEqual(10);
    expect(design.logDet).toBeGreaterThan(design.fixed.logDet);
  });
  it('starts and ends at rest and keeps every limit at every sample', () => {
    expectWithinLimits(design, 0.01);
    expectWithinLimits(design, 0.001);
  });
  it('scores by the condition number Jacobi’s eigenvalues give', () => {
    const fixed = fixedTrajectory(model.links.length, 1);
    expect(Math.abs(conditionByJacobi(model, fixed) / design.fixed.condition - 1)).toBeLessThan(
      1e-6,
    );
    expect(
      Math.abs(conditionByJacobi(model, design.trajectory) / design.condition - 1),
    ).toBeLessThan(1e-6);
  });
});

describe('limits', () => {
  it('per joint: each joint keeps its own', () => {
    const model = ROBOTS[0]![1];
    const b = baseParameters(identificationModel(model));
    const qd = [0.5, 0.6, 0.7, 1.5, 1.5, 2];
    const qdd = [1, 1, 1, 3, 3, 4];
    const d = designExcitation(model, b, { qdMax: qd, qddMax: qdd, evaluations: 200 });
    expect(d.limits.qd).toEqual(qd);
    expect(d.limits.qdd).toEqual(qdd);
    expect(d.evaluations).toBe(200);
    expectWithinLimits(d, 0.005);
  });
});
