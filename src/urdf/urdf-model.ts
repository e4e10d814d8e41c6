/**
 * A URDF file read into plain data: links with their inertials, joints with their
 * origins, axes, limits and damping (ROS wiki, urdf/XML). The one place fast-xml-parser
 * is imported. Problems are UrdfError with the element they are about, e.g.
 * `joint "elbow": <origin xyz>: "0 1" is not three numbers`.
 */
import { XMLParser, XMLValidator } from 'fast-xml-parser';
import type { Vec3n } from '../numeric/numeric-robot';

export class UrdfError extends Error {
  override readonly name = 'UrdfError';
  constructor(
    message: string,
    /** where the robot has several chains: the tips to choose from */
    readonly tips?: readonly string[],
  ) {
    super(message);
  }
}

export interface UrdfPose {
  readonly xyz: Vec3n;
  /** roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll) */
  readonly rpy: Vec3n;
  /** the numbers as the file writes them (`1.5708`), where it writes them: for snap.ts */
  readonly xyzText?: readonly string[];
  readonly rpyText?: readonly string[];
}

export interface UrdfInertial {
  readonly origin: UrdfPose;
  readonly mass: number;
  /** ixx, iyy, izz, ixy, ixz, iyz: the tensor's entries about the COM, axes of `origin` */
  readonly inertia: readonly [number, number, number, number, number, number];
}

export interface UrdfLink {
  readonly name: string;
  readonly inertial?: UrdfInertial;
}

export type UrdfJointType =
  'revolute' | 'continuous' | 'prismatic' | 'fixed' | 'floating' | 'planar';

export interface UrdfJoint {
  readonly name: string;
  readonly type: UrdfJointType;
  readonly parent: string;
  readonly child: string;
  readonly origin: UrdfPose;
  readonly axis: Vec3n;
  readonly limits?: readonly [number, number];
  /** <dynamics damping> (viscous friction) and friction (Coulomb friction) */
  readonly damping?: number;
  readonly friction?: number;
  /** dynagen's extension <dynagen:rotor_inertia value>: the actuator inertia (kg m²) */
  readonly rotorInertia?: number;
  /** <mimic joint multiplier offset>: q = multiplier · q_joint + offset (issue 33) */
  readonly mimic?: UrdfMimic;
}

export interface UrdfMimic {
  readonly joint: string;
  readonly multiplier: number;
  readonly offset: number;
}

export interface UrdfRobot {
  readonly name: string;
  readonly links: ReadonlyMap<string, UrdfLink>;
  readonly joints: readonly UrdfJoint[];
}

/** The largest URDF read (a guard against hostile files). */
export const MAX_URDF_BYTES = 5 * 1024 * 1024;

type XmlElement = Record<string, unknown>;

const JOINT_TYPES: readonly string[] = [
  'revolute',
  'continuous',
  'prismatic',
  'fixed',
  'floating',
  'planar',
];

function list(x: unknown): XmlElement[] {
  if (x === undefined) return [];
  return (Array.isArray(x) ? x : [x]) as XmlElement[];
}

function tokens(text: unknown): string[] {
  return typeof text === 'string' ? text.trim().split(/\s+/) : [];
}

function numbers(text: unknown, count: number, where: string): number[] {
  const parts = tokens(text);
  const xs = parts.map(Number);
  if (parts.length !== count || xs.some((x) => !Number.isFinite(x)))
    throw new UrdfError(
      `${where}: "${String(text ?? '')}" is not ${count === 3 ? 'three numbers' : 'a number'}`,
    );
  return xs;
}

function number(e: XmlElement | undefined, attr: string, where: string, fallback?: number): number {
  const v = e?.[`@_${attr}`];
  if (v === undefined) {
    if (fallback !== undefined) return fallback;
    throw new UrdfError(`${where}: the attribute ${attr} is missing`);
  }
  return numbers(v, 1, `${where} ${attr}`)[0]!;
}

function pose(e: XmlElement | undefined, where: string): UrdfPose {
  if (!e) return { xyz: [0, 0, 0], rpy: [0, 0, 0] };
  const xyz =
    e['@_xyz'] === undefined ? [0, 0, 0] : numbers(e['@_xyz'], 3, `${where} <origin xyz>`);
  const rpy =
    e['@_rpy'] === undefined ? [0, 0, 0] : numbers(e['@_rpy'], 3, `${where} <origin rpy>`);
  return {
    xyz: xyz as unknown as Vec3n,
    rpy: rpy as unknown as Vec3n,
    ...(e['@_xyz'] === undefined ? {} : { xyzText: tokens(e['@_xyz']) }),
    ...(e['@_rpy'] === undefined ? {} : { rpyText: tokens(e['@_rpy']) }),
  };
}

function first(e: XmlElement, tag: string, where: string): XmlElement | undefined {
  const xs = list(e[tag]);
  if (xs.length > 1) throw new UrdfError(`${where}: more than one <${tag}>`);
  return xs[0];
}

function name(e: XmlElement, what: string): string {
  const n = e['@_name'];
  if (typeof n !== 'string' || n === '') throw new UrdfError(`a <${what}> has no name`);
  return n;
}

