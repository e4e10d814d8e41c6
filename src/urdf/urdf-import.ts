/**
 * URDF → dynagen: the serial chain from the root link (or `base`) to `tip`, as a robot
 * document in modified DH (Craig) with every number in it; without `tip`, a file of several
 * chains as its whole tree, in the urdf convention (importTree: every movable joint below
 * the base a coordinate, depth first in the file's order, `<mimic>` joints their own).
 *
 * - Joints: `revolute`, `continuous` → R, `prismatic` → P, in chain order root → tip;
 *   q is the URDF joint position (the DH z axis is the URDF axis, θ or d offsets make
 *   q = 0 the URDF zero). `fixed` joints, and joints off the chain (locked at 0, with a
 *   note), merge their links rigidly into the chain link they hang from: masses add, the
 *   COM is the mass-weighted mean, tensors are moved to it by the parallel-axis theorem.
 * - The DH frames come from the joint axes at q = 0 (each x_i along the common normal of
 *   axes i and i+1, as in Craig 2005 §3.4); frame 0 is frame 1 at q = 0, so gravity
 *   (the root frame's, default [0, 0, −9.81]) is written in its axes.
 * - The file's numbers are first read as their author wrote them (snap.ts: `1.5708` is π/2,
 *   `-5.19179e-17` is 0, each reading a note), unless `snap: false`. Computed DH angles
 *   within 1e-9 rad of a multiple of π/2 are then written as exact multiples (`pi/2`);
 *   lengths below 1e-12 m are 0; other numbers keep 12 significant digits.
 * - `floating` and `planar` joints and `mimic` on the chain cannot be modelled: UrdfError
 *   (in a tree, floating and planar joints are locked at 0 with a note).
 *   A joint's <dynamics damping friction> becomes its viscous and Coulomb friction.
 */
import { numericRobot, rpyMatrix, type Mat3n, type Vec3n } from '../numeric/numeric-robot';
import { physicalIssues } from '../numeric/physical-consistency';
import { configurationSizes } from '../numeric/configuration';
import { massMatrixN, singularCoordinate } from '../numeric/newton-euler';
import { MAX_LINKS, parseRobot } from '../robot/parse';
import type { RobotModel, RobotSource } from '../robot/types';
import { add, cross, dot, matMul, matVec, norm, rpyOf, scale, sub, transpose, unit } from './mat3';
import { quarterTurnText, snapUrdf } from './snap';
import { numberField } from '../spatial/field';
import {
  addBodies,
  bodyAtOrigin,
  congruence,
  inertiaAboutCom,
  type BodyAtOrigin,
} from '../spatial/inertia';
import { readUrdf, UrdfError, type UrdfJoint, type UrdfPose, type UrdfRobot } from './urdf-model';

export { MAX_URDF_BYTES } from './urdf-model';

export interface ImportOptions {
  readonly tip?: string;
  readonly base?: string;
  readonly gravity?: Vec3n;
  /**
   * `modified` (default): modified DH rows, frames from the joint axes. `urdf`: the
   * file's own joints (xyz, rpy, axis between consecutive chain joints, the fixed joints
   * between them multiplied in), inertials in the URDF joint frames.
   */
  readonly convention?: 'modified' | 'urdf';
  /**
   * true (default): read quarter turns written as `1.5708` as exact and CAD noise as 0
   * (snap.ts), each reading listed in the notes; false: the file's numbers as they are.
   */
  readonly snap?: boolean;
  /**
   * true: the root link floats (issue 32), a free-flyer as Pinocchio's
   * buildModelFromUrdf(path, JointModelFreeFlyer()): the whole tree in the urdf convention,
   * the root link and the links fixed to it the base's body, gravity in world axes.
   */
  readonly floating?: boolean;
  /**
   * true (default): a `<mimic>` joint follows its joint (issue 33), the equations in the
   * independent joints; false: each a joint of its own (Pinocchio's buildModelFromUrdf
   * without mimic=True).
   */
  readonly mimic?: boolean;
}

/**
 * What became of one dynagen link: the URDF joint it moves with, that joint's child link, the
 * links merged rigidly into its body, and its frame in the child link's (at q = 0): a point
 * x in link i's dynagen frame is R x + p in the child link's frame. What a writer needs to put
 * an identified body back into the user's file (urdf-writeback.ts).
 */
