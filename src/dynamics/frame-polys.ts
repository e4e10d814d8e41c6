/**
 * A frame's pose and Jacobian in closed form (issue 31 part 4): frame kinematics
 * (algorithms/frame-kinematics.ts) over canonical polynomials, on the derivation's own
 * transforms T_0i and each joint's unit motion (link-jacobians.ts), so that the entries are
 * in the variables the rest of the closed form uses (S1, C12 on a chain of parallel axes):
 *
 *   ⁰T_F = T_0k ᵏT_F,
 *   J_F column j = [z_j × (p_F − p_j); z_j] (revolute), [z_j; 0] (prismatic), 0 off F's branch
 *
 * (WORLD axes about F's origin: LOCAL_WORLD_ALIGNED, the Jacobian textbooks write).
 */
import { withoutNegligible } from '../cas/negligible';
import { polyField } from '../cas/poly-field';
import type { Poly } from '../cas/poly';
import { frameJacobian, framePose, type TreePoses } from '../algorithms/frame-kinematics';
import { findFrame } from '../robot/frame-names';
import type { Derivation } from './derive';
import { jointUnitMotion } from './link-jacobians';
import { placementPolys } from './robot-polys';
import { column, cross, IDENTITY, matVec, ZERO3, type Transform, type Vec3 } from './vec';
import { branch } from '../algorithms/frame-kinematics';

export interface FrameClosedForm {
  readonly name: string;
  /** the link it is fixed to (0-based; −1 the base) */
  readonly link: number;
  /** ⁰T_F */
  readonly T: Transform;
  /** 6 × n, rows vx vy vz ωx ωy ωz: base axes, about F's origin */
  readonly J: readonly (readonly Poly[])[];
}

const poses = new WeakMap<Derivation, TreePoses<Poly>>();

/** The derivation's tree as frame kinematics needs it (made once per derivation). */
function treePoses(d: Derivation): TreePoses<Poly> {
  let t = poses.get(d);
  if (!t) {
    t = {
      poses: d.T0,
      units: d.robot.links.map((_, i) => [jointUnitMotion(d.robot, i)]),
      translations: d.robot.links.map((l) => l.A.p),
      parents: d.robot.parents,
    };
    poses.set(d, t);
  }
  return t;
}

/** The named frame's ⁰T_F and J_F (a RobotConfigError names a frame that is not there). */
export function frameClosedForm(d: Derivation, name: string): FrameClosedForm {
  const model = d.robot.model;
  const { link, frame } = findFrame(model, name);
  const placement = frame
    ? placementPolys(
        frame.xyz,
        frame.rpy,
        `frames[${model.frames!.indexOf(frame)}]`,
        d.robot.arithmetic,
      )
    : IDENTITY;
  const kin = treePoses(d);
  const on = { link, placement };
  const pose = framePose(polyField, kin, on);
  const clean = (p: Poly) => withoutNegligible(p);
  return {
    name,
    link,
    T: {
      R: pose.R.map((row) => row.map(clean)) as unknown as Transform['R'],
      p: pose.p.map(clean) as unknown as Transform['p'],
    },
    J: frameJacobian(polyField, kin, on, 'local_world_aligned').map((row) => row.map(clean)),
  };
}

/** One joint's column of a frame's Jacobian, as a textbook builds it. */
export interface JacobianColumnStep {
  /** the joint (0-based) */
  readonly joint: number;
  readonly type: 'R' | 'P';
  /** the frame whose z (or axis) it is, 0 the base: the parent's (standard DH), j's own (else) */
  readonly frame: number;
  /** the joint's axis in the base frame: z_{j−1} (standard DH), z_j (modified DH, urdf) */
  readonly z: Vec3;
  /** a point of the axis: the origin of that frame */
  readonly p: Vec3;
  /** [z × (p_F − p); z] (revolute) or [z; 0] (prismatic) */
  readonly column: readonly Poly[];
}

/**
 * The frame's Jacobian column by column from z and p (the Steps panel's; the same as J of
 * frameClosedForm, tests/dynamics/frame-closed-form.test.ts): only the joints that move the
 * frame (its link and their ancestors), each column
 *   revolute  [z_j × (p_F − p_j); z_j],   prismatic  [z_j; 0].
 */
export function jacobianColumnSteps(
  d: Derivation,
  f: FrameClosedForm,
): { readonly pF: Vec3; readonly columns: readonly JacobianColumnStep[] } {
  const pF = f.T.p;
  const robot = d.robot;
  const standard = robot.model.convention === 'standard';
  const on = f.link < 0 ? new Set<number>() : branch(robot.parents, f.link);
  const columns = [...on]
    .sort((a, b) => a - b)
    .map((j): JacobianColumnStep => {
      const parent = robot.parents[j]!;
      const frame = standard ? (parent < 0 ? IDENTITY : d.T0[parent]!) : d.T0[j]!;
      const z = standard ? column(frame.R, 2) : matVec(frame.R, robot.links[j]!.axis);
      const p = frame.p;
      const type = robot.links[j]!.joint.type;
      const clean = (x: Poly) => withoutNegligible(x);
      const lever = cross(z, [pF[0].sub(p[0]), pF[1].sub(p[1]), pF[2].sub(p[2])]);
      const col = type === 'R' ? [...lever, ...z] : [...z, ...ZERO3];
      return {
        joint: j,
        type,
        frame: standard ? parent + 1 : j + 1,
        z: z.map(clean) as unknown as Vec3,
        p: p.map(clean) as unknown as Vec3,
        column: col.map(clean),
      };
    });
  return { pF, columns };
}
