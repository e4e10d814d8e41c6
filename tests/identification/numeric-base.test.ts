/**
 * Identification of any numeric robot (identification/numeric-dependencies.ts): the base
 * parameters are always a basis — their count equals the numerical rank of the standard
 * regressor stacked over many states, Y_b has full column rank, Y_b β = τ to 1e-9 — for
 * every fixture URDF (snapped and raw) and random numeric robots of 1–7 joints, R/P
 * mixed, generic twists and offsets; a fit of a synthetic log recovers β.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { baseParameters, baseValues } from '../../src/identification/base-params';
import { regressorEvaluator } from '../../src/identification/evaluate';
import { excitationLog } from '../../src/identification/excitation';
import { fitBaseParameters } from '../../src/identification/fit';
import {
  householderQR,
  matrix,
  normalizeColumns,
  rankOf,
} from '../../src/identification/linear-algebra';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel, standardValues } from '../../src/identification/standard-params';
import { newtonEulerDynamics } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { RobotModel } from '../../src/robot/types';
import { importUrdf } from '../../src/urdf/urdf-import';
import { relativeError } from '../helpers/compare';
import { URDF_DIR } from '../helpers/paths';
import { rng, seededStates } from '../helpers/random';

/** The numerical rank of columns `cols` of Y over many random states (unit columns). */
function rankOver(robot: RobotModel, friction: boolean, cols?: readonly number[]): number {
  const idm = identificationModel(robot, { friction });
  const reg = numericRegressor(idm);
  const { n, P } = reg;
  const C = cols ?? Array.from({ length: P }, (_, k) => k);
  const ss = seededStates(n, Math.ceil((4 * P) / n) + 20, 97);
  const W = matrix(ss.length * n, C.length);
  const Y = new Float64Array(n * P);
  ss.forEach((s, k) => {
    reg.evaluate(s.q, s.qd, s.qdd, Y);
    for (let i = 0; i < n; i++)
      for (let c = 0; c < C.length; c++) W.data[(k * n + i) * C.length + c] = Y[i * P + C[c]!]!;
  });
  normalizeColumns(W, 1e-10);
  return rankOf(householderQR(W, true), C.length);
}

function check(robot: RobotModel, friction = false) {
  const idm = identificationModel(robot, { friction });
  const b = baseParameters(idm);
  const rank = rankOver(robot, friction);
  expect(b.base.length, 'count = rank').toBe(rank);
  expect(
    rankOver(
      robot,
      friction,
      b.base.map((x) => x.column),
    ),
    'Y_b full column rank',
  ).toBe(b.base.length);
  const beta = baseValues(b, standardValues(idm)!);
  const ev = regressorEvaluator(b);
  const n = robot.links.length;
  const nr = numericRobot(robot);
  const out = new Float64Array(n * ev.B);
  for (const s of seededStates(n, 4, 5)) {
    ev.evaluate(s, out);
    const tau = Array.from({ length: n }, (_, i) =>
      beta.reduce((acc, x, k) => acc + out[i * ev.B + k]! * x, 0),
    );
    const ne = newtonEulerDynamics(nr, s.q, s.qd, s.qdd).tau;
    expect(relativeError(tau, ne, 1e-9)).toBeLessThan(1e-9);
  }
  return b;
}

const urdf = (f: string, snap = true) =>
  parseRobotOrThrow(
    importUrdf(readFileSync(join(URDF_DIR, f), 'utf8'), {
      snap,
      ...(f === 'panda.urdf' ? { tip: 'panda_hand' } : {}),
    }).doc,
  );

/** A random numeric robot with generic twists and offsets (and lengths), R/P mixed. */
function genericRobot(seed: number, n: number, convention: 'standard' | 'modified') {
  const r = rng(seed);
  const u = (lo: number, hi: number) => lo + (hi - lo) * r();
  const links = Array.from({ length: n }, (_, i) => {
    const P = r() < 0.35;
    const p = [u(0.05, 0.3), u(0.05, 0.3)];
    return {
      type: P ? 'P' : 'R',
      theta: r() < 0.5 ? 0 : Number(u(-3, 3).toFixed(4)),
      d: Number(u(-0.5, 0.5).toFixed(4)),
      a: Number(u(-0.5, 0.5).toFixed(4)),
      alpha: i === 0 && r() < 0.5 ? 0 : Number(u(-3, 3).toFixed(4)),
      mass: Number(u(0.5, 5).toFixed(3)),
      com: [u(-0.2, 0.2), u(-0.2, 0.2), u(-0.2, 0.2)].map((x) => Number(x.toFixed(4))),
      inertia: { xx: p[0], yy: p[1], zz: Math.abs(p[0]! - p[1]!) + 0.02, xy: 0.001 },
      Ia: r() < 0.5 ? 0 : Number(u(0, 0.01).toFixed(4)),
    };
  });
  return parseRobotOrThrow({
    name: `generic ${n}`,
    convention,
    gravity: [0.5, -1, -9.7],
    links,
  });
}

