/**
 * A frame's pose and Jacobian as plain data for the page (issue 31 part 6): frame-functions.ts's
 * fk and jacobian of the robot with its numbers substituted, written as one straight-line
 * JavaScript function `(q, R, pos, J)` (numbers and indices only, like recursionSpec), which
 * numeric/frame-kernel.ts instantiates: the view's frame marker and ellipsoid, the drag's
 * inverse kinematics and the simulation's wrench (τ_ext = Jᵀ w) all run the generated code.
 */
import { substituteValues } from '../robot/substitute-values';
import type { RobotModel } from '../robot/types';
import type { FrameKernelSpec } from '../numeric/frame-kernel';
import { frameUnits } from './frame-functions';
import { JS_SYNTAX } from './languages';
import { robotNodes } from './robot-nodes';
import { Dag } from './dag';
import { straightLine } from './straight-line';

export function frameSpec(model: RobotModel, frame: string): FrameKernelSpec {
  const numeric = substituteValues(model);
  const dag = new Dag();
  const robot = robotNodes(dag, numeric);
  const [fk, jacobian] = frameUnits(dag, robot, numeric, [frame], ['fk', 'jacobian'], undefined);
  const roots = [...fk!.outs.flatMap((o) => o.roots), ...jacobian!.outs[0]!.roots];
  const code = straightLine(roots, JS_SYNTAX);
  const out = code.results.map((e, k) =>
    k < 9 ? `R[${k}] = ${e};` : k < 12 ? `pos[${k - 9}] = ${e};` : `J[${k - 12}] = ${e};`,
  );
  // a floating base's J has its six columns first, its q seven entries
  const n = jacobian!.outs[0]!.roots.length / 6;
  return {
    n,
    ...(n > robot.links.length
      ? { joints: { v: n - robot.links.length, q: n - robot.links.length + 1 } }
      : {}),
    frame,
    source: `'use strict';\nreturn function (q, R, pos, J) {\n${code.temps.map(([t, e]) => `const ${t} = ${e};`).join('\n')}\n${out.join('\n')}\n};`,
  };
}
