/**
 * The robot editor's model: the robot document itself (docs/robot-format.md, every field a
 * string as typed), edited by path, with per-cell validation and the list of free symbols.
 * Pure: no DOM, tested on its own.
 *
 * A link keeps both its DH row and its URDF joint (xyz, rpy, axis): the convention says
 * which the table shows and the document carries, so switching back and forth loses
 * nothing typed.
 */
import { freeSymbols } from '../robot/expr';
import { ExpressionError, parseExpression } from '../robot/mathjs-adapter';
import { physicalIssues } from '../numeric/physical-consistency';
import { parseRobot } from '../robot/parse';
import { INERTIA_KEYS } from '../robot/types';

type Triple = [string, string, string];

export interface LinkDoc {
  /** the joint's name (a URDF's), kept as it came */
  name?: string;
  type: 'R' | 'P';
  /** the urdf convention's joint (robot/types.ts JointOrigin) */
  xyz: Triple;
  rpy: Triple;
  axis: Triple;
  theta: string;
  d: string;
  a: string;
  alpha: string;
  mass: string;
  com: [string, string, string];
  inertia: Record<(typeof INERTIA_KEYS)[number], string>;
  Ia: string;
  /** absent when both are 0 (so a robot without friction keeps its short document) */
  friction?: { viscous: string; coulomb: string };
  limits?: [number, number];
  /**
   * The parent link's number (1-based, 0 the base); absent, the link before. Text that is no
   * whole number is kept as typed, for the parser to name.
   */
  parent?: number | string;
  /** the joint it follows (issue 33: { joint, multiplier, offset }), kept as the document has it */
  mimic?: Record<string, unknown>;
  /** false: a passive joint held by a loop (issue 33), kept as the document has it */
  actuated?: boolean;
}

export interface RobotDoc {
  name: string;
  convention: 'standard' | 'modified' | 'urdf';
  inertiaFrame: 'com' | 'origin';
  gravity: [string, string, string];
  links: LinkDoc[];
  values: Record<string, number>;
  /** the robot's named frames (robot/types.ts FrameModel), kept as the document has them */
  frames?: unknown[];
  /** a floating base (issue 32) and its body, kept as the document has them */
  base?: 'floating';
  baseBody?: Record<string, unknown>;
  /** where a published set of parameters comes from, kept as the document has it */
  published?: string;
  /** coupled joints by a matrix (issue 33), kept as the document has it */
  coupling?: unknown;
  /** closed loops and contacts (issue 33), kept as the document has them */
  loops?: unknown;
  contacts?: unknown;
}

type Fields = readonly (readonly [string, string])[];

const DH_FIELDS: Fields = [
  ['theta', 'θ'],
  ['d', 'd'],
  ['a', 'a'],
  ['alpha', 'α'],
];

const URDF_FIELDS: Fields = [
  ['xyz[0]', 'x'],
  ['xyz[1]', 'y'],
  ['xyz[2]', 'z'],
  ['rpy[0]', 'roll'],
  ['rpy[1]', 'pitch'],
  ['rpy[2]', 'yaw'],
  ['axis[0]', 'axis x'],
  ['axis[1]', 'axis y'],
  ['axis[2]', 'axis z'],
];

const INERTIAL_FIELDS: Fields = [
  ['mass', 'mass'],
  ['com[0]', 'COM x'],
  ['com[1]', 'COM y'],
  ['com[2]', 'COM z'],
  ...INERTIA_KEYS.map((k) => [`inertia.${k}`, `I${k}`] as const),
  ['Ia', 'Ia'],
  ['friction.viscous', 'Fv'],
  ['friction.coulomb', 'Fc'],
];

/** The columns of the link table for a convention: [path suffix, label]. */
export function linkFields(convention: RobotDoc['convention']): Fields {
  return [...(convention === 'urdf' ? URDF_FIELDS : DH_FIELDS), ...INERTIAL_FIELDS];
}

/** Every column of either convention (labels for any path). */
export const ALL_LINK_FIELDS: Fields = [...DH_FIELDS, ...URDF_FIELDS, ...INERTIAL_FIELDS];

const isRecord = (x: unknown): x is Record<string, unknown> =>
  typeof x === 'object' && x !== null && !Array.isArray(x);

const str = (x: unknown, fallback = '0'): string =>
  typeof x === 'number' ? String(x) : typeof x === 'string' ? x : fallback;

