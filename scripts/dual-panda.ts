/**
 * Writes tests/fixtures/urdf/dual-panda.urdf: two Franka Panda arms (panda.urdf without its
 * fingers, the hand kept as a fixed link) on one fixed torso, the left arm 0.35 m to +y
 * turned by +30° about the vertical, the right one 0.35 m to −y turned by −30°, both 0.5 m
 * up: a 14-joint tree (upright, so each arm's first joint is vertical as a Panda's is).
 *
 *   npx tsx scripts/dual-panda.ts
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const dir = join(import.meta.dirname, '..', 'tests', 'fixtures', 'urdf');
const panda = readFileSync(join(dir, 'panda.urdf'), 'utf8');
const body = panda.slice(
  panda.indexOf('>', panda.indexOf('<robot')) + 1,
  panda.indexOf('</robot>'),
);
// the arm and hand: every <link>/<joint> element but the fingers'
const elements = [...body.matchAll(/<(link|joint)\b[\s\S]*?<\/\1>/g)]
  .map((m) => m[0])
  .filter((e) => !/finger/.test(e.slice(0, e.indexOf('>'))));
const arm = (side: string) =>
  elements.map((e) => e.replace(/"panda_/g, `"${side}_panda_`)).join('\n    ');
const mount = (side: string, y: number, yaw: string) => `<joint name="${side}_mount" type="fixed">
        <parent link="torso"/>
        <child link="${side}_panda_link0"/>
        <origin xyz="0 ${y} 0.5" rpy="0 0 ${yaw}"/>
    </joint>`;
const urdf = `<?xml version="1.0" ?>
<!-- Written by scripts/dual-panda.ts from panda.urdf (Franka Emika, Apache-2.0): two arms on one torso -->
<robot name="dual_panda">
    <link name="torso">
        <inertial>
            <origin xyz="0 0 0.25" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.6" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="0.2"/>
        </inertial>
    </link>
    ${mount('left', 0.35, '0.5235987755982988')}
    ${mount('right', -0.35, '-0.5235987755982988')}
    ${arm('left')}
    ${arm('right')}
</robot>
`;
writeFileSync(join(dir, 'dual-panda.urdf'), urdf);
console.log(`wrote ${join(dir, 'dual-panda.urdf')}`);
