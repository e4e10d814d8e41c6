/**
 * Physically consistent identification (issue 23 part 3): from a noisy log where least
 * squares gives links no body can have, the consistent fit's every pseudo-inertia J is
 * positive definite (checked here by its own Cholesky factorization and by eigenvalues), its
 * torque residual within 5% of least squares'; from a noise-free log it recovers the true
 * parameters' predictions to 1e-6; a robot file with a massless link (the PUMA's first) too.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { baseParameters } from '../../src/identification/base-params';
import { consistentFit, physics, pseudoInertia } from '../../src/identification/consistent-fit';
import { excitationLog } from '../../src/identification/excitation';
import { fitBaseParameters } from '../../src/identification/fit';
import { identificationModel } from '../../src/identification/standard-params';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { URDF_DIR } from '../helpers/paths';

const EX = join(__dirname, '..', '..', 'examples');
const panda = parseRobotOrThrow(
  importUrdf(readFileSync(join(URDF_DIR, 'panda.urdf'), 'utf8'), { tip: 'panda_hand' }).doc,
);
const puma = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')));

/** J positive definite: its Cholesky factorization goes through with positive pivots. */
function positiveDefinite(J: readonly number[]): boolean {
  const L = new Array<number>(16).fill(0);
  for (let j = 0; j < 4; j++) {
    let d = J[j * 4 + j]!;
    for (let k = 0; k < j; k++) d -= L[j * 4 + k]! ** 2;
    if (!(d > 0)) return false;
    L[j * 4 + j] = Math.sqrt(d);
    for (let i = j + 1; i < 4; i++) {
      let s = J[i * 4 + j]!;
      for (let k = 0; k < j; k++) s -= L[i * 4 + k]! * L[j * 4 + k]!;
      L[i * 4 + j] = s / L[j * 4 + j]!;
    }
  }
  return true;
}

function fitOf(model: RobotModel, noise: number) {
  const b = baseParameters(identificationModel(model));
  const log = excitationLog(numericRobot(model), { samples: 600, dt: 0.02, noise, seed: 2 });
  const fit = fitBaseParameters(b, log);
  const per = b.idm.params.length / model.links.length;
  const bodies = (pi: readonly number[]) =>
    model.links.map((_, j) => pi.slice(j * per, j * per + 10));
  return { b, log, fit, c: consistentFit(b, fit), bodies };
}

describe('the consistent fit', () => {
  it.each([
    ['the Panda', panda],
    ['the PUMA 560 (its first link massless in the file)', puma],
  ])(
    'of %s from a noisy log: every J positive definite where least squares fails, the residual within 5%',
    (_, model) => {
      const { c, bodies } = fitOf(model, 0.3);
      // the log is one where least squares gives impossible links
      expect(c.leastSquares.links.some((l) => !l.consistent)).toBe(true);
      expect(bodies(c.leastSquares.standard).some((p) => !positiveDefinite(pseudoInertia(p)))).toBe(
        true,
      );
      for (const p of bodies(c.consistent.standard)) {
        expect(positiveDefinite(pseudoInertia(p))).toBe(true);
        expect(physics(p).pseudoInertia[0]).toBeGreaterThan(0);
        expect(physics(p).mass).toBeGreaterThan(0);
        // the triangle inequality of the principal moments
        const [a, bb, cc] = physics(p).principal;
        expect(a + bb).toBeGreaterThanOrEqual(cc * (1 - 1e-9));
      }
      c.consistent.rms.forEach((r, j) =>
        expect(r).toBeLessThanOrEqual(1.05 * c.leastSquares.rms[j]!),
      );
    },
  );

  it('keeps rotor inertia, viscous and Coulomb friction ≥ 0 where least squares makes some negative', () => {
    const b = baseParameters(identificationModel(panda, { friction: true }));
    const log = excitationLog(numericRobot(panda), { samples: 600, dt: 0.02, noise: 0.3, seed: 2 });
    const fit = fitBaseParameters(b, log);
    const c = consistentFit(b, fit);
    const extras = (pi: readonly number[]) =>
      b.idm.params.flatMap((p, k) => (['Ia', 'Fv', 'Fc'].includes(p.key) ? [pi[k]!] : []));
    expect(extras(c.leastSquares.standard).length).toBe(3 * panda.links.length);
    expect(Math.min(...extras(c.leastSquares.standard))).toBeLessThan(0);
    expect(Math.min(...extras(c.consistent.standard))).toBeGreaterThanOrEqual(0);
    // the bound costs little: the residual stays within 5% of least squares'
    c.consistent.rms.forEach((r, j) =>
      expect(r).toBeLessThanOrEqual(1.05 * c.leastSquares.rms[j]!),
    );
  });

  it('from a noise-free log recovers the true parameters’ predictions to 1e-6', () => {
    const { log, c } = fitOf(panda, 0);
    const n = panda.links.length;
    const scale = Array.from({ length: n }, (_, i) =>
      Math.sqrt(log.reduce((s, row) => s + row.tau[i]! ** 2, 0) / log.length),
    );
    c.consistent.rms.forEach((r, i) => expect(r).toBeLessThan(1e-6 * scale[i]!));
    expect(c.consistent.links.every((l) => l.consistent)).toBe(true);
  });
});
