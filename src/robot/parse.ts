/**
 * Parse and validate a robot description (docs/robot-format.md). Collects every problem,
 * each with the JSON path of its field, and returns either the RobotModel or the errors.
 */
import { evaluateExpr, MissingValueError } from './evaluate-expr';
import { freeSymbols, RESERVED_NAME, SYMBOL_NAME } from './expr';
import { ExpressionError, parseExpression } from './mathjs-adapter';
import { readCouplingBlock, readMimics } from './parse-coupling';
import { readContacts, readLoops } from './parse-loops';
import {
  CONVENTIONS,
  FRICTION_KEYS,
  INERTIA_KEYS,
  RobotConfigError,
  type ConfigError,
  type InertiaParams,
  type LinkModel,
  type Param,
  type RobotModel,
  type RobotSource,
  type FrameModel,
  MAX_SOURCE_BYTES,
} from './types';

/**
 * The most joints a robot may have: not a limit of the model (the recursions and the generated
 * code grow linearly with the joints, and work for any tree), a guard on memory: M alone holds
 * n² numbers, and the page draws every link. Five times the largest robots built (a dual-arm
 * mobile manipulator with hands: 101 joints).
 */
export const MAX_LINKS = 512;
/** The most named frames (every link of the largest robots, their tools and sensors). */
export const MAX_FRAMES = 4096;
const TOP_KEYS = new Set([
  'name',
  'convention',
  'inertiaFrame',
  'gravity',
  'links',
  'values',
  '$schema',
  'version',
  'source',
  'frames',
  'tool',
  'base',
  'baseBody',
  'published',
  'coupling',
  'loops',
  'contacts',
]);
const LINK_KEYS = new Set([
  'type',
  'theta',
  'd',
  'a',
  'alpha',
  'mass',
  'com',
  'inertia',
  'Ia',
  'friction',
  'limits',
  'name',
  'parent',
  'mimic',
  'actuated',
]);
const DH_KEYS = ['theta', 'd', 'a', 'alpha'] as const;
const URDF_KEYS = ['xyz', 'rpy', 'axis'] as const;

export type ParseResult = { ok: true; robot: RobotModel } | { ok: false; errors: ConfigError[] };

function isRecord(x: unknown): x is Record<string, unknown> {
  return typeof x === 'object' && x !== null && !Array.isArray(x);
}

function own(o: Record<string, unknown>, k: string): unknown {
  return Object.prototype.hasOwnProperty.call(o, k) ? o[k] : undefined;
}

/**
 * A link's `parent`: the 1-based number of a link before it, or 0 for the base (absent: the
 * link before). Returned 0-based (−1: the base), as LinkModel keeps it.
 */
function parentOf(
  p: string,
  raw: unknown,
  i: number,
  err: (path: string, message: string) => void,
): number | undefined {
  if (raw === undefined) return undefined;
  if (typeof raw !== 'number' || !Number.isInteger(raw) || raw < 0 || raw > i) {
    err(
      `${p}.parent`,
      `must be the number of a link before this one (1 … ${i}) or 0 for the base, not ${JSON.stringify(raw)}`,
    );
    return undefined;
  }
  return raw - 1;
}

/** The problems found so far, and the readers of parameters, which record theirs. */
interface Reader {
  readonly errors: ConfigError[];
  err(path: string, message: string): void;
  /** an expression or a number; `fallback` when absent (else `required`) */
  param(path: string, raw: unknown, fallback?: string): Param;
  vector3(path: string, raw: unknown, fallback: string[]): [Param, Param, Param];
}