/** A RobotDoc from any valid robot document (numbers become their text). */
export function toRobotDoc(raw: Record<string, unknown>): RobotDoc {
  const links = (raw.links as Record<string, unknown>[]).map((l): LinkDoc => {
    const com = (l.com as unknown[] | undefined) ?? [0, 0, 0];
    const inertia = (l.inertia as Record<string, unknown> | undefined) ?? {};
    const triple = (x: unknown, fallback: Triple): Triple =>
      Array.isArray(x) ? [str(x[0]), str(x[1]), str(x[2])] : [...fallback];
    return {
      ...(typeof l.name === 'string' ? { name: l.name } : {}),
      type: l.type === 'P' ? 'P' : 'R',
      xyz: triple(l.xyz, ['0', '0', '0']),
      rpy: triple(l.rpy, ['0', '0', '0']),
      axis: triple(l.axis, ['0', '0', '1']),
      theta: str(l.theta),
      d: str(l.d),
      a: str(l.a),
      alpha: str(l.alpha),
      mass: str(l.mass, ''),
      com: [str(com[0]), str(com[1]), str(com[2])],
      inertia: Object.fromEntries(
        INERTIA_KEYS.map((k) => [k, str(inertia[k])]),
      ) as LinkDoc['inertia'],
      Ia: str(l.Ia),
      ...(isRecord(l.friction)
        ? { friction: { viscous: str(l.friction.viscous), coulomb: str(l.friction.coulomb) } }
        : {}),
      ...(Array.isArray(l.limits)
        ? { limits: [Number(l.limits[0]), Number(l.limits[1])] as [number, number] }
        : {}),
      ...(typeof l.parent === 'number' || typeof l.parent === 'string' ? { parent: l.parent } : {}),
      ...(isRecord(l.mimic) ? { mimic: { ...l.mimic } } : {}),
      ...(typeof l.actuated === 'boolean' ? { actuated: l.actuated } : {}),
    };
  });
  const g = (raw.gravity as unknown[] | undefined) ?? [0, 0, -9.81];
  return {
    name: str(raw.name, ''),
    convention:
      raw.convention === 'modified' || raw.convention === 'urdf' ? raw.convention : 'standard',
    inertiaFrame: raw.inertiaFrame === 'origin' ? 'origin' : 'com',
    gravity: [str(g[0]), str(g[1]), str(g[2])],
    links,
    values: { ...((raw.values as Record<string, number> | undefined) ?? {}) },
    ...framesOf(raw, links.length),
    ...(raw.base === 'floating' ? { base: 'floating' as const } : {}),
    ...(isRecord(raw.baseBody) ? { baseBody: { ...raw.baseBody } } : {}),
    ...(typeof raw.published === 'string' ? { published: raw.published } : {}),
    ...(raw.coupling !== undefined ? { coupling: raw.coupling } : {}),
    ...(raw.loops !== undefined ? { loops: raw.loops } : {}),
    ...(raw.contacts !== undefined ? { contacts: raw.contacts } : {}),
  };
}

/** The document's frames, its `tool` shorthand among them (the frame "tool" on the last link). */
function framesOf(raw: Record<string, unknown>, n: number): { frames?: unknown[] } {
  const frames = Array.isArray(raw.frames) ? [...(raw.frames as unknown[])] : [];
  const tool = raw.tool;
  if (tool && typeof tool === 'object' && !Array.isArray(tool))
    frames.push({ ...(tool as Record<string, unknown>), name: 'tool', link: n });
  return frames.length > 0 ? { frames } : {};
}

export function newLink(): LinkDoc {
  return {
    type: 'R',
    xyz: ['0', '0', '0'],
    rpy: ['0', '0', '0'],
    axis: ['0', '0', '1'],
    theta: '0',
    d: '0',
    a: '0',
    alpha: '0',
    mass: '1',
    com: ['0', '0', '0'],
    inertia: { xx: '0', yy: '0', zz: '0', xy: '0', xz: '0', yz: '0' },
    Ia: '0',
  };
}

export function cloneDoc(doc: RobotDoc): RobotDoc {
  return JSON.parse(JSON.stringify(doc)) as RobotDoc;
}

