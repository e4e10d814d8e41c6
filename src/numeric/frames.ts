/**
 * A robot's frames in numbers (issue 31): which frame a name means, and at a state (q, q̇)
 * its pose, Jacobian in the three references, drift, operational-space inertia, and the
 * robot's centre of mass (algorithms/frame-kinematics.ts on doubles).
 *
 * A name is one of the robot's `frames` (a URDF's links, a tool), else `link<i>` (link i's
 * own frame), else a link's (joint's) name (robot/frame-names.ts). Operational-space inertia (Khatib 1987):
 *   Λ = (J M⁻¹ Jᵀ)⁻¹  with J the LOCAL Jacobian (6 × 6), and Λ_p with the linear rows of the
 *   LOCAL_WORLD_ALIGNED one (3 × 3); where J M⁻¹ Jᵀ is singular (a 3-joint leg's foot has no
 *   6 × 6 Λ) it is null, with a note naming the frame and the smallest singular value.
 */
import { couplingOf } from '../model/coupling';
import { coupledForces, coupledMatrix } from '../algorithms/coupled-dynamics';
import { treeState } from './coupled';
import {
  centreOfMass,
  frameDrift,
  frameJacobian,
  framePose,
  motionsWithoutAcceleration,
  treeKinematics,
  type FrameOnLink,
} from '../algorithms/frame-kinematics';
import { frameOnLink } from '../model/frame-placement';
import { evaluateExpr, MissingValueError } from '../robot/evaluate-expr';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { numberField } from '../spatial/field';
import { choleskyFactor, choleskySubstitute } from './cholesky';
import { linksOf, massMatrixN } from './newton-euler';
import type { NumericRobot } from './numeric-robot';
import { symmetricEigenvalues } from './symmetric-eigenvalues';
import { positionGram } from './frame-kernel';

/** The frame a name means, in numbers (model/frame-placement.ts). */
export function resolveFrame(model: RobotModel, name: string): FrameOnLink<number> {
  return frameOnLink(numberField, model, name, (path, e) => {
    try {
      return evaluateExpr(e, model.values);
    } catch (err) {
      if (err instanceof MissingValueError)
        throw new RobotConfigError([
          { path, message: `frame "${name}": ${err.message} (give it a value)` },
        ]);
      throw err;
    }
  });
}

export interface FrameAtState {
  /** ⁰T_F, 4 × 4 */
  readonly pose: number[][];
  readonly J: { local: number[][]; world: number[][]; local_world_aligned: number[][] };
  /** [a; ω̇] of the origin at q̈ = 0, base axes (LOCAL_WORLD_ALIGNED) */
  readonly drift: number[];
  readonly Lambda: number[][] | null;
  readonly LambdaPosition: number[][] | null;
  /**
   * Velocity manipulability of the position Jacobian J_p (the LOCAL_WORLD_ALIGNED linear rows):
   * its min(3, n) largest singular values, descending, and Yoshikawa's measure, their product
   * (√det(J_p J_pᵀ), or √det(J_pᵀ J_p) for fewer than 3 joints).
   */
  readonly manipulability: { readonly singularValues: number[]; readonly yoshikawa: number };
}

export interface FramesAtState {
  readonly frames: Record<string, FrameAtState>;
  readonly com: number[];
  readonly Jcom: number[][];
  /** what could not be computed and why (a singular J M⁻¹ Jᵀ) */
  readonly notes: string[];
}