function reader(): Reader {
  const errors: ConfigError[] = [];
  const err = (path: string, message: string) => errors.push({ path, message });
  const param = (path: string, raw: unknown, fallback?: string): Param => {
    if (raw === undefined && fallback !== undefined)
      return { source: fallback, expr: { k: 'num', text: fallback } };
    if (raw === undefined) {
      err(path, 'required');
      return ZERO;
    }
    if (typeof raw === 'number') {
      if (!Number.isFinite(raw)) {
        err(path, 'must be a finite number');
        return ZERO;
      }
      return { source: String(raw), expr: { k: 'num', text: String(raw) } };
    }
    if (typeof raw !== 'string') {
      err(path, `must be a number or an expression string, not ${kindOf(raw)}`);
      return ZERO;
    }
    try {
      return { source: raw, expr: parseExpression(raw) };
    } catch (e) {
      if (e instanceof ExpressionError) err(path, e.message);
      else throw e;
      return ZERO;
    }
  };
  const vector3 = (path: string, raw: unknown, fallback: string[]): [Param, Param, Param] => {
    if (raw === undefined)
      return fallback.map((f, i) => param(`${path}[${i}]`, undefined, f)) as [Param, Param, Param];
    if (!Array.isArray(raw) || raw.length !== 3) {
      err(path, 'must be an array of 3 expressions');
      return [ZERO, ZERO, ZERO];
    }
    return raw.map((r, i) => param(`${path}[${i}]`, r)) as [Param, Param, Param];
  };
  return { errors, err, param, vector3 };
}

export function parseRobot(input: unknown): ParseResult {
  const r = reader();
  const { errors, err, vector3 } = r;

  if (!isRecord(input))
    return { ok: false, errors: [{ path: '', message: 'the robot must be a JSON object' }] };

  for (const k of Object.keys(input)) if (!TOP_KEYS.has(k)) err(k, 'unknown field');

  const published = own(input, 'published');
  if (published !== undefined && (typeof published !== 'string' || published.length > 500))
    err('published', 'must be a citation of at most 500 characters');
  const name = own(input, 'name');
  if (name !== undefined && typeof name !== 'string') err('name', 'must be a string');
  if (typeof name === 'string' && name.length > 200) err('name', 'is longer than 200 characters');
  // Free text, but never markup or control characters (it is shown in pages and files).
  if (typeof name === 'string' && hasMarkupOrControl(name)) {
    err('name', 'may not contain <, > or control characters');
  }

  const convention = own(input, 'convention') ?? 'standard';
  if (!(CONVENTIONS as readonly unknown[]).includes(convention)) {
    err(
      'convention',
      `must be "standard", "modified" or "urdf", not ${JSON.stringify(convention)}`,
    );
  }
  const urdf = convention === 'urdf';
  const inertiaFrame = own(input, 'inertiaFrame') ?? 'com';
  if (inertiaFrame !== 'com' && inertiaFrame !== 'origin') {
    err('inertiaFrame', `must be "com" or "origin", not ${JSON.stringify(inertiaFrame)}`);
  }
  const gravity = vector3('gravity', own(input, 'gravity'), ['0', '0', '-9.81']);

  const linksRaw = own(input, 'links');
  const links: LinkModel[] = [];
  if (!Array.isArray(linksRaw))
    err('links', linksRaw === undefined ? 'required' : 'must be an array of links');
  else if (linksRaw.length === 0) err('links', 'a robot needs at least one joint');
  else if (linksRaw.length > MAX_LINKS)
    err(
      'links',
      `at most ${MAX_LINKS} links are supported, got ${linksRaw.length} (M alone would hold ${linksRaw.length ** 2} numbers): model a part of the robot`,
    );
  else {
    linksRaw.forEach((raw, i) => {
      const link = readLink(r, raw, i, urdf);
      if (link) links.push(link);
    });
    // coupled joints (issue 33): mimic joints found by number or name once all are read
    if (links.length === linksRaw.length)
      readMimics(linksRaw, links, err).forEach((m, i) => {
        if (m) links[i] = { ...links[i]!, mimic: m };
      });
  }
  const coupling = readCouplingBlock(
    own(input, 'coupling'),
    links.length,
    links.some((l) => l.mimic),
    err,
  );

  const symbols = new Set<string>();
  for (const g of gravity) freeSymbols(g.expr, symbols);
  for (const l of links) {
    for (const prm of [
      l.theta,
      l.d,
      l.a,
      l.alpha,
      l.mass,
      l.Ia,
      l.friction.viscous,
      l.friction.coulomb,
      ...(l.origin ? [...l.origin.xyz, ...l.origin.rpy, ...l.origin.axis] : []),
      ...l.com,
      ...Object.values(l.inertia),
    ]) {
      freeSymbols(prm.expr, symbols);
    }
  }

  const values: Record<string, number> = Object.create(null);
  const valuesRaw = own(input, 'values');
  if (valuesRaw !== undefined) {
    if (!isRecord(valuesRaw)) err('values', 'must be an object of numbers');
    else {
      for (const [k, v] of Object.entries(valuesRaw)) {
        const path = `values.${k}`;
        if (!SYMBOL_NAME.test(k)) err(path, 'is not a valid symbol name');
        else if (RESERVED_NAME.test(k)) err(path, `"${k}" is reserved for the joint variables`);
        else if (typeof v !== 'number' || !Number.isFinite(v)) err(path, 'must be a finite number');
        else values[k] = v;
      }
    }
  }

  const base = own(input, 'base') ?? 'fixed';
  if (base !== 'fixed' && base !== 'floating')
    err('base', `must be "fixed" or "floating", not ${JSON.stringify(base)}`);
  const baseBodyRaw = own(input, 'baseBody');
  let baseBody: RobotModel['baseBody'];
  if (base === 'floating') {
    if (baseBodyRaw === undefined)
      err('baseBody', 'required for a floating base: the base\'s {"mass", "com", "inertia"}');
    else baseBody = readBaseBody(r, baseBodyRaw);
  } else if (baseBodyRaw !== undefined)
    err(
      'baseBody',
      'is for "base": "floating" (a fixed base does not move: its body has no effect)',
    );
  if (baseBody)
    for (const prm of [baseBody.mass, ...baseBody.com, ...Object.values(baseBody.inertia)])
      freeSymbols(prm.expr, symbols);

  const source = readSource(own(input, 'source'), err);
  const listed = readFrames(r, own(input, 'frames'), links);
  const tool = readTool(r, own(input, 'tool'), links, listed);
  const frames = tool ? [...(listed ?? []), tool] : listed;
  for (const f of frames ?? [])
    for (const prm of [...f.xyz, ...f.rpy]) freeSymbols(prm.expr, symbols);
  const loops = readLoops(own(input, 'loops'), links, frames, err);
  const contacts = readContacts(own(input, 'contacts'), links, frames, base === 'floating', err);

  if (errors.length > 0) return { ok: false, errors };
  return {
    ok: true,
    robot: {
      ...(typeof published === 'string' ? { published } : {}),
      ...(source ? { source } : {}),
      ...(frames && frames.length > 0 ? { frames } : {}),
      ...(baseBody ? { base: 'floating' as const, baseBody } : {}),
      ...(coupling ? { coupling } : {}),
      ...(loops && loops.length > 0 ? { loops } : {}),
      ...(contacts && contacts.length > 0 ? { contacts } : {}),
      name: typeof name === 'string' ? name : '',
      convention: convention as RobotModel['convention'],
      inertiaFrame: inertiaFrame as RobotModel['inertiaFrame'],
      gravity,
      links,
      values: { ...values },
      symbols: [...symbols].sort(),
    },
  };
}