/** Reads a cell by its path within a link (`com[1]`, `inertia.xy`, `alpha`). */
export function getLinkField(link: LinkDoc, field: string): string {
  if (field === 'parent') return link.parent === undefined ? '' : String(link.parent);
  const m = /^(com|xyz|rpy|axis)\[(\d)\]$/.exec(field);
  if (m) return link[m[1] as 'com' | 'xyz' | 'rpy' | 'axis'][Number(m[2])]!;
  if (field.startsWith('inertia.')) return link.inertia[field.slice(8) as keyof LinkDoc['inertia']];
  if (field === 'friction.viscous') return link.friction?.viscous ?? '0';
  if (field === 'friction.coulomb') return link.friction?.coulomb ?? '0';
  return (link as unknown as Record<string, string>)[field]!;
}

export function setLinkField(link: LinkDoc, field: string, value: string): void {
  if (field === 'parent') {
    const t = value.trim();
    if (t === '') delete link.parent;
    else link.parent = /^\d+$/.test(t) ? Number(t) : t;
    return;
  }
  const m = /^(com|xyz|rpy|axis)\[(\d)\]$/.exec(field);
  if (m) link[m[1] as 'com' | 'xyz' | 'rpy' | 'axis'][Number(m[2])] = value;
  else if (field.startsWith('inertia.'))
    link.inertia[field.slice(8) as keyof LinkDoc['inertia']] = value;
  else if (field === 'friction.viscous' || field === 'friction.coulomb') {
    const f = { viscous: '0', coulomb: '0', ...link.friction };
    f[field === 'friction.viscous' ? 'viscous' : 'coulomb'] = value;
    if (f.viscous.trim() === '0' && f.coulomb.trim() === '0') delete link.friction;
    else link.friction = f;
  } else (link as unknown as Record<string, string>)[field] = value;
}

/**
 * The links reordered, each that names its parent keeping it: `order[k]` is the old index of
 * the new link k (undefined: a new link). A parent that is gone becomes its own parent; a
 * parent that would come after its link, the base; the link just before is written as the
 * default (absent). With `keepDefaults` (a link moved or added) a link without a parent keeps
 * the default, the link before; without (a link removed) it keeps its parent link too.
 */
function reorder(
  d: RobotDoc,
  links: (LinkDoc | undefined)[],
  order: (number | undefined)[],
  keepDefaults: boolean,
): void {
  const parentOld = (i: number): number | undefined => {
    const l = d.links[i]!;
    if (l.parent === undefined) return i - 1;
    return typeof l.parent === 'number' ? l.parent - 1 : undefined;
  };
  const newIndex = new Map(order.flatMap((o, k) => (o === undefined ? [] : [[o, k] as const])));
  const out = links.map((l, k) => {
    const o = order[k];
    const link = l ?? newLink();
    // moved or added, the default stays the default (a chain reorders as a chain)
    if (o === undefined || (keepDefaults && link.parent === undefined)) return link;
    let p = parentOld(o);
    if (p === undefined) return link; // text the parser will name
    // the parent removed: its own parent
    while (p >= 0 && !newIndex.has(p)) p = parentOld(p) ?? -1;
    let np = p < 0 ? -1 : newIndex.get(p)!;
    if (np >= k) np = -1;
    const copy = { ...link };
    if (np === k - 1) delete copy.parent;
    else copy.parent = np + 1;
    return copy;
  });
  // a mimic follows its joint by number (a name needs nothing); a joint removed, it is free
  d.links = out.map((l) => {
    const j = l.mimic?.joint;
    if (typeof j !== 'number') return l;
    const k = newIndex.get(j - 1);
    if (k === undefined) {
      const free = { ...l };
      delete free.mimic;
      return free;
    }
    return k === j - 1 ? l : { ...l, mimic: { ...l.mimic, joint: k + 1 } };
  });
  // the frames follow their links (numbered ones; a removed link takes its frames with it)
  if (d.frames)
    d.frames = d.frames.flatMap((f) => {
      const link = (f as { link?: unknown }).link;
      if (typeof link !== 'number' || link === 0) return [f];
      const k = newIndex.get(link - 1);
      return k === undefined ? [] : [{ ...(f as object), link: k + 1 }];
    });
}

export function addLink(doc: RobotDoc, at = doc.links.length): RobotDoc {
  const d = cloneDoc(doc);
  const order: (number | undefined)[] = d.links.map((_, i) => i);
  order.splice(at, 0, undefined);
  reorder(
    d,
    order.map((o) => (o === undefined ? undefined : d.links[o]!)),
    order,
    true,
  );
  return d;
}