export function framesAtState(
  model: RobotModel,
  robot: NumericRobot,
  names: readonly string[],
  y: ArrayLike<number>,
  yd: ArrayLike<number>,
): FramesAtState {
  const F = numberField;
  const links = linksOf(robot);
  // coupled joints (issue 33): the tree at q(y), each Jacobian's joint columns by G (J_y = J G)
  // and Λ from M_y = Gᵀ M G; the poses and the drift J̇ q̇ are the tree's
  const c = couplingOf(model);
  const lead = robot.floating ? 6 : 0;
  const { q, qd } = c ? treeState(robot, c, { q: y, qd: yd }) : { q: y, qd: yd };
  const columns = (rows: number[][]) => (c ? rows.map((r) => coupledForces(F, c, r, lead)) : rows);
  const kin = treeKinematics(F, links, q);
  const motions = motionsWithoutAcceleration(F, kin, qd);
  const tree = massMatrixN(robot, q);
  const m = lead + (c?.m ?? 0);
  const My = c && coupledMatrix(F, c, tree.flat(), lead);
  const M = My ? Array.from({ length: m }, (_, i) => My.slice(i * m, (i + 1) * m)) : tree;
  const notes: string[] = [];
  const frames: Record<string, FrameAtState> = {};
  for (const name of names) {
    const frame = resolveFrame(model, name);
    const { R, p } = framePose(F, kin, frame);
    const J = {
      local: columns(frameJacobian(F, kin, frame, 'local')),
      world: columns(frameJacobian(F, kin, frame, 'world')),
      local_world_aligned: columns(frameJacobian(F, kin, frame, 'local_world_aligned')),
    };
    const inertia = (rows: number[][], what: string) => {
      const L = operationalInertia(M, rows);
      if ('singularM' in L) {
        notes.push(
          `frame "${name}": M is not positive definite (a massless link without a rotor inertia?), so there is no M⁻¹ and no ${what === '6 × 6' ? 'Lambda' : 'LambdaPosition'}`,
        );
        return null;
      }
      if ('smallest' in L) {
        notes.push(
          `frame "${name}": ${what} J M⁻¹ Jᵀ is singular (smallest singular value ${L.smallest.toPrecision(3)}): the frame cannot move in every direction there, so ${what === '6 × 6' ? 'Lambda' : 'LambdaPosition'} is null`,
        );
        return null;
      }
      return L.Lambda;
    };
    frames[name] = {
      pose: [
        [...R[0], p[0]],
        [...R[1], p[1]],
        [...R[2], p[2]],
        [0, 0, 0, 1],
      ],
      J,
      drift: frameDrift(F, kin, motions, frame),
      Lambda: inertia(J.local, '6 × 6'),
      LambdaPosition: inertia(J.local_world_aligned.slice(0, 3), '3 × 3'),
      manipulability: manipulability(J.local_world_aligned.slice(0, 3)),
    };
  }
  const com = centreOfMass(
    F,
    kin,
    links.map((l) => l.body),
  );
  return { frames, com: [...com.com], Jcom: columns(com.J), notes };
}

/** The singular values of a 3 × n position Jacobian (from J Jᵀ's eigenvalues) and their product. */
export function manipulability(Jp: readonly (readonly number[])[]): {
  singularValues: number[];
  yoshikawa: number;
} {
  const n = Jp[0]!.length;
  const singularValues = symmetricEigenvalues(positionGram(Jp.flat(), n), 3)
    .map((e) => Math.sqrt(Math.max(e, 0)))
    .reverse()
    .slice(0, Math.min(3, n));
  return { singularValues, yoshikawa: singularValues.reduce((a, x) => a * x, 1) };
}

/**
 * Λ = (J M⁻¹ Jᵀ)⁻¹, or the smallest singular value of J M⁻¹ Jᵀ where it is below 10⁻¹⁰ of
 * its largest (symmetric positive semidefinite: its singular values are its eigenvalues).
 */
export function operationalInertia(
  M: readonly (readonly number[])[],
  J: readonly (readonly number[])[],
): { Lambda: number[][] } | { smallest: number } | { singularM: true } {
  const n = M.length;
  const m = J.length;
  const LM = choleskyFactor(M.flat(), n);
  if (!LM) return { singularM: true };
  // X = M⁻¹ Jᵀ, one row of J at a time
  const X = J.map((row) => solve(LM, n, row));
  const A = new Float64Array(m * m);
  for (let a = 0; a < m; a++)
    for (let b = 0; b < m; b++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += J[a]![k]! * X[b]![k]!;
      A[a * m + b] = s;
    }
  const e = symmetricEigenvalues(A, m);
  const top = Math.max(...e.map(Math.abs));
  if (!(e[0]! > 1e-10 * top)) return { smallest: Math.max(e[0]!, 0) };
  const LA = choleskyFactor(A, m)!; // positive definite: its eigenvalues were checked
  const cols = Array.from({ length: m }, (_, k) =>
    solve(
      LA,
      m,
      Array.from({ length: m }, (_, i) => (i === k ? 1 : 0)),
    ),
  );
  return { Lambda: Array.from({ length: m }, (_, r) => cols.map((c) => c[r]!)) };
}

function solve(L: Float64Array, n: number, b: readonly number[]): number[] {
  const x = new Float64Array(n);
  choleskySubstitute(L, n, Float64Array.from(b), x);
  return Array.from(x);
}
