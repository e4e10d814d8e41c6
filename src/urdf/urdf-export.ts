/**
 * dynagen → URDF: a robot's DH chain as a URDF that ROS tools and Pinocchio load. Links
 * `base_link`, `link1` … `linkN` with inertials (mass, COM, tensor about the COM in the
 * link's DH frame), joints `joint1` … with origins, z axes and limits. Numbers come from the
 * robot's `values` (a symbol without one is a RobotConfigError). URDF has no gravity (a
 * comment says it; `dynagen import --gravity` reads it back) and no actuator inertia: that
 * goes in a namespaced extension element, `<dynagen:rotor_inertia value="…"/>` in the
 * joint (as Drake's `drake:` tags do), which other URDF readers ignore and dynagen reads.
 *
 * Modified DH: joint i's frame is frame i at q = 0, reached from frame i−1 by
 * Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i0) Tz(d_i0): URDF origin xyz = (a, −sin α d, cos α d),
 * rpy of Rx(α) Rz(θ). Standard DH: joint i turns about z_{i−1}, so link i's URDF frame is
 * frame i−1 rotated by Rz(θ_i0) and moved by d_i0 along z (the joint frame), and the next
 * joint's origin adds Tx(a_i) Rx(α_i); link i's inertials are moved from frame i into it.
 *
 * A floating base (issue 32): `base_link` is frame 0 and carries the base's body; URDF cannot
 * say that its root floats (a comment does: load it with a free-flyer, as Pinocchio's
 * buildModelFromUrdf(path, JointModelFreeFlyer()) or `dynagen import --floating`).
 */
import { numericRobot, type Mat3n, type NumericRobot, type Vec3n } from '../numeric/numeric-robot';
import type { MimicModel, RobotModel } from '../robot/types';
import { asModified, jointPlacement } from '../model/joint-placement';
import { numberField } from '../spatial/field';
import { matMul, matVec, rotX, rpyOf, sub, transpose } from './mat3';

const f = (x: number) => (Math.abs(x) < 1e-15 ? '0' : String(x));
const v3 = (v: readonly number[]) => v.map(f).join(' ');