/** links[i] of the document, or undefined (its problems recorded) when it is no object. */
function readLink(r: Reader, raw: unknown, i: number, urdf: boolean): LinkModel | undefined {
  const { err, param, vector3 } = r;
  const p = `links[${i}]`;
  if (!isRecord(raw)) {
    err(p, 'must be an object');
    return undefined;
  }
  for (const k of Object.keys(raw)) {
    if ((URDF_KEYS as readonly string[]).includes(k)) {
      if (!urdf) err(`${p}.${k}`, 'is for "convention": "urdf" (DH links give theta, d, a, alpha)');
    } else if ((DH_KEYS as readonly string[]).includes(k)) {
      if (urdf) err(`${p}.${k}`, 'is a DH parameter; a "urdf" link gives xyz, rpy and axis');
    } else if (!LINK_KEYS.has(k)) err(`${p}.${k}`, 'unknown field');
  }
  const origin = urdf
    ? {
        xyz: vector3(`${p}.xyz`, own(raw, 'xyz'), ['0', '0', '0']),
        rpy: vector3(`${p}.rpy`, own(raw, 'rpy'), ['0', '0', '0']),
        axis: vector3(`${p}.axis`, own(raw, 'axis'), ['0', '0', '1']),
      }
    : undefined;
  if (origin) checkUnitAxis(`${p}.axis`, origin.axis, err);
  const type = own(raw, 'type');
  if (type !== 'R' && type !== 'P') {
    err(
      `${p}.type`,
      type === undefined
        ? 'required ("R" or "P")'
        : `must be "R" or "P", not ${JSON.stringify(type)}`,
    );
  }
  const inertia = readInertia(r, p, own(raw, 'inertia'));
  const frictionRaw = own(raw, 'friction');
  if (frictionRaw !== undefined && !isRecord(frictionRaw))
    err(`${p}.friction`, 'must be an object { "viscous": …, "coulomb": … }');
  const frRec = isRecord(frictionRaw) ? frictionRaw : {};
  for (const k of Object.keys(frRec)) {
    if (!(FRICTION_KEYS as readonly string[]).includes(k))
      err(`${p}.friction.${k}`, 'unknown field (viscous or coulomb)');
  }
  const friction = {
    viscous: param(`${p}.friction.viscous`, own(frRec, 'viscous'), '0'),
    coulomb: param(`${p}.friction.coulomb`, own(frRec, 'coulomb'), '0'),
  };
  const limitsRaw = own(raw, 'limits');
  let limits: [number, number] | undefined;
  if (limitsRaw !== undefined) {
    if (
      !Array.isArray(limitsRaw) ||
      limitsRaw.length !== 2 ||
      !limitsRaw.every((x) => typeof x === 'number' && Number.isFinite(x)) ||
      limitsRaw[0] >= limitsRaw[1]
    ) {
      err(`${p}.limits`, 'must be [lower, upper] with two numbers, lower < upper');
    } else limits = [limitsRaw[0], limitsRaw[1]];
  }
  const parent = parentOf(p, own(raw, 'parent'), i, err);
  // the joint's name (a URDF's, kept by import): free text, shown in the page and files
  const nameRaw = own(raw, 'name');
  let name: string | undefined;
  if (nameRaw !== undefined) {
    if (typeof nameRaw !== 'string') err(`${p}.name`, 'must be a string');
    else if (nameRaw.length > 200) err(`${p}.name`, 'is longer than 200 characters');
    else if (hasMarkupOrControl(nameRaw))
      err(`${p}.name`, 'may not contain <, > or control characters');
    else if (nameRaw !== '') name = nameRaw;
  }
  const actuated = own(raw, 'actuated');
  if (actuated !== undefined && typeof actuated !== 'boolean')
    err(`${p}.actuated`, 'must be true or false (false: a passive joint, held by a loop)');
  return {
    ...(name !== undefined ? { name } : {}),
    type: type === 'P' ? 'P' : 'R',
    ...(parent !== undefined && parent !== i - 1 ? { parent } : {}),
    ...(origin ? { origin } : {}),
    theta: param(`${p}.theta`, own(raw, 'theta'), '0'),
    d: param(`${p}.d`, own(raw, 'd'), '0'),
    a: param(`${p}.a`, own(raw, 'a'), '0'),
    alpha: param(`${p}.alpha`, own(raw, 'alpha'), '0'),
    mass: param(`${p}.mass`, own(raw, 'mass')),
    com: vector3(`${p}.com`, own(raw, 'com'), ['0', '0', '0']),
    inertia,
    Ia: param(`${p}.Ia`, own(raw, 'Ia'), '0'),
    friction,
    ...(limits ? { limits } : {}),
    ...(actuated === false ? { actuated: false } : {}),
  };
}