describe('numeric base parameters: always a basis', () => {
  for (const f of ['ur5_robot.urdf', 'panda.urdf', 'xarm7-like.urdf', 'so101-like.urdf'])
    for (const snap of [true, false])
      it(`${f}${snap ? '' : ' --no-snap'}: count = rank, Y_b of full column rank, Y_b β = τ`, () => {
        check(urdf(f, snap));
      });

  for (let k = 0; k < 14; k++) {
    const n = 1 + (k % 7);
    const convention = k % 2 === 0 ? 'modified' : 'standard';
    it(`random generic ${n}-joint robot (${convention} DH, seed ${k})`, () => {
      check(genericRobot(500 + k, n, convention));
    });
  }

  it('a P-R-P-R arm with generic twists: 17 base parameters, not 18', () => {
    const links = ['P', 'R', 'P', 'R'].map((type, i) => ({
      type,
      theta: 0.3 * (i + 1),
      d: 0.1 * i,
      a: 0.2,
      alpha: [0.7, -1.1, 0.4, 1.3][i],
      mass: 1 + i,
      com: [0.05, 0.02 * i, 0.1],
      inertia: { xx: 0.1, yy: 0.12, zz: 0.08 },
    }));
    const robot = parseRobotOrThrow({ name: 'PRPR', convention: 'modified', links });
    const b = check(robot);
    expect(b.base.length).toBe(rankOver(robot, false));
  });

  it('the xArm7-like arm on the numeric route (friction): a synthetic log recovers β', () => {
    const robot = urdf('xarm7-like.urdf');
    const idm = identificationModel(robot, { friction: true });
    const b = baseParameters(idm, { route: 'numeric' });
    expect(b.derivation).toBeUndefined(); // no closed form at all
    expect(b.base.length).toBe(rankOver(robot, true));
    const log = excitationLog(numericRobot(robot), {
      samples: 2000,
      dt: 0.01,
      noise: 0.01,
      seed: 3,
    });
    const fit = fitBaseParameters(b, log);
    const beta = baseValues(b, standardValues(idm)!);
    fit.params.forEach((p, k) =>
      expect(Math.abs(p.value - beta[k]!), p.name).toBeLessThan(5 * p.sd + 1e-9),
    );
    expect(fit.notes).toEqual([]);
  });

  it('the raw xArm7-like arm (--no-snap): a nearly exact dependency is fitted, with its large sd and a note', () => {
    // 1.5708 for π/2 leaves Ia2 and ZZ2R apart by 3.7e-6: the normal equations (the
    // condition squared) could not be solved; the QR of the weighted regressor can
    const robot = parseRobotOrThrow(
      importUrdf(readFileSync(join(URDF_DIR, 'xarm7-like.urdf'), 'utf8'), { snap: false }).doc,
    );
    const idm = identificationModel(robot);
    const b = baseParameters(idm);
    const beta = baseValues(b, standardValues(idm)!);
    const noisy = fitBaseParameters(
      b,
      excitationLog(numericRobot(robot), { samples: 2000, dt: 0.01, noise: 0.01, seed: 4 }),
    );
    expect(noisy.condition).toBeGreaterThan(1e5);
    expect(noisy.notes.join(' ')).toMatch(/condition number is .* hardly excited/);
    noisy.params.forEach((p, k) =>
      expect(Math.abs(p.value - beta[k]!), p.name).toBeLessThan(5 * p.sd + 1e-9),
    );
    // without noise the fit reproduces the log's torques
    const log = excitationLog(numericRobot(robot), { samples: 400, dt: 0.01, noise: 0, seed: 5 });
    const exact = fitBaseParameters(b, log);
    const scale = Math.max(...log.flatMap((s) => s.tau.map(Math.abs)));
    exact.predicted.forEach((t, k) =>
      t.forEach((x, i) => expect(Math.abs(x - log[k]!.tau[i]!)).toBeLessThan(1e-8 * scale)),
    );
  });
});