export function readUrdf(text: string): UrdfRobot {
  if (text.length > MAX_URDF_BYTES)
    throw new UrdfError(`the file is larger than ${MAX_URDF_BYTES} bytes`);
  // entities are never expanded (the parser's processEntities is off): a file that declares
  // them means them, and would get their names as text; say so once instead (issue 34 part 5:
  // a "billion laughs" file, or an external entity naming another file)
  if (/<!ENTITY/i.test(text))
    throw new UrdfError(
      'the file declares XML entities (<!ENTITY …>), which dynagen does not expand (nested ones can exhaust memory, external ones read other files): write their values out',
    );
  const valid = XMLValidator.validate(text);
  if (valid !== true)
    throw new UrdfError(`not well-formed XML: ${valid.err.msg} (line ${valid.err.line})`);
  let doc: XmlElement;
  try {
    doc = new XMLParser({
      ignoreAttributes: false,
      attributeNamePrefix: '@_',
      parseAttributeValue: false,
      processEntities: false,
      isArray: (tag) => tag === 'link' || tag === 'joint',
    }).parse(text) as XmlElement;
  } catch (e) {
    // the parser's own limits (elements nested absurdly deep): a bad file, not a crash
    throw new UrdfError(`cannot read the XML: ${(e as Error).message}`);
  }
  const robot = doc.robot as XmlElement | undefined;
  if (!robot || typeof robot !== 'object') throw new UrdfError('there is no <robot> element');
  const links = new Map<string, UrdfLink>();
  for (const l of list(robot.link)) {
    const n = name(l, 'link');
    const where = `link "${n}"`;
    if (links.has(n)) throw new UrdfError(`${where}: defined twice`);
    const inertial = first(l, 'inertial', where);
    let inertialData: UrdfInertial | undefined;
    if (inertial) {
      const w = `${where} <inertial>`;
      const mass = number(first(inertial, 'mass', w), 'value', `${w} <mass>`);
      if (mass < 0) throw new UrdfError(`${w} <mass>: value ${mass} is negative`);
      const I = first(inertial, 'inertia', w);
      if (!I) throw new UrdfError(`${w}: <inertia> is missing`);
      const k = (a: string) => number(I, a, `${w} <inertia>`, 0);
      inertialData = {
        origin: pose(first(inertial, 'origin', w), w),
        mass,
        inertia: [k('ixx'), k('iyy'), k('izz'), k('ixy'), k('ixz'), k('iyz')],
      };
    }
    links.set(n, { name: n, ...(inertialData ? { inertial: inertialData } : {}) });
  }
  if (links.size === 0) throw new UrdfError('the robot has no <link>');
  const joints: UrdfJoint[] = list(robot.joint).map((j) => {
    const n = name(j, 'joint');
    const where = `joint "${n}"`;
    const type = j['@_type'];
    if (typeof type !== 'string' || !JOINT_TYPES.includes(type))
      throw new UrdfError(
        `${where}: type "${String(type ?? '')}" is not one of ${JOINT_TYPES.join(', ')}`,
      );
    const link = (tag: string) => {
      const e = first(j, tag, where);
      const l = e?.['@_link'];
      if (typeof l !== 'string') throw new UrdfError(`${where}: <${tag} link> is missing`);
      if (!links.has(l)) throw new UrdfError(`${where}: <${tag} link="${l}"> names no link`);
      return l;
    };
    const axisEl = first(j, 'axis', where);
    const axis = (axisEl
      ? numbers(axisEl['@_xyz'], 3, `${where} <axis xyz>`)
      : [1, 0, 0]) as unknown as Vec3n;
    const norm = Math.hypot(...axis);
    if ((type === 'revolute' || type === 'continuous' || type === 'prismatic') && norm < 1e-12)
      throw new UrdfError(`${where}: <axis xyz> is zero`);
    const limitEl = first(j, 'limit', where);
    let limits: [number, number] | undefined;
    if ((type === 'revolute' || type === 'prismatic') && limitEl) {
      const lo = number(limitEl, 'lower', `${where} <limit>`, 0);
      const hi = number(limitEl, 'upper', `${where} <limit>`, 0);
      if (lo < hi) limits = [lo, hi];
    }
    const dyn = first(j, 'dynamics', where);
    const damping =
      dyn?.['@_damping'] !== undefined ? number(dyn, 'damping', `${where} <dynamics>`) : undefined;
    const friction =
      dyn?.['@_friction'] !== undefined
        ? number(dyn, 'friction', `${where} <dynamics>`)
        : undefined;
    const rotor = first(j, 'dynagen:rotor_inertia', where);
    const rotorInertia = rotor
      ? number(rotor, 'value', `${where} <dynagen:rotor_inertia>`)
      : undefined;
    return {
      name: n,
      type: type as UrdfJointType,
      parent: link('parent'),
      child: link('child'),
      origin: pose(first(j, 'origin', where), where),
      axis: (norm > 0 ? axis.map((x) => x / norm) : axis) as unknown as Vec3n,
      ...(limits ? { limits } : {}),
      ...(damping !== undefined ? { damping } : {}),
      ...(friction !== undefined ? { friction } : {}),
      ...(rotorInertia !== undefined ? { rotorInertia } : {}),
      ...mimicOf(first(j, 'mimic', where), where),
    };
  });
  const parentOf = new Map<string, string>();
  for (const j of joints) {
    if (parentOf.has(j.child)) throw new UrdfError(`link "${j.child}" is the child of two joints`);
    parentOf.set(j.child, j.name);
  }
  return { name: typeof robot['@_name'] === 'string' ? robot['@_name'] : 'robot', links, joints };
}

/** A joint's <mimic joint multiplier="1" offset="0">, or nothing. */
function mimicOf(e: XmlElement | undefined, where: string): { mimic?: UrdfMimic } {
  if (e === undefined) return {};
  // (an empty <mimic/> is read as no attributes at all)
  const joint = typeof e === 'object' && e !== null ? e['@_joint'] : undefined;
  if (typeof joint !== 'string' || joint === '')
    throw new UrdfError(`${where}: <mimic joint> is missing (the joint it follows)`);
  return {
    mimic: {
      joint,
      multiplier: number(e as XmlElement, 'multiplier', `${where} <mimic>`, 1),
      offset: number(e as XmlElement, 'offset', `${where} <mimic>`, 0),
    },
  };
}