/** `<path>.inertia`: the six entries, each 0 when absent. */
function readInertia(r: Reader, p: string, inertiaRaw: unknown): InertiaParams {
  const { err, param } = r;
  if (inertiaRaw !== undefined && !isRecord(inertiaRaw)) err(`${p}.inertia`, 'must be an object');
  const inRec = isRecord(inertiaRaw) ? inertiaRaw : {};
  for (const k of Object.keys(inRec)) {
    if (!(INERTIA_KEYS as readonly string[]).includes(k)) err(`${p}.inertia.${k}`, 'unknown field');
  }
  return Object.fromEntries(
    INERTIA_KEYS.map((k) => [k, param(`${p}.inertia.${k}`, own(inRec, k), '0')]),
  ) as unknown as InertiaParams;
}

const BASE_BODY_KEYS = new Set(['name', 'mass', 'com', 'inertia']);

/** `baseBody`: {name?, mass, com, inertia} of a floating base. */
function readBaseBody(r: Reader, raw: unknown): RobotModel['baseBody'] {
  const { err, param, vector3 } = r;
  if (!isRecord(raw)) {
    err('baseBody', 'must be an object {"mass", "com", "inertia"}');
    return undefined;
  }
  for (const k of Object.keys(raw))
    if (!BASE_BODY_KEYS.has(k)) err(`baseBody.${k}`, 'unknown field');
  const name = own(raw, 'name');
  if (
    name !== undefined &&
    (typeof name !== 'string' || hasMarkupOrControl(name) || name.length > 200)
  )
    err(
      'baseBody.name',
      'must be a string of at most 200 characters, without <, > or control characters',
    );
  return {
    ...(typeof name === 'string' && name !== '' ? { name } : {}),
    mass: param('baseBody.mass', own(raw, 'mass')),
    com: vector3('baseBody.com', own(raw, 'com'), ['0', '0', '0']),
    inertia: readInertia(r, 'baseBody', own(raw, 'inertia')),
  };
}

