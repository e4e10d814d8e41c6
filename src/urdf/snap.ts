/**
 * Reading a URDF's numbers as their author wrote them (issue 20, part 1).
 *
 * CAD exports and hand-written files write π/2 as `1.5708` (3.7·10⁻⁶ rad off) and π as
 * `3.14159`, and leave rounding noise such as `-5.19179e-17` in angles and offsets. Taken
 * literally, every twist of such an arm is "generic" and its closed form is megabytes of
 * noise. The rules (docs/robot-format.md, "URDF import"):
 *
 * - An angle (an `<origin rpy>` entry) is the multiple k·π/2 nearest to it when it lies
 *   within the rounding of the digits written — |x − kπ/2| ≤ ½·10^(−D) for a plain decimal
 *   with D ≥ 2 decimal places and at least 3 significant digits (`1.5708`, `3.14159`,
 *   `-1.570796327`, `1.57`) — or within ANGLE_NOISE = 10⁻⁶ rad of it, however it is written
 *   (`-9.38083e-08`, `2.77556e-17`, `1.57079632679`).
 * - A length (an `<origin xyz>` entry) is 0 when |x| ≤ LENGTH_NOISE = 10⁻⁹ times the
 *   robot's size (the sum of the lengths of every joint's offset, at least 1 mm):
 *   `2.35221e-33`, `1.65232e-16`. A unit axis's component below 10⁻⁹ is 0.
 *
 * Each change is returned as a reading for the import's notes; `--no-snap` skips all this.
 */
import type { Vec3n } from '../numeric/numeric-robot';
import type { UrdfJoint, UrdfLink, UrdfPose, UrdfRobot } from './urdf-model';

/** An angle this close to a multiple of π/2 is that multiple, whatever digits it has. */
export const ANGLE_NOISE = 1e-6;
/** A length below this fraction of the robot's size is CAD noise. */
export const LENGTH_NOISE = 1e-9;

const QUARTER = Math.PI / 2;

/** `k·π/2` as the documents write it. */
export function quarterTurnText(k: number): string {
  const names: Record<number, string> = { 0: '0', 1: 'pi/2', 2: 'pi', [-1]: '-pi/2', [-2]: '-pi' };
  return names[k] ?? `${k}*pi/2`;
}

/** Half a unit in the last decimal place of a plain decimal literal, or 0 if it has none. */
function halfLastDigit(text: string): number {
  const m = /^[+-]?(\d*)\.(\d+)$/.exec(text.trim());
  if (!m) return 0;
  const decimals = m[2]!.length;
  const significant = (m[1]! + m[2]!).replace(/^0+/, '').length;
  if (decimals < 2 || significant < 3) return 0;
  return 0.5 * 10 ** -decimals;
}

/**
 * The multiple of π/2 that the literal `text` (value x) means, or undefined when it
 * means itself. x = 0 exactly is no reading.
 */
export function quarterTurnOf(text: string, x: number): number | undefined {
  const k = Math.round(x / QUARTER) + 0; // + 0: no −0
  const off = Math.abs(x - k * QUARTER);
  if (off === 0 && k === 0) return undefined;
  // the slack covers the binary representation of both numbers
  const tolerance = Math.max(ANGLE_NOISE, halfLastDigit(text) * (1 + 1e-9));
  return off <= tolerance ? k : undefined;
}

export interface Snapped {
  readonly robot: UrdfRobot;
  /** one line per element changed: `joint "j2" <origin rpy>: -1.5708 → -pi/2` */
  readonly readings: readonly string[];
}

/** The robot's size for the length threshold: Σ |joint offset|, at least 1 mm. */
function sizeOf(robot: UrdfRobot): number {
  let s = 0;
  for (const j of robot.joints) s += Math.hypot(...j.origin.xyz);
  return Math.max(s, 1e-3);
}

export function snapUrdf(robot: UrdfRobot): Snapped {
  const readings: string[] = [];
  const lengthNoise = LENGTH_NOISE * sizeOf(robot);
  const snapPose = (p: UrdfPose, where: string): UrdfPose => {
    const changes: string[] = [];
    const rpy = p.rpy.map((x, i) => {
      const text = p.rpyText?.[i] ?? String(x);
      const k = quarterTurnOf(text, x);
      if (k === undefined || x === k * QUARTER) return x;
      changes.push(`${text} → ${quarterTurnText(k)}`);
      return k * QUARTER;
    }) as unknown as Vec3n;
    if (changes.length > 0) readings.push(`${where} <origin rpy>: ${changes.join(', ')}`);
    const lengths: string[] = [];
    const xyz = p.xyz.map((x, i) => {
      if (x === 0 || Math.abs(x) > lengthNoise) return x;
      lengths.push(`${p.xyzText?.[i] ?? String(x)} → 0`);
      return 0;
    }) as unknown as Vec3n;
    if (lengths.length > 0) readings.push(`${where} <origin xyz>: ${lengths.join(', ')}`);
    return { ...p, xyz, rpy };
  };
  const links = new Map<string, UrdfLink>();
  for (const [name, link] of robot.links) {
    const inertial = link.inertial;
    links.set(
      name,
      inertial
        ? {
            ...link,
            inertial: {
              ...inertial,
              origin: snapPose(inertial.origin, `link "${name}" <inertial>`),
            },
          }
        : link,
    );
  }
  const joints: UrdfJoint[] = robot.joints.map((j) => {
    const where = `joint "${j.name}"`;
    const origin = snapPose(j.origin, where);
    const noisy = j.axis.some((x) => x !== 0 && Math.abs(x) < 1e-9);
    let axis = j.axis;
    if (noisy) {
      const a = j.axis.map((x) => (Math.abs(x) < 1e-9 ? 0 : x));
      const n = Math.hypot(...a);
      axis = a.map((x) => x / n) as unknown as Vec3n;
      readings.push(`${where} <axis xyz>: ${j.axis.join(' ')} → ${axis.join(' ')}`);
    }
    return { ...j, origin, axis };
  });
  return { robot: { ...robot, links, joints }, readings };
}