export interface ImportedBody {
  readonly joint: string;
  readonly link: string;
  readonly merged: readonly string[];
  readonly frameInLink: { readonly R: Mat3n; readonly p: Vec3n };
}

export interface ImportResult {
  readonly doc: Record<string, unknown>;
  /** link i of `doc` in the file (bodies[i]) */
  readonly bodies: readonly ImportedBody[];
  /** what the importer did that a user should know (locked joints, merged links, damping) */
  readonly notes: readonly string[];
  /** the whole tree was imported: its chains' tips, for a user who wants one (--tip) */
  readonly tips?: readonly string[];
}

interface Pose {
  readonly R: Mat3n;
  readonly p: Vec3n;
}

function compose(a: Pose, o: UrdfPose): Pose {
  return { R: matMul(a.R, rpyMatrix(o.rpy)), p: add(a.p, matVec(a.R, o.xyz)) };
}

const MOVABLE = new Set(['revolute', 'continuous', 'prismatic']);

/**
 * A set of URDF links at their poses as one body about the root origin (root axes): masses
 * add, first moments add, and each tensor is moved there by the parallel-axis theorem
 * (spatial/inertia.ts).
 */
type Body = BodyAtOrigin<number>;

const EMPTY_BODY: Body = {
  M: 0,
  MS: [0, 0, 0],
  J: [
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
  ],
};

/** body with the link's inertial added (at its pose `at` in root coordinates). */
function addLinkTo(body: Body, robot: UrdfRobot, link: string, at: Pose): Body {
  const inertial = robot.links.get(link)!.inertial;
  // a massless link may still carry a tensor (the PUMA's first link in Armstrong's data)
  if (!inertial || (inertial.mass === 0 && inertial.inertia.every((x) => x === 0))) return body;
  const frame = compose(at, inertial.origin);
  const [xx, yy, zz, xy, xz, yz] = inertial.inertia;
  const Ic = congruence(numberField, frame.R, [
    [xx, xy, xz],
    [xy, yy, yz],
    [xz, yz, zz],
  ]);
  return addBodies(numberField, body, bodyAtOrigin(numberField, inertial.mass, frame.p, Ic));
}

/** A number as the document writes it: quarter turns exact, noise zero, 12 digits. */
function angle(x: number): string | number {
  const k = Math.round(x / (Math.PI / 2));
  if (Math.abs(x - (k * Math.PI) / 2) < 1e-9) {
    return quarterTurnText(k);
  }
  return Number(x.toPrecision(12));
}

function length(x: number): number {
  return Math.abs(x) < 1e-12 ? 0 : Number(x.toPrecision(12));
}

/**
 * A body's mass, COM and tensor about the COM in the frame `at` (root coordinates), and
 * its joint's actuator inertia, friction and limits: the link entries after the geometry.
 */
function inertialsIn(at: Pose, b: Body, j: UrdfJoint): Record<string, unknown> {
  const out: Record<string, unknown> = {
    ...bodyIn(at, b),
    Ia: length(j.rotorInertia ?? 0),
  };
  if (j.damping || j.friction)
    out.friction = { viscous: length(j.damping ?? 0), coulomb: length(j.friction ?? 0) };
  if (j.limits) out.limits = [...j.limits];
  return out;
}

/** A body's mass, COM and tensor about the COM in the frame `at` (root coordinates). */
function bodyIn(at: Pose, b: Body): Record<string, unknown> {
  const RT = transpose(at.R);
  const c: Vec3n = b.M > 0 ? scale(b.MS as Vec3n, 1 / b.M) : [0, 0, 0];
  const Icom = inertiaAboutCom(numberField, b.MS, c, b.J) as Mat3n;
  const I = matMul(matMul(RT, Icom), at.R);
  return {
    mass: length(b.M),
    com: matVec(RT, sub(c, at.p)).map(length),
    inertia: {
      xx: length(I[0][0]),
      yy: length(I[1][1]),
      zz: length(I[2][2]),
      xy: length(I[0][1]),
      xz: length(I[0][2]),
      yz: length(I[1][2]),
    },
  };
}

/**
 * A joint's `mimic` for the robot file (issue 33): the joint it follows by name, which must be
 * one of the imported movable joints.
 */