const FRAME_KEYS = ['name', 'link', 'xyz', 'rpy'];

/**
 * `frames`: [{name, link, xyz, rpy}], `link` the number of a link (1-based, 0 the base) or its
 * name (links[i].name). Each problem names the frame and the field.
 */
function readFrames(
  r: Reader,
  raw: unknown,
  links: readonly LinkModel[],
): FrameModel[] | undefined {
  if (raw === undefined) return undefined;
  const { err, vector3 } = r;
  if (!Array.isArray(raw)) {
    err('frames', 'must be an array of frames {"name", "link", "xyz", "rpy"}');
    return undefined;
  }
  if (raw.length > MAX_FRAMES) {
    err('frames', `at most ${MAX_FRAMES} frames are supported, got ${raw.length}`);
    return undefined;
  }
  const seen = new Set<string>();
  const out: FrameModel[] = [];
  raw.forEach((f, k) => {
    const p = `frames[${k}]`;
    if (!isRecord(f)) return err(p, 'must be an object {"name", "link", "xyz", "rpy"}');
    for (const key of Object.keys(f))
      if (!FRAME_KEYS.includes(key)) err(`${p}.${key}`, 'unknown field');
    const name = own(f, 'name');
    if (typeof name !== 'string' || name === '' || name.length > 200 || hasMarkupOrControl(name))
      return err(`${p}.name`, 'must be a name (text of 1 to 200 characters, no markup)');
    const what = `frame "${name}"`;
    if (seen.has(name)) return err(`${p}.name`, `${what}: the name is used by another frame`);
    seen.add(name);
    const l = own(f, 'link');
    let link: number | undefined;
    if (typeof l === 'number' && Number.isInteger(l) && l >= 0 && l <= links.length) link = l - 1;
    else if (typeof l === 'string') {
      const at = links.findIndex((x) => x.name === l);
      if (at >= 0) link = at;
      // or a frame that is a link's own frame (a URDF link's name: its frame, at no offset)
      else link = out.find((x) => x.name === l && atOrigin(x))?.link;
    }
    if (link === undefined)
      return err(
        `${p}.link`,
        `${what}: there is no link ${JSON.stringify(l)} (give the number of a link, 1 … ${links.length}, 0 for the base, a link's name, or an earlier frame at a link's own frame)`,
      );
    out.push({
      name,
      link,
      xyz: vector3(`${p}.xyz`, own(f, 'xyz'), ['0', '0', '0']),
      rpy: vector3(`${p}.rpy`, own(f, 'rpy'), ['0', '0', '0']),
    });
  });
  return out;
}

/**
 * `tool`: {"xyz", "rpy"} (each optional), shorthand for a frame named "tool" on the last link
 * (a DH table's tool: the flange to the tool centre point).
 */
function readTool(
  r: Reader,
  raw: unknown,
  links: readonly LinkModel[],
  frames: readonly FrameModel[] | undefined,
): FrameModel | undefined {
  if (raw === undefined) return undefined;
  const { err, vector3 } = r;
  if (!isRecord(raw)) {
    err('tool', 'must be an object {"xyz", "rpy"}: the tool frame on the last link');
    return undefined;
  }
  for (const key of Object.keys(raw))
    if (key !== 'xyz' && key !== 'rpy') err(`tool.${key}`, 'unknown field (xyz, rpy)');
  if (frames?.some((f) => f.name === 'tool')) {
    err('tool', 'a frame named "tool" is in frames too: give the tool once');
    return undefined;
  }
  if (links.length === 0) return undefined;
  return {
    name: 'tool',
    link: links.length - 1,
    xyz: vector3('tool.xyz', own(raw, 'xyz'), ['0', '0', '0']),
    rpy: vector3('tool.rpy', own(raw, 'rpy'), ['0', '0', '0']),
  };
}