export function removeLink(doc: RobotDoc, i: number): RobotDoc {
  const d = cloneDoc(doc);
  const order = d.links.map((_, k) => k).filter((k) => k !== i);
  reorder(
    d,
    order.map((o) => d.links[o]!),
    order,
    false,
  );
  return d;
}

/** Moves link i by delta (−1 up, +1 down) when there is room. */
export function moveLink(doc: RobotDoc, i: number, delta: number): RobotDoc {
  const j = i + delta;
  if (j < 0 || j >= doc.links.length) return doc;
  const d = cloneDoc(doc);
  const order = d.links.map((_, k) => k);
  const [o] = order.splice(i, 1);
  order.splice(j, 0, o!);
  reorder(
    d,
    order.map((x) => d.links[x]!),
    order,
    true,
  );
  return d;
}

/** The message for each invalid cell, by JSON path (`links[2].alpha`), from the real parser. */
export function cellErrors(doc: RobotDoc): Map<string, string> {
  return cellMarks(doc).errors;
}

/**
 * What the form marks, from one parse: `errors`, the message for each invalid cell by JSON
 * path (`links[2].alpha`); `warnings`, the cells holding inertials that no body can have
 * (numeric/physical-consistency.ts: the mass cell, or the tensor's diagonal cells), which
 * still derive.
 */
export function cellMarks(doc: RobotDoc): {
  errors: Map<string, string>;
  warnings: Map<string, string>;
} {
  const errors = new Map<string, string>();
  const warnings = new Map<string, string>();
  const r = parseRobot(documentOf(doc, doc.values));
  if (!r.ok) {
    for (const e of r.errors) if (!errors.has(e.path)) errors.set(e.path, e.message);
    return { errors, warnings };
  }
  for (const w of physicalIssues(r.robot)) {
    const cells = w.path.endsWith('.inertia')
      ? ['xx', 'yy', 'zz'].map((k) => `${w.path}.${k}`)
      : [w.path];
    for (const c of cells) warnings.set(c, w.message);
  }
  return { errors, warnings };
}

/** Every free symbol used by a cell that parses, sorted. */
export function docSymbols(doc: RobotDoc): string[] {
  const set = new Set<string>();
  const add = (text: string) => {
    try {
      freeSymbols(parseExpression(text), set);
    } catch (e) {
      if (!(e instanceof ExpressionError)) throw e;
    }
  };
  doc.gravity.forEach(add);
  // a floating base's body: its mass, centre of mass and inertia may be symbols too
  const b = doc.baseBody;
  if (b) {
    const entries = [b.mass, ...(Array.isArray(b.com) ? b.com : [])];
    if (isRecord(b.inertia)) entries.push(...Object.values(b.inertia));
    for (const x of entries) if (typeof x === 'string') add(x);
  }
  const fields = linkFields(doc.convention);
  for (const l of doc.links) for (const [f] of fields) add(getLinkField(l, f));
  return [...set].sort();
}

/**
 * The values table kept in step with the symbols: a symbol the robot no longer uses is
 * dropped, a new one is listed without a number until the user gives it one.
 */
export function valueRows(doc: RobotDoc): { symbol: string; value: number | undefined }[] {
  return docSymbols(doc).map((symbol) => ({
    symbol,
    value: Object.prototype.hasOwnProperty.call(doc.values, symbol)
      ? doc.values[symbol]
      : undefined,
  }));
}

/** The document as saved, shared and derived: values only for symbols in use. */
export function toJson(doc: RobotDoc): Record<string, unknown> {
  const used = new Set(docSymbols(doc));
  const values: Record<string, number> = {};
  for (const [k, v] of Object.entries(doc.values)) if (used.has(k)) values[k] = v;
  return documentOf(doc, values);
}

/** The robot document: each link with the fields of the doc's convention only. */
function documentOf(doc: RobotDoc, values: Record<string, number>): Record<string, unknown> {
  const urdf = doc.convention === 'urdf';
  const copy = cloneDoc(doc);
  const links = copy.links.map((l) => {
    const { xyz, rpy, axis, theta, d, a, alpha, ...rest } = l;
    return urdf ? { ...rest, xyz, rpy, axis } : { ...rest, theta, d, a, alpha };
  });
  return { ...copy, links, values };
}