function escape(s: string): string {
  return s.replace(/[<>&"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

export function exportUrdf(model: RobotModel): string {
  return exportNumericUrdf(model, numericRobot(model));
}

/** base_link: empty, or a floating base's body (its COM and tensor in frame 0). */
function baseLink(robot: NumericRobot): string[] {
  const b = robot.floating;
  if (!b) return ['  <link name="base_link"/>'];
  const I = b.inertiaCom;
  return [
    // (no double hyphen: an XML comment may not hold one)
    "  <!-- a floating base: the root link is free (load it with a free-flyer root joint: dynagen's import with its floating option, or Pinocchio's JointModelFreeFlyer) -->",
    '  <link name="base_link">',
    '    <inertial>',
    `      <origin xyz="${v3(b.com)}" rpy="0 0 0"/>`,
    `      <mass value="${f(b.mass)}"/>`,
    `      <inertia ixx="${f(I[0][0])}" ixy="${f(I[0][1])}" ixz="${f(I[0][2])}" iyy="${f(I[1][1])}" iyz="${f(I[1][2])}" izz="${f(I[2][2])}"/>`,
    '    </inertial>',
    '  </link>',
  ];
}

/**
 * The robot with these numbers (its geometry; the inertials, actuator inertias and friction
 * may differ from the file's: identified ones) as a URDF; names and limits from `model`.
 */
export function exportNumericUrdf(model: RobotModel, robot: NumericRobot): string {
  const name = model.name || 'robot';
  const limits = model.links.map((l) => l.limits);
  const n = robot.links.length;
  const out = [
    '<?xml version="1.0"?>',
    `<!-- ${escape(name)}: exported by dynagen. Gravity in base_link: [${robot.gravity.map(f).join(', ')}] m/s^2 -->`,
    `<robot name="${escape(name.replace(/[^A-Za-z0-9_]+/g, '_').slice(0, 60) || 'robot')}" xmlns:dynagen="https://dynagen.invalid/urdf">`,
    ...baseLink(robot),
    ...(model.coupling
      ? [
          '  <!-- the robot\'s "coupling" matrix (issue 33) has no URDF form (a <mimic> is one joint following one): each joint is written free -->',
        ]
      : []),
  ];
  // the pose of link i's URDF frame in its DH frame i: (R, p) with x_dh = R x_urdf + p
  const standard = robot.convention === 'standard';
  for (let i = 0; i < n; i++) {
    const l = robot.links[i]!;
    const rev = l.type === 'R';
    // the joint's origin: the one placement at q = 0 (model/joint-placement.ts)
    const parent = robot.parents[i]!;
    const row = l.origin || !standard ? l : asModified(numberField, l, robot.links[parent]);
    const placement = jointPlacement(numberField, row);
    const origin = { xyz: placement.origin(), R: matMul(placement.rotX(), placement.rotZ()) };
    // URDF frame of link i, expressed in its DH frame i (to move the inertials)
    let inDh: { R: Mat3n; p: Vec3n };
    if (l.origin || !standard) {
      // urdf (URDF's own joint) and modified DH: the joint frame is the link's frame
      inDh = {
        R: [
          [1, 0, 0],
          [0, 1, 0],
          [0, 0, 1],
        ],
        p: [0, 0, 0],
      };
    } else {
      // joint frame i: frame i−1 · Rz(θ0) Tz(d0), after the parent link's Tx(a) Rx(α) (asModified);
      // frame i = joint frame · Tx(a_i) Rx(α_i): a point x in the joint frame is
      // Rx(α)ᵀ (x − (a, 0, 0)) in frame i
      const RxT = rotX(-l.alpha);
      inDh = { R: RxT, p: matVec(RxT, [-l.a, 0, 0]) };
    }
    const com = matVec(transpose(inDh.R), sub(l.com, inDh.p));
    const I = matMul(matMul(transpose(inDh.R), l.inertiaCom), inDh.R);
    const [rr, pp, yy] = rpyOf(origin.R);
    const lim = limits[i];
    out.push(
      `  <link name="link${i + 1}">`,
      '    <inertial>',
      `      <origin xyz="${v3(com)}" rpy="0 0 0"/>`,
      `      <mass value="${f(l.mass)}"/>`,
      `      <inertia ixx="${f(I[0][0])}" ixy="${f(I[0][1])}" ixz="${f(I[0][2])}" iyy="${f(I[1][1])}" iyz="${f(I[1][2])}" izz="${f(I[2][2])}"/>`,
      '    </inertial>',
      '  </link>',
      `  <joint name="joint${i + 1}" type="${rev ? (lim ? 'revolute' : 'continuous') : 'prismatic'}">`,
      `    <parent link="${robot.parents[i]! < 0 ? 'base_link' : `link${robot.parents[i]! + 1}`}"/>`,
      `    <child link="link${i + 1}"/>`,
      `    <origin xyz="${v3(origin.xyz)}" rpy="${v3([rr, pp, yy])}"/>`,
      `    <axis xyz="${l.origin ? v3(l.origin.axis) : '0 0 1'}"/>`,
      // URDF requires limits on revolute and prismatic joints: without the robot's, ±10 m
      ...(lim || !rev
        ? [
            `    <limit lower="${f(lim ? lim[0] : -10)}" upper="${f(lim ? lim[1] : 10)}" effort="0" velocity="0"/>`,
          ]
        : []),
      ...(l.viscous !== 0 || l.coulomb !== 0
        ? [`    <dynamics damping="${f(l.viscous)}" friction="${f(l.coulomb)}"/>`]
        : []),
      ...(l.Ia !== 0 ? [`    <dynagen:rotor_inertia value="${f(l.Ia)}"/>`] : []),
      // a mimic joint (issue 33) as URDF writes it: q = multiplier · q_joint + offset
      ...mimicXml(model.links[i]!.mimic),
      '  </joint>',
    );
  }
  out.push('</robot>', '');
  return out.join('\n');
}

/** <mimic joint multiplier offset> of a mimic joint, or nothing. */
function mimicXml(m: MimicModel | undefined): string[] {
  if (!m) return [];
  return [
    `    <mimic joint="joint${m.joint + 1}" multiplier="${f(m.multiplier)}" offset="${f(m.offset)}"/>`,
  ];
}