/** A frame at its link's own frame: xyz and rpy all written 0. */
function atOrigin(f: FrameModel): boolean {
  return [...f.xyz, ...f.rpy].every((p) => p.expr.k === 'num' && Number(p.expr.text) === 0);
}

const SOURCE_IMPORT_KEYS = ['base', 'tip', 'convention', 'snap', 'floating', 'mimic'] as const;

/** `source`: the URDF the robot was imported from, and the import's options. */
function readSource(
  raw: unknown,
  err: (path: string, message: string) => void,
): RobotSource | undefined {
  if (raw === undefined) return undefined;
  if (!isRecord(raw)) {
    err('source', 'must be an object {"format": "urdf", "text", "import"}');
    return undefined;
  }
  const bad = (k: string, m: string) => {
    err(`source.${k}`, m);
    return undefined;
  };
  for (const k of Object.keys(raw))
    if (!['format', 'text', 'import'].includes(k)) return bad(k, 'unknown field');
  if (own(raw, 'format') !== 'urdf') return bad('format', 'must be "urdf"');
  const text = own(raw, 'text');
  if (typeof text !== 'string') return bad('text', 'must be the file as a string');
  if (text.length > MAX_SOURCE_BYTES)
    return bad('text', `is longer than ${MAX_SOURCE_BYTES} characters`);
  const imp = own(raw, 'import') ?? {};
  if (!isRecord(imp)) return bad('import', 'must be an object of the import options');
  const options: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(imp)) {
    if (!(SOURCE_IMPORT_KEYS as readonly string[]).includes(k))
      return bad(`import.${k}`, `unknown field (one of ${SOURCE_IMPORT_KEYS.join(', ')})`);
    const ok =
      k === 'snap' || k === 'floating' || k === 'mimic'
        ? typeof v === 'boolean'
        : k === 'convention'
          ? v === 'modified' || v === 'urdf'
          : typeof v === 'string';
    if (!ok)
      return bad(
        `import.${k}`,
        k === 'snap' || k === 'floating' || k === 'mimic'
          ? 'must be true or false'
          : k === 'convention'
            ? 'must be "modified" or "urdf"'
            : 'must be a link name',
      );
    options[k] = v;
  }
  return { format: 'urdf', text, import: options as RobotSource['import'] };
}

/** parseRobot that throws a RobotConfigError. */
export function parseRobotOrThrow(input: unknown): RobotModel {
  const r = parseRobot(input);
  if (!r.ok) throw new RobotConfigError(r.errors);
  return r.robot;
}

/**
 * A numeric axis must be a unit vector (URDF readers normalise silently; a mistyped axis
 * is better reported). One with symbols is taken as given.
 */
function checkUnitAxis(
  path: string,
  axis: readonly [Param, Param, Param],
  err: (path: string, message: string) => void,
): void {
  let xs: number[];
  try {
    xs = axis.map((a) => evaluateExpr(a.expr, {}));
  } catch (e) {
    if (e instanceof MissingValueError) return;
    throw e;
  }
  if (!xs.every(Number.isFinite)) return;
  const norm = Math.hypot(...xs);
  if (Math.abs(norm - 1) > 1e-9)
    err(path, `must be a unit vector (its length is ${Number(norm.toPrecision(6))})`);
}

function hasMarkupOrControl(s: string): boolean {
  for (let i = 0; i < s.length; i++) {
    const c = s.charCodeAt(i);
    if (c < 32 || c === 127 || c === 60 || c === 62) return true; // controls, '<', '>'
  }
  return false;
}

const ZERO: Param = { source: '0', expr: { k: 'num', text: '0' } };

function kindOf(x: unknown): string {
  if (x === null) return 'null';
  if (Array.isArray(x)) return 'an array';
  return `a ${typeof x}`;
}
