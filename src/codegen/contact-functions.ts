/**
 * Generated code for contacts with the ground (issue 33 part 3): numeric/contact-dynamics.ts's
 * rows and forward dynamics on DAG nodes, every contact's frame Jacobian rows stacked (3 for a
 * point, 6 for a flat foot; base axes, about the frame's origin):
 *
 *   contact_jacobian(q, p) → Jc (r × nv)
 *   contact_drift(q, qd, p) → gamma (r)                 J̇_c q̇, the frames' classical drift
 *   contact_fd(q, qd, tau, p) → qdd (nv), lambda (r)    [M Jcᵀ; Jc 0] [qdd; −λ] = [τ − C q̇ − G − F; −γ]
 *
 * λ the ground's wrench on each frame at its origin, world axes; q, q̇, τ a floating base's
 * too (7 + n, 6 + n). Where J_c M⁻¹ J_cᵀ is singular (contacts that hold more than the robot
 * can move) contact_fd refuses as lambda_F does. No Baumgarte terms: the contacts' anchors
 * are the caller's (the simulation's are in numeric/contact-model.ts).
 */
import {
  frameDrift,
  frameJacobian,
  motionsWithoutAcceleration,
  treeKinematics,
} from '../algorithms/frame-kinematics';
import { newtonEulerLinks } from '../algorithms/newton-euler';
import { coordinatesOf } from '../model/coordinates';
import type { RobotModel } from '../robot/types';
import { rebuild, type Dag, type Node } from './dag';
import {
  constrainedNodes,
  frameNodes,
  type ExtraOutput,
  type ExtraUnit,
  type JointDynamics,
} from './frame-functions';
import type { RobotNodes } from './robot-nodes';

export const CONTACT_FUNCTION_NAMES = ['contact_jacobian', 'contact_drift', 'contact_fd'] as const;
export type ContactFunctionName = (typeof CONTACT_FUNCTION_NAMES)[number];

export function contactUnits(
  dag: Dag,
  robot: RobotNodes,
  model: RobotModel,
  which: readonly ContactFunctionName[],
  dyn: JointDynamics | undefined,
): ExtraUnit[] {
  const links = newtonEulerLinks(dag, robot);
  const { nv: n, nq } = coordinatesOf(links);
  const vec = (a: 'q' | 'qd' | 'tau') =>
    Array.from({ length: a === 'q' ? nq : n }, (_, i) => dag.input(a, i));
  const q = vec('q');
  const qd = vec('qd');
  const kin = treeKinematics(dag, links, q);
  const contacts = (model.contacts ?? []).map((c) => ({
    rows: c.type === '3D' ? 3 : 6,
    frame: frameNodes(dag, robot, model, c.frame, `contact "${c.name}"`),
  }));
  const J = contacts.flatMap((c) =>
    frameJacobian(dag, kin, c.frame, 'local_world_aligned').slice(0, c.rows),
  );
  const r = J.length;
  const sizes: Record<string, number> = nq !== n ? { q: nq } : {};
  const out = (name: string, roots: readonly Node[], rows: number, cols = 1): ExtraOutput => ({
    name,
    roots,
    rows,
    cols,
    matrix: cols > 1,
  });
  const names = (model.contacts ?? []).map((c) => `"${c.name}"`).join(', ');
  const drift = () => {
    const m = motionsWithoutAcceleration(dag, kin, qd);
    return contacts.flatMap((c) => frameDrift(dag, kin, m, c.frame).slice(0, c.rows));
  };
  const units: ExtraUnit[] = [];
  if (which.includes('contact_jacobian'))
    units.push({
      fn: 'contact_jacobian',
      name: 'contact_jacobian',
      args: ['q', 'p'],
      sizes,
      outs: [out('Jc', J.flat(), r, n)],
      doc: `the contacts' Jacobian (${r} x nv): the frames ${names} rows [v] or [v; w], base axes about each origin`,
    });
  if (which.includes('contact_drift'))
    units.push({
      fn: 'contact_drift',
      name: 'contact_drift',
      args: ['q', 'qd', 'p'],
      sizes,
      outs: [out('gamma', drift(), r)],
      doc: "the contacts' drift Jcdot qd: the frames' classical acceleration at qdd = 0, base axes",
    });
  if (which.includes('contact_fd')) {
    if (!dyn) throw new RangeError('contact_fd needs tau and M');
    const { tau, M } = dyn;
    const bias = rebuild(dag, tau, (x) => (x.array === 'qdd' ? dag.zero : x));
    const { qdd, lambda, pivots } = constrainedNodes(
      dag,
      M,
      bias,
      vec('tau'),
      J,
      drift().map((g) => dag.neg(g)),
    );
    units.push({
      fn: 'contact_fd',
      name: 'contact_fd',
      args: ['q', 'qd', 'tau', 'p'],
      sizes,
      outs: [out('qdd', qdd, n), out('lambda', lambda, r)],
      doc: `forward dynamics held by the contacts ${names}: [M Jc^T; Jc 0] [qdd; -lambda] = [tau - C qd - G - F; -gamma]; lambda: the ground's wrench on each frame at its origin, world axes`,
      check: {
        roots: pivots,
        message: `the contacts ${names} are singular here (smallest LDL^T pivot %g of Jc M^-1 Jc^T): they hold more than the robot can move`,
      },
    });
  }
  return units;
}