function mimicDoc(j: UrdfJoint, joints: readonly UrdfJoint[]): Record<string, unknown> {
  if (!j.mimic) return {};
  const primary = joints.find((k) => k.name === j.mimic!.joint);
  if (!primary)
    throw new UrdfError(
      `joint "${j.name}": <mimic joint="${j.mimic.joint}"> names no movable joint that is imported (a fixed joint, a joint off the chain, or none)`,
    );
  return {
    mimic: {
      joint: primary.name,
      multiplier: j.mimic.multiplier,
      offset: j.mimic.offset,
    },
  };
}

/**
 * The joints in the `urdf` convention: link i's frame is joint i's frame (URDF's child
 * frame at q = 0); its xyz and rpy are the pose of that frame in its parent link's (the
 * base link's for a link on the base), so fixed joints between two joints are multiplied
 * in; gravity in the base link's axes. `parents[i]` is joint i's parent joint (−1: the
 * base), written as `parent` where it is not the joint before.
 */
function urdfConventionDoc(
  name: string,
  base: string,
  joints: readonly UrdfJoint[],
  parents: readonly number[],
  bodies: readonly Body[],
  pose: ReadonlyMap<string, Pose>,
  gravity: Vec3n = [0, 0, -9.81],
): Record<string, unknown> {
  const frames = joints.map((j) => compose(pose.get(j.parent)!, j.origin));
  const links = joints.map((j, i) => {
    const J = frames[i]!;
    const parent = parents[i]!;
    const prev = parent < 0 ? pose.get(base)! : frames[parent]!;
    const PT = transpose(prev.R);
    const rel = matMul(PT, J.R);
    return {
      name: j.name,
      type: j.type === 'prismatic' ? 'P' : 'R',
      ...(parent !== i - 1 ? { parent: parent + 1 } : {}),
      ...mimicDoc(j, joints),
      xyz: matVec(PT, sub(J.p, prev.p)).map(length),
      rpy: rpyOf(rel).map(angle),
      axis: unit(j.axis).map(length),
      ...inertialsIn(J, bodies[i]!, j),
    };
  });
  return {
    name,
    convention: 'urdf',
    inertiaFrame: 'com',
    gravity: matVec(transpose(pose.get(base)!.R), gravity).map(length),
    links,
  };
}

