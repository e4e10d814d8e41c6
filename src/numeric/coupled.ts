/**
 * Coupled joints on numbers (issue 33 part 1): the numeric Newton-Euler check and the
 * simulation's options in the independent coordinates y (model/coupling.ts, algorithms/
 * coupled-dynamics.ts on doubles).
 */
import { coupledForces, coupledMatrix, treeCoordinates } from '../algorithms/coupled-dynamics';
import type { Coupling } from '../model/coupling';
import { numberField } from '../spatial/field';
import { newtonEulerDynamics, type DynamicsAtState } from './newton-euler';
import type { NumericRobot } from './numeric-robot';
import { RobotConfigError } from '../robot/types';

/** τ_y = Gᵀ τ (friction included), M_y = Gᵀ M G, G_y, (C ẏ)_y of the tree at q(y). */
export function coupledDynamicsAtState(
  robot: NumericRobot,
  c: Coupling,
  y: readonly number[],
  yd: readonly number[],
  ydd: readonly number[],
): DynamicsAtState {
  const F = numberField;
  // a floating base's 7 and 6 coordinates first, passed through
  const [lq, lv] = robot.floating ? [7, 6] : [0, 0];
  const tree = newtonEulerDynamics(
    robot,
    treeCoordinates(F, c, y, true, lq),
    treeCoordinates(F, c, yd, false, lv),
    treeCoordinates(F, c, ydd, false, lv),
  );
  const m = lv + c.m;
  const M = coupledMatrix(F, c, tree.M.flat(), lv);
  return {
    tau: coupledForces(F, c, tree.tau, lv),
    M: Array.from({ length: m }, (_, i) => M.slice(i * m, (i + 1) * m)),
    G: coupledForces(F, c, tree.G, lv),
    Cqd: coupledForces(F, c, tree.Cqd, lv),
  };
}

/** Gᵀ τ_f(G ẏ): the joints' friction as forces on y, Fv q̇ + Fc sgn q̇ at q̇ = G ẏ. */
export function coupledFrictionTorque(
  robot: NumericRobot,
  c: Coupling,
  yd: readonly number[],
): number[] {
  const lv = robot.floating ? 6 : 0;
  const qd = treeCoordinates(numberField, c, yd, false, lv);
  return coupledForces(
    numberField,
    c,
    [
      ...new Array<number>(lv).fill(0),
      ...robot.links.map((l, i) => l.viscous * qd[lv + i]! + l.coulomb * Math.sign(qd[lv + i]!)),
    ],
    lv,
  );
}

/**
 * The simulation's per-coordinate friction in y: viscous Σ_i G_ij² Fv_i and Coulomb
 * Σ_i |G_ij| Fc_i, exact where each joint moves with one coordinate (a mimic: k (Fv k ẏ + Fc
 * sgn(k ẏ)) = k² Fv ẏ + |k| Fc sgn ẏ). A joint with friction that moves with several
 * coordinates has no such diagonal form: refused, naming it.
 */
export function coupledFrictionOptions(
  c: Coupling,
  /** per velocity coordinate: a floating base's six (none) first, then the joints */
  perCoordinate: readonly number[],
  perCoordinateCoulomb: readonly number[],
): { friction: number[]; coulomb: number[] } {
  const lead = perCoordinate.length - c.n;
  const viscous = perCoordinate.slice(lead);
  const coulomb = perCoordinateCoulomb.slice(lead);
  const friction = new Array<number>(c.m).fill(0);
  const dry = new Array<number>(c.m).fill(0);
  const zeros = new Array<number>(lead).fill(0);
  c.G.forEach((row, i) => {
    const moving = row.filter((g) => g !== 0).length;
    if (moving > 1 && (viscous[i] !== 0 || coulomb[i] !== 0))
      throw new RobotConfigError([
        {
          path: `links[${i}].friction`,
          message: `joint ${i + 1} moves with ${moving} coupled coordinates, and the simulation's friction is per coordinate: simulate it without this joint's friction (the generated code has it exactly)`,
        },
      ]);
    row.forEach((g, j) => {
      friction[j] += g * g * viscous[i]!;
      dry[j] += Math.abs(g) * coulomb[i]!;
    });
  });
  return { friction: [...zeros, ...friction], coulomb: [...zeros, ...dry] };
}

/** The tree's state of a coupled robot's (q = G y + q0, …; a floating base's 7 and 6 kept). */
export function treeState(
  robot: NumericRobot,
  c: Coupling,
  s: { q: ArrayLike<number>; qd: ArrayLike<number> },
): { q: number[]; qd: number[] };
export function treeState(
  robot: NumericRobot,
  c: Coupling,
  s: { q: ArrayLike<number>; qd?: ArrayLike<number> },
): { q: number[]; qd?: number[] };
export function treeState(
  robot: NumericRobot,
  c: Coupling,
  s: { q: ArrayLike<number>; qd?: ArrayLike<number> },
): { q: number[]; qd?: number[] } {
  const [lq, lv] = robot.floating ? [7, 6] : [0, 0];
  return {
    q: treeCoordinates(numberField, c, s.q, true, lq),
    ...(s.qd ? { qd: treeCoordinates(numberField, c, s.qd, false, lv) } : {}),
  };
}
