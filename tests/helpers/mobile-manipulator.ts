import { rng } from './random';

/**
 * A URDF of a dual-arm mobile manipulator with `joints` joints (101 as a dual-arm Tiago with
 * hands): a wheeled base (two wheels and four swivelling casters, continuous), a torso lift
 * (prismatic), a head of two joints with a fixed camera, two arms of seven revolute joints with
 * fixed tool frames, and fingers of four joints on the tools until the count is reached (depth
 * about 15). The habits of real files: π/2 written as 1.5708, meshes, damping on light links,
 * names with underscores. Deterministic in `seed`.
 */
export function mobileManipulatorUrdf(joints: number, seed = 1): string {
  const r = rng(seed);
  const u = (lo: number, hi: number) => lo + (hi - lo) * r();
  const out = ['<?xml version="1.0"?>', '<robot name="dual_arm_mobile">'];
  let count = 0;
  const inertial = () => {
    const a = 0.01 + 0.05 * r();
    const b = 0.01 + 0.05 * r();
    const c = Math.abs(a - b) + 0.005 + 0.01 * r(); // ≤ a + b: a body's
    return `<inertial><origin xyz="${u(-0.05, 0.05).toFixed(4)} ${u(-0.05, 0.05).toFixed(4)} ${u(0, 0.1).toFixed(4)}" rpy="0 0 0"/><mass value="${u(0.05, 3).toFixed(3)}"/><inertia ixx="${a.toFixed(5)}" iyy="${b.toFixed(5)}" izz="${c.toFixed(5)}" ixy="0" ixz="0" iyz="0"/></inertial>`;
  };
  const link = (name: string, body = true) =>
    out.push(
      `  <link name="${name}"><visual><geometry><mesh filename="package://dam/meshes/${name}.stl"/></geometry></visual>${body ? inertial() : ''}</link>`,
    );
  const joint = (parent: string, child: string, type: string, rpy = '0 0 0') => {
    if (type !== 'fixed') count++;
    const limit =
      type === 'fixed' || type === 'continuous'
        ? ''
        : '<limit lower="-2" upper="2" effort="50" velocity="2"/>';
    out.push(
      `  <joint name="${child}_joint" type="${type}"><parent link="${parent}"/><child link="${child}"/><origin xyz="0 ${u(-0.1, 0.1).toFixed(3)} ${u(0.02, 0.2).toFixed(3)}" rpy="${rpy}"/><axis xyz="0 0 1"/>${limit}<dynamics damping="${u(0, 2).toFixed(2)}" friction="0.01"/></joint>`,
    );
  };
  link('base_footprint', false);
  link('base_link');
  joint('base_footprint', 'base_link', 'fixed');
  for (const w of ['wheel_left', 'wheel_right']) {
    link(w);
    joint('base_link', w, 'continuous', '-1.5708 0 0');
  }
  for (let c = 0; c < 4; c++) {
    link(`caster_${c}`);
    joint('base_link', `caster_${c}`, 'continuous');
    link(`caster_wheel_${c}`);
    joint(`caster_${c}`, `caster_wheel_${c}`, 'continuous', '1.5708 0 0');
  }
  link('torso');
  joint('base_link', 'torso', 'prismatic');
  link('head_1');
  joint('torso', 'head_1', 'revolute');
  link('head_2');
  joint('head_1', 'head_2', 'revolute', '1.5708 0 0');
  link('camera', false);
  joint('head_2', 'camera', 'fixed');
  const tools: string[] = [];
  for (const side of ['left', 'right']) {
    let parent = 'torso';
    for (let k = 1; k <= 7; k++) {
      const c = `arm_${side}_${k}`;
      link(c);
      joint(parent, c, 'revolute', ['1.5708 0 0', '-1.5708 0 0', '0 0 0'][Math.floor(3 * r())]);
      parent = c;
    }
    link(`${side}_tool`, false);
    joint(parent, `${side}_tool`, 'fixed');
    tools.push(`${side}_tool`);
  }
  for (let f = 0; count < joints; f++) {
    let parent = tools[f % 2]!;
    for (let k = 0; k < 4 && count < joints; k++) {
      const c = `${parent.split('_')[0]}_finger_${f}_${k}`;
      link(c);
      joint(parent, c, 'revolute', k === 0 ? '0 1.5708 0' : '0 0 0');
      parent = c;
    }
  }
  out.push('</robot>', '');
  return out.join('\n');
}