/** A unit vector ⟂ u: `hint` made perpendicular to u if it can be, else any. */
function perpendicular(u: Vec3n, hint?: Vec3n): Vec3n {
  const h = hint ? sub(hint, scale(u, dot(hint, u))) : ([0, 0, 0] as Vec3n);
  if (norm(h) > 1e-9) return unit(h);
  const e: Vec3n = Math.abs(u[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  return unit(sub(e, scale(u, dot(e, u))));
}

export function importUrdf(text: string, options: ImportOptions = {}): ImportResult {
  const raw = readUrdf(text);
  const snapped = options.snap === false ? undefined : snapUrdf(raw);
  const result = importChain(snapped?.robot ?? raw, options);
  const notes = [...result.notes];
  if (snapped && snapped.readings.length > 0)
    notes.push(
      `numbers read as their author wrote them (quarter turns as written to their digits, ` +
        `CAD noise as 0; --no-snap keeps the file's numbers): ${snapped.readings.join('; ')}`,
    );
  // inertials no body can have: imported as they are, with a note naming the link
  const parsed = parseRobot(result.doc);
  // massless links that leave a joint moving nothing: no forward dynamics (a note, at q = 0)
  if (parsed.ok) {
    const singular = singularAtZero(parsed.robot);
    if (singular) notes.push(singular);
  }
  // each by its number (the form's row) and as the file names its body: the joint's child link
  if (parsed.ok)
    for (const x of physicalIssues(
      parsed.robot,
      result.bodies.map((b, i) => `link ${i + 1} ("${b.link}")`),
    ))
      notes.push(x.message);
  return { ...result, notes };
}

/** Why M is singular at q = 0 (the base upright at the origin), if it is. */
function singularAtZero(model: RobotModel): string | undefined {
  try {
    const robot = numericRobot(model);
    const { nq } = configurationSizes(robot);
    const q = new Array<number>(nq).fill(0);
    if (model.base === 'floating') q[6] = 1;
    return singularCoordinate(model.links, massMatrixN(robot, q).flat());
  } catch {
    return undefined; // a symbol without a number: said elsewhere
  }
}

/**
 * The robot document of `importUrdf(text, options)` with the file kept as its `source`
 * (docs/robot-format.md), so that its bodies can be written back into the user's own file
 * (urdf-writeback.ts). The gravity option is not kept: it is the document's own field.
 */
export function withSource(
  doc: Record<string, unknown>,
  text: string,
  options: ImportOptions = {},
): Record<string, unknown> {
  return { ...doc, source: urdfSource(text, options) };
}

/** The file and the options it was imported with, as a robot's `source`. */
export function urdfSource(text: string, options: ImportOptions = {}): RobotSource {
  const keep: { -readonly [K in keyof RobotSource['import']]: RobotSource['import'][K] } = {};
  if (options.base !== undefined) keep.base = options.base;
  if (options.tip !== undefined) keep.tip = options.tip;
  if (options.convention !== undefined) keep.convention = options.convention;
  if (options.snap !== undefined) keep.snap = options.snap;
  if (options.floating) keep.floating = true;
  if (options.mimic === false) keep.mimic = false;
  return { format: 'urdf', import: keep, text };
}

/** A loop of joints (every link has a parent): the links around it, for the message. */
function loopOf(byChild: ReadonlyMap<string, UrdfJoint>, start: string): string[] {
  // the walk up the parents, in order, and each link's place in it (a hostile file may be long)
  const seen: string[] = [];
  const at = new Map<string, number>();
  for (let l = start; !at.has(l); l = byChild.get(l)!.parent) {
    at.set(l, seen.length);
    seen.push(l);
  }
  const last = byChild.get(seen[seen.length - 1]!)!.parent;
  // parent(x_end) = last: last → x_end → … → last, parent before child
  return [last, ...seen.slice(at.get(last)).reverse()];
}

/** The links as a tree: each link's joint from its parent, the joints below it, the poses at q = 0. */
interface LinkTree {
  readonly robot: UrdfRobot;
  readonly base: string;
  readonly byChild: ReadonlyMap<string, UrdfJoint>;
  /** a link's child joints, in the file's order */
  readonly childrenOf: ReadonlyMap<string, readonly UrdfJoint[]>;
  /** every link's pose at q = 0, in the root link's frame */
  readonly pose: ReadonlyMap<string, Pose>;
  /** the link with no parent */
  readonly root: string;
}

function linkTree(robot: UrdfRobot, options: ImportOptions): LinkTree {
  const byChild = new Map(robot.joints.map((j) => [j.child, j]));
  const childrenOf = new Map<string, UrdfJoint[]>();
  for (const j of robot.joints) childrenOf.set(j.parent, [...(childrenOf.get(j.parent) ?? []), j]);
  const roots = [...robot.links.keys()].filter((l) => !byChild.has(l));
  if (roots.length === 0)
    throw new UrdfError(
      `the links must form one tree, but every link has a parent: the joints form a loop ` +
        `(${loopOf(byChild, [...robot.links.keys()][0]!).join(' → ')})`,
    );
  if (roots.length > 1)
    throw new UrdfError(
      `the links must form one tree, but ${roots.length} links have no parent: ${roots.join(', ')}`,
    );
  const base = options.base ?? roots[0]!;
  if (!robot.links.has(base)) throw new UrdfError(`--base: there is no link "${base}"`);
  // poses of every link at q = 0, from the root
  const pose = new Map<string, Pose>();
  const stack: [string, Pose][] = [[roots[0]!, { R: IDENTITY, p: [0, 0, 0] }]];
  while (stack.length > 0) {
    const [l, P] = stack.pop()!;
    if (pose.has(l)) throw new UrdfError(`link "${l}" is reached twice (the joints form a loop)`);
    pose.set(l, P);
    for (const j of childrenOf.get(l) ?? []) stack.push([j.child, compose(P, j.origin)]);
  }
  if (pose.size !== robot.links.size)
    throw new UrdfError('some links are not connected to the root');
  return { robot, base, root: roots[0]!, byChild, childrenOf, pose };
}

const IDENTITY: Mat3n = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];

/** `l` and every link below it (iteratively: a hostile file may be deep). */
function below(tree: LinkTree, l: string): string[] {
  const out: string[] = [];
  const todo = [l];
  while (todo.length > 0) {
    const x = todo.pop()!;
    out.push(x);
    for (const j of tree.childrenOf.get(x) ?? []) todo.push(j.child);
  }
  return out;
}

/** The tips of the chains below the base: leaves fixed to the same last moving link are one tip. */
function chainTips(tree: LinkTree): string[] {
  const lastMovable = (l: string): UrdfJoint | undefined => {
    for (let x = l; x !== tree.base;) {
      const j = tree.byChild.get(x)!;
      // floating and planar joints count, so that the chain check names them
      if (j.type !== 'fixed') return j;
      x = j.parent;
    }
    return undefined;
  };
  const tips = new Set<string>();
  for (const l of below(tree, tree.base))
    if ((tree.childrenOf.get(l) ?? []).length === 0) {
      const j = lastMovable(l);
      if (j) tips.add(j.child);
    }
  return [...tips];
}

/** The joints from the base to `tip`, fixed ones included. */
function pathTo(tree: LinkTree, tip: string): UrdfJoint[] {
  if (!tree.robot.links.has(tip)) throw new UrdfError(`--tip: there is no link "${tip}"`);
  const path: UrdfJoint[] = [];
  for (let l = tip; l !== tree.base;) {
    const j = tree.byChild.get(l);
    if (!j) throw new UrdfError(`--tip: link "${tip}" is not below the base "${tree.base}"`);
    path.unshift(j);
    l = j.parent;
  }
  return path;
}

/**
 * The movable joints of the whole tree below the base, depth first from the base with each
 * link's joints in the file's order (so every joint comes after the joint it hangs from, and
 * each branch's joints are consecutive), and each one's parent joint (−1: the base).
 */
function treeJoints(tree: LinkTree): { joints: UrdfJoint[]; parents: number[]; locked: string[] } {
  const joints: UrdfJoint[] = [];
  const parents: number[] = [];
  const locked: string[] = [];
  // [the joint into a link, the coordinate its parent link moves with]: a joint is numbered
  // when the walk reaches it, and a link's joints are pushed in reverse so the first is next
  const todo: [UrdfJoint | undefined, number][] = [[undefined, -1]];
  while (todo.length > 0) {
    const [into, parent] = todo.pop()!;
    let moves = parent;
    if (into && MOVABLE.has(into.type)) {
      joints.push(into);
      parents.push(parent);
      moves = joints.length - 1;
    } else if (into && (into.type === 'floating' || into.type === 'planar')) locked.push(into.name);
    const below = tree.childrenOf.get(into ? into.child : tree.base) ?? [];
    for (let k = below.length - 1; k >= 0; k--) todo.push([below[k]!, moves]);
  }
  return { joints, parents, locked };
}

/**
 * Each joint's body: its child link with everything rigidly attached below it (fixed joints,
 * and the joints not among `joints`, locked at 0: listed in `locked`).
 */
function jointBodies(
  tree: LinkTree,
  joints: readonly UrdfJoint[],
  locked: string[],
  merged: string[][],
): Body[] {
  const coordinate = new Set(joints.map((j) => j.name));
  return joints.map((cj) => {
    const mine: string[] = [];
    merged.push(mine);
    return rigidBody(tree, cj.child, coordinate, locked, mine);
  });
}

/**
 * The link `start` and every link rigidly attached below it, up to the joints in
 * `coordinate`, as one body (root coordinates); the links other than `start` in `mine`.
 */
function rigidBody(
  tree: LinkTree,
  start: string,
  coordinate: ReadonlySet<string>,
  locked: string[],
  mine: string[],
): Body {
  let body = EMPTY_BODY;
  const todo = [start];
  while (todo.length > 0) {
    const l = todo.pop()!;
    body = addLinkTo(body, tree.robot, l, tree.pose.get(l)!);
    if (l !== start) mine.push(l);
    for (const j of tree.childrenOf.get(l) ?? []) {
      if (coordinate.has(j.name)) continue;
      if (MOVABLE.has(j.type) || j.type === 'floating' || j.type === 'planar') locked.push(j.name);
      todo.push(j.child);
    }
  }
  return body;
}

/** A URDF read (and snapped) into plain data: one chain, or the whole tree. */
function importChain(robot: UrdfRobot, options: ImportOptions): ImportResult {
  const tree = linkTree(robot, options);
  if (options.floating) {
    if (options.base !== undefined && options.base !== tree.root)
      throw new UrdfError(
        `--base ${options.base} with --floating: the floating base is the root link "${tree.root}" (a free-flyer joint to the world), not a link below it`,
      );
    if (options.tip !== undefined)
      throw new UrdfError('--tip with --floating: a floating robot is imported whole');
    if (options.convention === 'modified')
      throw new UrdfError(
        "--convention modified with --floating: a floating robot is imported in the urdf convention (its frame 0 is the root link's)",
      );
    return importTree(tree, chainTips(tree), options);
  }
  let tip = options.tip;
  if (tip === undefined) {
    const tips = chainTips(tree);
    if (tips.length > 1) return importTree(tree, tips, options);
    if (tips.length === 0)
      throw new UrdfError(`no revolute, continuous or prismatic joint below "${tree.base}"`);
    tip = tips[0]!;
  }
  const notes: string[] = [];
  const path = pathTo(tree, tip);
  for (const j of path) {
    if (j.type === 'floating' || j.type === 'planar')
      throw new UrdfError(`joint "${j.name}": a ${j.type} joint cannot be part of a serial chain`);
    if (j.mimic && MOVABLE.has(j.type) && options.convention !== 'urdf' && options.mimic !== false)
      throw new UrdfError(
        `joint "${j.name}": <mimic> on the chain is read in the urdf convention (--convention urdf), or each joint its own with --no-mimic`,
      );
  }
  const chain = path.filter((j) => MOVABLE.has(j.type));
  if (chain.length > MAX_LINKS)
    throw new UrdfError(`the chain has ${chain.length} joints; dynagen takes at most ${MAX_LINKS}`);
  if (chain.length === 0)
    throw new UrdfError(
      `no revolute, continuous or prismatic joint between "${tree.base}" and "${tip}"`,
    );
  const locked: string[] = [];
  const merged: string[][] = [];
  const bodies = jointBodies(tree, chain, locked, merged);
  if (locked.length > 0) notes.push(`locked at 0 and merged into the chain: ${locked.join(', ')}`);
  if (merged.flat().length > 0)
    notes.push(`links merged rigidly into chain links: ${merged.flat().join(', ')}`);
  const name = `${robot.name} (from URDF: ${tree.base} → ${tip})`;
  if (options.convention === 'urdf') {
    const parents = chain.map((_, i) => i - 1);
    const doc = urdfConventionDoc(
      name,
      tree.base,
      options.mimic === false ? chain.map(({ mimic: _, ...j }) => j) : chain,
      parents,
      bodies,
      tree.pose,
      options.gravity,
    );
    const frames = framesDoc(tree, chain, merged, tree.pose.get(tree.base)!);
    return { doc: { ...doc, frames }, notes, bodies: importedBodies(tree, chain, merged) };
  }
  const dh = modifiedDhDoc(name, tree, chain, bodies, options.gravity);
  // frame 0 is frame 1 at q = 0
  const frames = framesDoc(tree, chain, merged, dh.frames[0]!, dh.frames);
  return {
    doc: { ...dh.doc, frames },
    notes,
    bodies: importedBodies(tree, chain, merged, dh.frames),
  };
}

/**
 * Every URDF link below the base as a named frame of the document (issue 31): a joint's child
 * link on its link, a link merged into a body on that body's link, a link fixed to the base on
 * the base (link 0), each at its pose in that link's dynagen frame at q = 0 (`frames`, root
 * coordinates, as importedBodies; `base`, the document's base frame).
 */
function framesDoc(
  tree: LinkTree,
  joints: readonly UrdfJoint[],
  merged: readonly (readonly string[])[],
  base: Pose,
  frames?: readonly Pose[],
): Record<string, unknown>[] {
  const entry = (name: string, link: number, on: Pose) => {
    const { R, p } = inFrame(on, tree.pose.get(name)!);
    return { name, link, xyz: p.map(length), rpy: rpyOf(R).map(angle) };
  };
  const out: Record<string, unknown>[] = [];
  const placed = new Set<string>();
  joints.forEach((j, i) => {
    const on = frames?.[i] ?? tree.pose.get(j.child)!;
    for (const l of [j.child, ...merged[i]!]) {
      out.push(entry(l, i + 1, on));
      placed.add(l);
    }
  });
  for (const l of below(tree, tree.base)) if (!placed.has(l)) out.push(entry(l, 0, base));
  return out;
}

/**
 * Each joint's ImportedBody: its dynagen frame (`frames`, root coordinates; without them
 * the joint's own frame, which is its child link's) in its child link's frame.
 */
function importedBodies(
  tree: LinkTree,
  joints: readonly UrdfJoint[],
  merged: readonly (readonly string[])[],
  frames?: readonly Pose[],
): ImportedBody[] {
  return joints.map((j, i) => {
    const L = tree.pose.get(j.child)!;
    return {
      joint: j.name,
      link: j.child,
      merged: merged[i]!,
      frameInLink: inFrame(L, frames?.[i] ?? L),
    };
  });
}

/** Pose x (root coordinates) in frame `on`'s: onᵀ x. */
function inFrame(on: Pose, x: Pose): Pose {
  const T = transpose(on.R);
  return { R: matMul(T, x.R), p: matVec(T, sub(x.p, on.p)) };
}

/**
 * The whole tree below the base (no --tip, several chains): every movable joint a
 * coordinate (treeJoints' order), in the `urdf` convention, the one whose joints can hang
 * anywhere on their parent link (a DH row places a joint on its parent's z or x axis).
 */
function importTree(tree: LinkTree, tips: readonly string[], options: ImportOptions): ImportResult {
  if (options.convention === 'modified')
    throw new UrdfError(
      `the robot is a tree of ${tips.length} chains, which DH rows cannot describe: import it in the urdf convention, or choose one chain with --tip: ${tips.join(', ')}`,
      tips,
    );
  const { joints, parents, locked } = treeJoints(tree);
  if (joints.length > MAX_LINKS)
    throw new UrdfError(
      `the tree has ${joints.length} joints; dynagen takes at most ${MAX_LINKS}: choose one chain with --tip`,
      tips,
    );
  const notes = [
    `the whole tree: ${joints.length} joints on ${tips.length} chains (${tips.join(', ')}), in the urdf convention; --tip imports one chain`,
  ];
  const mimics = joints.filter((j) => j.mimic).map((j) => j.name);
  const coupled = options.mimic !== false;
  if (mimics.length > 0)
    notes.push(
      coupled
        ? `coupled: ${mimics.join(', ')} ${mimics.length === 1 ? 'follows its <mimic> joint' : 'follow their <mimic> joints'} (q = multiplier · q_joint + offset); the equations are in the ${joints.length - mimics.length} independent joints`
        : `<mimic> not modelled (--no-mimic): ${mimics.join(', ')}, each a joint of its own`,
    );
  const merged: string[][] = [];
  const bodies = jointBodies(tree, joints, locked, merged);
  if (locked.length > 0) notes.push(`locked at 0 and merged: ${locked.join(', ')}`);
  if (merged.flat().length > 0)
    notes.push(`links merged rigidly into the joints' links: ${merged.flat().join(', ')}`);
  const name = `${tree.robot.name} (from URDF: ${tree.base}, the whole tree)`;
  const doc = urdfConventionDoc(
    name,
    tree.base,
    coupled ? joints : joints.map(({ mimic: _, ...j }) => j),
    parents,
    bodies,
    tree.pose,
    options.gravity,
  );
  const frames = framesDoc(tree, joints, merged, tree.pose.get(tree.base)!);
  const floating = options.floating ? floatingBase(tree, joints, locked, notes) : {};
  return {
    doc: { ...doc, ...floating, frames },
    notes,
    tips,
    bodies: importedBodies(tree, joints, merged),
  };
}

/**
 * A floating root (ImportOptions.floating): the root link and the links fixed to it as the
 * base's body, in the root's frame (frame 0), about its centre of mass.
 */
function floatingBase(
  tree: LinkTree,
  joints: readonly UrdfJoint[],
  locked: string[],
  notes: string[],
): Record<string, unknown> {
  const mine: string[] = [];
  const coordinate = new Set(joints.map((j) => j.name));
  const body = rigidBody(tree, tree.root, coordinate, locked, mine);
  notes.push(
    `floating base: the root link "${tree.root}" is free (a free-flyer: q starts with x y z qx qy qz qw, v with the base's v and ω)` +
      (mine.length > 0 ? `; fixed to it and merged into its body: ${mine.join(', ')}` : ''),
  );
  return {
    base: 'floating',
    baseBody: { name: tree.root, ...bodyIn({ R: IDENTITY, p: [0, 0, 0] }, body) },
  };
}

/** The chain in modified DH: frames from the joint axes at q = 0 (Craig 2005 §3.4). */
function modifiedDhDoc(
  name: string,
  tree: LinkTree,
  chain: readonly UrdfJoint[],
  bodies: readonly Body[],
  gRoot: Vec3n = [0, 0, -9.81],
): { doc: Record<string, unknown>; frames: Pose[] } {
  const { pose } = tree;
  // joint axes at q = 0 (root frame), then the modified DH frames
  const axes = chain.map((j) => {
    const J = compose(pose.get(j.parent)!, j.origin);
    return { p: J.p, u: unit(matVec(J.R, j.axis)) };
  });
  const n = chain.length;
  const O: Vec3n[] = [];
  const X: Vec3n[] = [];
  const A: number[] = []; // a_i, along x_i from axis i to axis i+1
  for (let i = 0; i < n; i++) {
    const { p, u } = axes[i]!;
    // where x_{i−1} meets axis i (frame 0 is frame 1: axis 1's own point)
    const Q = i === 0 ? p : add(O[i - 1]!, scale(X[i - 1]!, A[i - 1]!));
    if (i === n - 1) {
      O.push(Q);
      X.push(perpendicular(u, X[i - 1]));
      A.push(0);
      break;
    }
    const next = axes[i + 1]!;
    const w = cross(u, next.u);
    let o: Vec3n;
    let x: Vec3n;
    if (norm(w) > 1e-9) {
      // the common normal: its foot on axis i, and its direction towards axis i+1
      const t = dot(cross(sub(next.p, p), next.u), w) / dot(w, w);
      o = add(p, scale(u, t));
      x = unit(w);
      if (dot(sub(next.p, o), x) < 0) x = scale(x, -1);
    } else {
      // parallel axes: the normal through Q (so that d_i = 0)
      o = Q;
      const r = sub(next.p, o);
      const perp = sub(r, scale(u, dot(r, u)));
      if (norm(perp) > 1e-12) x = unit(perp);
      else {
        x = perpendicular(u, X[i - 1]);
      }
    }
    O.push(o);
    X.push(x);
    A.push(dot(sub(next.p, o), x));
  }

  const frame = (i: number): Mat3n => {
    const z = axes[i]!.u;
    const x = X[i]!;
    const y = cross(z, x);
    return [
      [x[0], y[0], z[0]],
      [x[1], y[1], z[1]],
      [x[2], y[2], z[2]],
    ];
  };
  const R1 = frame(0);
  const gravity = matVec(transpose(R1), gRoot).map(length);

  const links = chain.map((j, i) => {
    const u = axes[i]!.u;
    let alpha = 0;
    let a = 0;
    let theta = 0;
    let d = 0;
    if (i > 0) {
      const uPrev = axes[i - 1]!.u;
      const xPrev = X[i - 1]!;
      alpha = Math.atan2(dot(cross(uPrev, u), xPrev), dot(uPrev, u));
      a = A[i - 1]!;
      const Q = add(O[i - 1]!, scale(xPrev, a));
      d = dot(sub(O[i]!, Q), u);
      theta = Math.atan2(dot(cross(xPrev, X[i]!), u), dot(xPrev, X[i]!));
    }
    // the body's inertials in DH frame i (which moves with it)
    const Ri = frame(i);
    const link: Record<string, unknown> = {
      name: j.name,
      type: j.type === 'prismatic' ? 'P' : 'R',
      theta: angle(theta),
      d: length(d),
      a: length(a),
      alpha: angle(alpha),
      ...inertialsIn({ R: Ri, p: O[i]! }, bodies[i]!, j),
    };
    return link;
  });
  return {
    doc: { name, convention: 'modified', inertiaFrame: 'com', gravity, links },
    frames: chain.map((_, i) => ({ R: frame(i), p: O[i]! })),
  };
}
